"""The glTF 2.0 importer against darts scenes that mean the same (gltf_scenes.py builds both
with pygltflib and by hand): node hierarchies, cameras, textures, metallic-roughness,
punctual lights, instancing. Each is rendered with 8 seeds; every 8x8 block must agree
within its noise (noise.py). The comparison can fail: a floor texture read with v the wrong
way up does (test_the_comparison_sees_a_flipped_texture)."""
import json
import os

import numpy as np
import pytest

import musa
from gltf_scenes import showcase
from noise import Z_BOUND, blocks, worst_z

RES, SPP, SEEDS = (96, 72), 16, 8  # (the black sky is a third of the picture)


def render(scene, seeds):
    return np.array([blocks(scene.render(spp=SPP, seed=s, resolution=RES)) for s in seeds])


@pytest.mark.parametrize("ext", [".glb", ".gltf"])
def test_gltf_renders_as_the_darts_scene_that_means_the_same(tmp_path, ext):
    path, darts = showcase(str(tmp_path), ext)
    gltf = musa.load_file(path)
    assert gltf.resolution == (960, 720)  # the camera's aspect ratio, 4:3
    assert gltf.spp == 64
    same = musa.load_file(os.path.join(str(tmp_path), "showcase.json"))
    z = worst_z(render(gltf, range(SEEDS)), render(same, range(100, 100 + SEEDS)), lit_share=0.6)
    assert z < Z_BOUND, f"a block differs by {z:.1f} standard errors"


def test_the_comparison_sees_a_flipped_texture(tmp_path):
    path, darts = showcase(str(tmp_path))
    floor = darts["surfaces"][0]["material"]["base_color"]
    floor["transform"] = {"matrix": [1, 0, 0, 0, 0, -1, 0, 1, 0, 0, 1, 0, 0, 0, 0, 1]}  # v -> 1 - v
    flipped = musa.load_dict(darts, str(tmp_path), "flipped.json")
    z = worst_z(render(musa.load_file(path), range(SEEDS)), render(flipped, range(100, 100 + SEEDS)), lit_share=0.6)
    assert z > Z_BOUND, f"a texture upside down went unseen (worst block {z:.1f} standard errors)"


def test_a_gltf_surface_in_a_darts_scene_is_the_file_placed_by_its_transform(tmp_path):
    path, darts = showcase(str(tmp_path))
    direct = musa.load_file(path)
    wrapper = {"camera": darts["camera"], "sampler": darts["sampler"], "integrator": darts["integrator"],
               "surfaces": [{"type": "gltf", "filename": os.path.basename(path)}]}
    placed = musa.load_dict(wrapper, str(tmp_path), "wrapper.json")
    a = direct.render(spp=4, seed=3, resolution=RES)
    b = placed.render(spp=4, seed=3, resolution=RES)
    assert np.array_equal(a, b)
    # Moved up by 10 with the camera left where it was, the scene leaves the picture.
    wrapper["surfaces"][0]["transform"] = {"translate": [0, 10, 0]}
    moved = musa.load_dict(wrapper, str(tmp_path), "moved.json").render(spp=4, seed=3, resolution=RES)
    assert moved.mean() < 0.2 * a.mean()


def test_a_gltf_file_without_camera_or_lights_is_framed_and_lit(tmp_path):
    path, _ = showcase(str(tmp_path))
    import pygltflib as g
    gl = g.GLTF2().load(path)
    gl.cameras, gl.extensions, gl.extensionsUsed = [], {}, []
    for n in gl.nodes:
        n.camera, n.extensions = None, {}
    bare = str(tmp_path / "bare.glb")
    gl.save_binary(bare)
    scene = musa.load_file(bare)
    assert any("uniform white environment" in w for w in scene.warnings)
    img = scene.render(spp=4, seed=1, resolution=(64, 48))
    centre = img[16:32, 20:44].mean()
    assert centre > 0.05, "the default camera does not see the scene"
    assert img[0, 0].mean() > 0.99 * img.max() or img[0, 0].mean() > 0.9  # the white background at the corner


def test_refusals_name_the_file_and_the_place(tmp_path):
    path, _ = showcase(str(tmp_path), ".gltf")
    doc = json.load(open(path))
    doc["buffers"][0]["uri"] = "../outside.bin"
    bad = tmp_path / "bad.gltf"
    bad.write_text(json.dumps(doc, indent=1))
    with pytest.raises(musa.SceneError, match=r"bad\.gltf:\d+:\d+: buffers\[0\]\.uri: .*climbs out"):
        musa.load_file(str(bad))
