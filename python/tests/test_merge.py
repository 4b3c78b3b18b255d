"""Parts of a render from Python (render(samples=...)) and musa.merge: the whole render's
image bit for bit along the pass plan, the same as the command line's parts, refusals
naming the file."""
import subprocess

import numpy as np
import pytest

import musa

RES = (40, 30)


@pytest.fixture(scope="module")
def scene(root):
    return musa.load_file(root / "scenes" / "cornell_box.json")


def test_parts_merge_into_the_whole_render(scene, tmp_path):
    full = scene.render(spp=64, seed=4, resolution=RES)
    files = []
    for a, b in [(48, 64), (0, 16), (16, 32), (32, 48)]:  # any order; passes of the plan after the first
        files.append(tmp_path / f"part{a}.exr")
        part = scene.render(spp=64, seed=4, resolution=RES, samples=(a, b), output=files[-1])
        assert scene.last_stats["sample_range"] == (a, b) and scene.last_stats["spp_done"] == b - a
        assert not np.array_equal(part, full)  # a part alone is noisier
    info = musa.part_info(files[0])
    assert info["samples"] == (48, 64) and info["spp"] == 64 and info["seed"] == 4 and info["finished"]
    assert info["resolution"] == RES and info["window"] == (0, 0) + RES
    merged = musa.merge(files, output=[tmp_path / "merged.exr", tmp_path / "merged.png"])
    assert np.array_equal(merged, full)
    assert np.array_equal(musa.read(tmp_path / "merged.exr"), full)
    assert musa.part_info(tmp_path / "merged.exr")["samples"] == (0, 64)

    # Three parts merged are a part still, which merges with the fourth.
    half = musa.merge(files[1:], output=tmp_path / "first.exr")
    assert musa.part_info(tmp_path / "first.exr")["samples"] == (0, 48)
    assert np.array_equal(musa.merge([files[0], tmp_path / "first.exr"]), full)
    assert not np.array_equal(half, full)


def test_parts_from_python_and_from_the_command_line_are_the_same(root, musa_cli, scene, tmp_path):
    cli = tmp_path / "cli.exr"
    subprocess.run([musa_cli, "render", str(root / "scenes" / "cornell_box.json"), "--spp", "16", "--seed", "4",
                    "--resolution", "40x30", "--samples", "8:16", "-q", "-o", str(cli)], check=True)
    py = tmp_path / "py.exr"
    scene.render(spp=16, seed=4, resolution=RES, samples=(0, 8), output=py)
    out = tmp_path / "out.exr"
    subprocess.run([musa_cli, "merge", str(cli), str(py), "-q", "-o", str(out)], check=True)
    assert np.array_equal(musa.read(out), scene.render(spp=16, seed=4, resolution=RES))


def test_a_merge_refuses_parts_of_another_render(scene, tmp_path):
    a, b, c = tmp_path / "a.exr", tmp_path / "b.exr", tmp_path / "c.exr"
    scene.render(spp=8, seed=4, resolution=RES, samples=(0, 4), output=a)
    scene.render(spp=8, seed=5, resolution=RES, samples=(4, 8), output=b)
    scene.render(spp=8, seed=4, resolution=RES, samples=(2, 8), output=c)
    with pytest.raises(musa.MergeError, match="its seed is 5") as e:
        musa.merge([a, b])
    assert e.value.file == str(b)
    with pytest.raises(musa.MergeError, match=r"its samples 2:8 overlap .*a\.exr's 0:4") as e:
        musa.merge([c, a])
    assert e.value.file == str(c) and "\n" not in str(e.value)
    with pytest.raises(musa.MergeError, match="nothere.exr"):
        musa.merge([tmp_path / "nothere.exr"])
    with pytest.raises(ValueError, match="--samples: expected A:B"):
        scene.render(spp=8, resolution=RES, samples=(4, 9))
    with pytest.raises(ValueError, match="--samples: expected A:B"):
        scene.render(spp=8, resolution=RES, samples=(4, 4))
