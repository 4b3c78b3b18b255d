"""musa against Mitsuba 3 (PyPI `mitsuba`, its scalar_rgb variant) on scenes both render
the same way: the images must agree within their noise.

Each renderer renders each scene with 8 seeds; per 8x8 block, the difference of the two
means over its standard error (from the scatter of the seeds) must stay under a bound
set for the number of blocks (Sidak) and the few degrees of freedom of those errors. The
check can fail: a material 1% darker does (test_the_comparison_sees_a_one_percent_change),
and so does the PLY sphere read without its vertex normals. The PLY scene checks musa's PLY
reader against Mitsuba 3's, on the same file.
"""
import os
import struct

import numpy as np
import pytest

import musa
from noise import Z_BOUND, blocks, worst_z

import mitsuba as mi  # (make test installs it into build/venv)
mi.set_variant("scalar_rgb")

W, H, SPP, SEEDS, B = 64, 48, 32, 8, 8

CUBE_OBJ = ("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n")


def box_on_a_plane(tmp):
    """A box resting on a floor (a quad), lit from above; the camera looks at its base."""
    cube = os.path.join(tmp, "cube.obj")
    with open(cube, "w") as f:
        f.write(CUBE_OBJ)
    return {"camera": ([0.2, 0.45, 1.6], [-0.1, 0.15, 0], 32),
            "shapes": [("quad", 8, {"rotate_x": -90}),
                       ("obj", cube, {"scale": 0.5, "rotate_y": 30, "translate": [-0.25, 0, -0.25]}),
                       ("light", 1.5, {"translate": [0.6, 2.5, 0.4]})]}


def sphere_against_a_wall(tmp):
    """A sphere touching a wall and the floor, lit from above and in front."""
    return {"camera": ([0.5, 0.5, 1.3], [0, 0.3, -0.6], 35),
            "shapes": [("quad", 8, {"rotate_x": -90}),
                       ("quad", 8, {"translate": [0, 0, -1]}),
                       ("sphere", 0.3, {"translate": [0, 0.3, -0.7]}),
                       ("light", 1.5, {"translate": [0.3, 2.5, 0.6]})]}


def write_ply_sphere(path, n=2, colours=False):
    """A unit sphere as a binary little-endian PLY (a cube's faces, each an n x n grid pushed
    out onto the sphere), with the sphere's normals at the vertices, so both renderers shade
    it smooth. Mitsuba 3 reads triangles only, so each quad is written as two. With
    `colours`, each vertex has a colour that varies over the sphere, as floats: Mitsuba 3
    takes 8-bit colours unscaled (0 to 255, with a warning), musa divides them by 255."""
    verts, faces = [], []
    for axis in range(3):
        for sign in (1, -1):
            base = len(verts)
            for a in range(n + 1):
                for b in range(n + 1):
                    p = [0.0, 0.0, 0.0]
                    p[axis] = sign
                    p[(axis + 1) % 3] = 2 * a / n - 1
                    p[(axis + 2) % 3] = (2 * b / n - 1) * sign
                    p = np.array(p) / np.linalg.norm(p)
                    verts.append(tuple(p))
            at = lambda a, b: base + a * (n + 1) + b  # noqa: E731
            for a in range(n):
                for b in range(n):
                    faces += [(at(a, b), at(a + 1, b), at(a + 1, b + 1)), (at(a, b), at(a + 1, b + 1), at(a, b + 1))]
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(verts) +
            "".join("property float %s\n" % c for c in ("x", "y", "z", "nx", "ny", "nz")) +
            ("property float red\nproperty float green\nproperty float blue\n" if colours else "") +
            "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces))
    with open(path, "wb") as f:
        f.write(head.encode())
        for v in verts:
            f.write(struct.pack("<6f", *v, *v))
            if colours:
                f.write(struct.pack("<3f", *(0.15 + 0.85 * (0.5 + 0.5 * x) for x in v)))
        for fc in faces:
            f.write(struct.pack("<B3i", 3, *fc))


def ply_sphere_on_a_plane(tmp):
    """A coarse sphere from a PLY file (smooth normals) resting on the floor."""
    path = os.path.join(tmp, "sphere.ply")
    write_ply_sphere(path)
    return {"camera": ([0.4, 0.5, 1.4], [0, 0.25, -0.3], 32),
            "shapes": [("quad", 8, {"rotate_x": -90}),
                       ("quad", 8, {"translate": [0, 0, -1.2]}),
                       ("ply", path, {"scale": 0.3, "rotate_y": 20, "translate": [0, 0.3, -0.3]}),
                       ("light", 1.5, {"translate": [0.5, 2.5, 0.6]})]}


def coloured_ply_sphere_on_a_plane(tmp):
    """The PLY sphere with vertex colours as its albedo (musa's vertex_color texture,
    Mitsuba 3's mesh_attribute of vertex_color)."""
    path = os.path.join(tmp, "coloured.ply")
    write_ply_sphere(path, colours=True)
    d = ply_sphere_on_a_plane(tmp)
    d["shapes"] = [("coloured_ply" if k == "ply" else k, path if k == "ply" else s, p) for k, s, p in d["shapes"]]
    return d


def musa_scene(d, albedo):
    (frm, at, fov) = d["camera"]
    surfaces = []
    for kind, size, place in d["shapes"]:
        xf = []
        if "scale" in place:
            xf.append({"scale": place["scale"]})
        if "rotate_y" in place:
            xf.append({"rotate": [place["rotate_y"], 0, 1, 0]})
        if "rotate_x" in place:
            xf.append({"rotate": [place["rotate_x"], 1, 0, 0]})
        xf.append({"translate": place.get("translate", [0, 0, 0])})
        material = {"type": "lambertian", "albedo": albedo}
        if kind == "quad":
            s = {"type": "quad", "size": size}
        elif kind == "light":  # a quad facing down
            s = {"type": "quad", "size": size}
            xf.insert(0, {"rotate": [90, 1, 0, 0]})
            material = {"type": "diffuse_light", "emit": 6}
        elif kind == "sphere":
            s = {"type": "sphere", "radius": size}
        else:
            s = {"type": "mesh", "filename": size}
            if kind == "coloured_ply":
                material = {"type": "lambertian", "albedo": {"type": "vertex_color"}}
        s.update({"transform": xf, "material": material})
        surfaces.append(s)
    return {"camera": {"transform": {"from": frm, "at": at}, "vfov": fov, "resolution": [W, H]},
            "sampler": {"type": "independent", "samples": SPP},
            "integrator": {"type": "path_tracer_mis", "max_bounces": 6},
            "surfaces": surfaces}


def mitsuba_scene(d, albedo):
    T = mi.ScalarTransform4f
    (frm, at, fov) = d["camera"]
    scene = {"type": "scene",
             "integrator": {"type": "path", "max_depth": 7, "rr_depth": 5},  # darts' bounces + 1
             "sensor": {"type": "perspective", "fov": fov, "fov_axis": "y",
                        "to_world": T().look_at(origin=frm, target=at, up=[0, 1, 0]),
                        "sampler": {"type": "independent", "sample_count": SPP},
                        "film": {"type": "hdrfilm", "width": W, "height": H, "rfilter": {"type": "box"},
                                 "pixel_format": "rgb"}}}
    for i, (kind, size, place) in enumerate(d["shapes"]):
        t = T().translate(place.get("translate", [0, 0, 0]))
        if "rotate_x" in place:
            t = t @ T().rotate([1, 0, 0], place["rotate_x"])
        if "rotate_y" in place:
            t = t @ T().rotate([0, 1, 0], place["rotate_y"])
        if "scale" in place:
            t = t @ T().scale(place["scale"])
        bsdf = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [albedo] * 3}}
        if kind in ("quad", "light"):  # Mitsuba's rectangle spans [-1, 1]^2
            if kind == "light":
                t = t @ T().rotate([1, 0, 0], 90)
            s = {"type": "rectangle", "to_world": t @ T().scale([size / 2, size / 2, 1])}
        elif kind == "sphere":
            s = {"type": "sphere", "radius": size, "to_world": t}
        elif kind in ("ply", "coloured_ply"):
            s = {"type": "ply", "filename": size, "to_world": t}
        else:
            s = {"type": "obj", "filename": size, "to_world": t, "face_normals": True}  # (musa: flat without vn)
        if kind == "coloured_ply":
            bsdf = {"type": "diffuse", "reflectance": {"type": "mesh_attribute", "name": "vertex_color"}}
        if kind == "light":
            s["emitter"] = {"type": "area", "radiance": {"type": "rgb", "value": [6, 6, 6]}}
            bsdf = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0, 0, 0]}}
        s["bsdf"] = bsdf
        scene["shape%d" % i] = s
    return scene


def render_musa(d, albedo):
    scene = musa.load_dict(musa_scene(d, albedo))
    return np.array([blocks(scene.render(seed=100 + s)) for s in range(SEEDS)])


def render_mitsuba(d, albedo):
    # (The seed of mi.render: seeds given to the sampler's dict gave images whose scatter
    # understated their error several times over.)
    scene = mi.load_dict(mitsuba_scene(d, albedo))
    return np.array([blocks(np.array(mi.render(scene, seed=100 + s))) for s in range(SEEDS)])


@pytest.mark.parametrize("make", [box_on_a_plane, sphere_against_a_wall, ply_sphere_on_a_plane,
                                  coloured_ply_sphere_on_a_plane])
def test_contacts_agree_with_mitsuba(tmp_path, make):
    d = make(str(tmp_path))
    z = worst_z(render_musa(d, 0.7), render_mitsuba(d, 0.7))
    assert z < Z_BOUND, f"{make.__name__}: a block differs by {z:.1f} standard errors"


def test_the_comparison_sees_a_one_percent_change(tmp_path):
    d = box_on_a_plane(str(tmp_path))
    z = worst_z(render_musa(d, 0.7), render_mitsuba(d, 0.693))
    assert z > Z_BOUND, f"a 1% darker albedo went unseen (worst block {z:.1f} standard errors)"


def test_the_comparison_sees_a_ply_shaded_flat(tmp_path):
    """The PLY sphere's vertex normals matter: read without them, musa's image differs."""
    d = ply_sphere_on_a_plane(str(tmp_path))
    src = [s for k, s, _ in d["shapes"] if k == "ply"][0]
    head, body = open(src, "rb").read().split(b"end_header\n", 1)
    n = int(head.split(b"element vertex ")[1].split(b"\n")[0])
    flat = os.path.join(str(tmp_path), "flat.ply")
    with open(flat, "wb") as f:  # the same file without nx ny nz (the last 12 of each vertex's 24 bytes)
        f.write(head.replace(b"property float nx\nproperty float ny\nproperty float nz\n", b"") + b"end_header\n")
        f.write(b"".join(body[24 * i: 24 * i + 12] for i in range(n)) + body[24 * n:])
    flat_scene = dict(d, shapes=[(k, flat if k == "ply" else s, p) for k, s, p in d["shapes"]])
    z = worst_z(render_musa(flat_scene, 0.7), render_mitsuba(d, 0.7))
    assert z > Z_BOUND, f"flat shading went unseen (worst block {z:.1f} standard errors)"


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Each file with the $parameters it is rendered with beyond the size and spp (the Cornell box
# keeps its square image): lens.xml and
# disk.xml choose their sampler by $sampler, so that every sampler type is rendered.
XML_SCENES = [("cbox.xml", {"width": 48, "height": 48}), ("contact.xml", {}), ("materials.xml", {}), ("lights.xml", {}), ("ortho.xml", {}),
              ("layers.xml", {}), ("medium.xml", {}), ("bump.xml", {}), ("principled.xml", {}), ("principled_glass.xml", {}),
              ("grazing.xml", {}),
              ("lens.xml", {"sampler": "stratified"}), ("lens.xml", {"sampler": "orthogonal"}),
              ("disk.xml", {"sampler": "multijitter"}), ("disk.xml", {"sampler": "ldsampler", "integrator": "direct"})]


@pytest.mark.parametrize("name,extra", XML_SCENES, ids=[n + "".join(f"-{v}" for k, v in e.items() if k not in ("width", "height")) for n, e in XML_SCENES])
def test_mitsuba_xml_scenes_render_as_mitsuba_renders_them(name, extra):
    """musa's Mitsuba XML importer against Mitsuba 3 reading the same file (scenes/mitsuba):
    each at 64x48 (the square Cornell box 48x48) through its $width and $height, 32 spp, 8
    seeds each."""
    path = os.path.join(ROOT, "scenes", "mitsuba", name)
    params = {"width": W, "height": H, "spp": SPP, **extra}
    ours = musa.load_file(path, **params)
    theirs = mi.load_file(path, **params)
    a = np.array([blocks(ours.render(seed=100 + s)) for s in range(SEEDS)])
    b = np.array([blocks(np.array(mi.render(theirs, seed=100 + s))) for s in range(SEEDS)])
    assert abs(a.mean() / b.mean() - 1) < 0.01, f"{name} {extra}: means {a.mean():.4f} and {b.mean():.4f}"
    z = worst_z(a, b)
    assert z < Z_BOUND, f"{name} {extra}: a block differs by {z:.1f} standard errors"
