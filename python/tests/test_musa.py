"""The Python package: loading, rendering, errors, interruption, the GIL, memory, images."""
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import musa

SMALL = (48, 36)


def example_scenes(root):
    scenes = sorted((root / "scenes").rglob("*.json")) + [root / "bench" / "envmap_sphere.json"]
    assert len(scenes) >= 20
    return scenes


def test_every_example_scene_renders_the_same_from_a_file_and_from_a_dict(root):
    for path in example_scenes(root):
        from_file = musa.load_file(path).render(spp=1, resolution=SMALL, seed=3)
        d = musa.load_json(path)
        from_dict = musa.load_dict(d, base_dir=path.parent, name=path.name).render(spp=1, resolution=SMALL, seed=3)
        assert from_file.shape == (SMALL[1], SMALL[0], 3) and from_file.dtype == np.float32
        assert np.array_equal(from_file, from_dict), path
        assert np.isfinite(from_file).all() and from_file.max() > 0, path


@pytest.mark.parametrize("scene", ["cornell_box.json", "media/cloud.json", "detail.json"])
def test_the_same_pixels_as_the_command_line(root, musa_cli, tmp_path, scene):
    out = tmp_path / "cli.exr"
    subprocess.run([musa_cli, "render", str(root / "scenes" / scene), "--spp", "3", "--seed", "7",
                    "--resolution", "40x30", "--threads", "2", "-q", "-o", str(out)], check=True)
    cli = musa.read(out)
    for threads in (1, 2):
        py = musa.load_file(root / "scenes" / scene).render(spp=3, seed=7, resolution=(40, 30), threads=threads)
        assert np.array_equal(py, cli), (scene, threads)


def test_a_second_render_of_one_scene_object_is_the_same(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    a = scene.render(spp=2, resolution=SMALL)
    b = scene.render(spp=2, resolution=SMALL)
    assert np.array_equal(a, b)
    c = scene.render(spp=2, resolution=SMALL, seed=9)
    assert not np.array_equal(a, c)
    assert scene.resolution == (256, 256)  # the overrides did not change the scene


def test_the_batched_renderer_and_one_path_at_a_time_give_the_same_image(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    a = scene.render(spp=2, resolution=SMALL)
    assert scene.last_stats["batched"] is True
    b = scene.render(spp=2, resolution=SMALL, batched=False)
    assert scene.last_stats["batched"] is False
    assert np.array_equal(a, b)


def test_crop_is_the_window_of_the_full_image(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    full = scene.render(spp=2, resolution=SMALL)
    part = scene.render(spp=2, resolution=SMALL, crop=(8, 4, 30, 20))
    assert np.array_equal(part, full[4:20, 8:30])


BASE = {"camera": {"vfov": 40, "resolution": [16, 16]}, "integrator": {"type": "path_tracer_nee"}}


@pytest.mark.parametrize(
    "change, path, words",
    [
        ({"surfaces": [{"type": "sphere", "radius": "big"}]}, "surfaces[0].radius", "expected a positive number"),
        ({"surfaces": [{"type": "sphere", "radiuss": 1}]}, "surfaces[0].radiuss", 'did you mean "radius"'),
        ({"surfaces": [{"type": "shpere"}]}, "surfaces[0].type", 'did you mean "sphere"'),
        ({"surfaces": [{"type": "mesh", "filename": "missing.obj"}]}, "surfaces[0].filename", "not found"),
        ({"sampler": {"samples": 0}}, "sampler.samples", "expected samples between 1"),
    ],
)
def test_bad_dicts_raise_scene_errors_with_their_json_path(tmp_path, change, path, words):
    d = dict(BASE, **change)
    with pytest.raises(musa.SceneError) as info:
        musa.load_dict(d, base_dir=tmp_path, name="bad.json")
    e = info.value
    assert e.path == path, str(e)
    assert words in e.detail, str(e)
    assert e.file == str(tmp_path / "bad.json") and e.line >= 1 and e.column >= 1, str(e)
    assert str(e).startswith(f"{e.file}:{e.line}:{e.column}: {path}: ")
    assert isinstance(e, ValueError)


def test_a_missing_file_and_bad_settings(tmp_path, root):
    with pytest.raises(musa.SceneError, match="scene file not found"):
        musa.load_file(tmp_path / "nope.json")
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    with pytest.raises(ValueError, match="--spp"):
        scene.render(spp=0)
    with pytest.raises(ValueError, match="--crop"):
        scene.render(spp=1, resolution=(10, 10), crop=(0, 0, 11, 5))


def test_a_progress_callback_sees_each_pass_and_may_stop_the_render(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    seen = []

    def progress(done, total, elapsed):
        seen.append((done, total))
        assert elapsed >= 0
        return len(seen) < 2

    img = scene.render(spp=16, resolution=SMALL, progress=progress)
    assert seen == [(1, 16), (2, 16)]  # passes [0,1) and [1,2) of the plan
    assert scene.last_stats["spp_done"] == 2 and scene.last_stats["interrupted"]
    # The partial image is the first 2 samples of every pixel: a 2-spp render.
    assert np.array_equal(img, scene.render(spp=2, resolution=SMALL))
    assert not scene.last_stats["interrupted"]


def test_an_exception_in_the_callback_stops_the_render_and_propagates(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")

    def progress(done, total, elapsed):
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        scene.render(spp=8, resolution=SMALL, progress=progress)
    assert scene.render(spp=1, resolution=SMALL).shape == (SMALL[1], SMALL[0], 3)


def test_ctrl_c_raises_keyboard_interrupt_and_the_scene_renders_again(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    # Python leaves SIGINT ignored when it starts with it ignored (as a job a shell runs in the
    # background does): Ctrl-C must reach Python's handler, whatever started the tests.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            scene.render(spp=1 << 16, resolution=(256, 256))  # minutes, uninterrupted
    finally:
        signal.signal(signal.SIGINT, previous)
    assert time.monotonic() - start < 20
    timer.join()
    assert threading.active_count() == 1  # the render's worker thread is gone
    assert scene.render(spp=1, resolution=SMALL).max() > 0


def test_the_render_releases_the_gil(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    spp = 64
    while True:  # a render long enough to tell, whatever the machine's speed
        ticks[0] = 0
        scene.render(spp=spp, resolution=(128, 128), threads=1)
        if scene.last_stats["seconds"] > 0.3 or spp >= 1 << 14:
            break
        spp *= 4
    during = ticks[0]
    stop.set()
    t.join()
    assert scene.last_stats["seconds"] > 0.3, "the render was too short to tell"
    assert during > 20, f"the other thread ran {during} times during a {scene.last_stats['seconds']:.2f} s render"


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_memory_stays_flat_over_50_renders(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    for _ in range(5):
        scene.render(spp=1, resolution=(64, 64), aovs=True)
    before = rss_bytes()
    for _ in range(50):
        scene.render(spp=1, resolution=(64, 64), aovs=True)
        musa.load_file(root / "scenes" / "cornell_box.json")
    grown = rss_bytes() - before
    assert grown < 8 << 20, f"resident memory grew by {grown / 2**20:.1f} MiB over 50 renders"


def test_auxiliary_outputs(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    out = scene.render(spp=4, resolution=(40, 40), aovs=True)  # square: the box fills the frame
    assert set(out) == {"color", "albedo", "normal", "depth", "variance"}
    depth = out.pop("depth")
    for k, a in out.items():
        assert a.shape == (40, 40, 3) and a.dtype == np.float32, k
    # The Cornell box's camera stands 800 in front of its open side and 1359 from its back
    # wall (scenes/cornell_box.json): what the pixels see lies between, the boxes nearer.
    assert depth.shape == (40, 40) and depth.dtype == np.float32
    assert (depth > 0).mean() > 0.9 and depth.max() < 1500
    assert 800 < depth[20, 20] < 1359
    assert np.array_equal(out["color"], scene.render(spp=4, resolution=(40, 40)))
    assert (out["variance"] >= 0).all() and out["variance"].max() > 0
    n = np.linalg.norm(out["normal"], axis=2)
    assert ((n > 0.5) & (n < 1.01)).mean() > 0.85  # unit normals (averaged over 16 samples at edges)
    assert 0 < out["albedo"].max() <= 1.0


@pytest.mark.parametrize("ext", [".exr", ".pfm", ".hdr", ".png"])
def test_read_and_write_round_trip(tmp_path, ext):
    rng = np.random.default_rng(1)
    img = rng.random((9, 13, 3), dtype=np.float32)
    path = tmp_path / ("img" + ext)
    musa.write(path, img)
    back = musa.read(path)
    assert back.shape == img.shape and back.dtype == np.float32
    tolerance = {".exr": 0, ".pfm": 0, ".hdr": 0.01, ".png": 0.01}[ext]
    assert np.abs(back - img).max() <= tolerance
    with pytest.raises(ValueError):
        musa.write(tmp_path / "bad.exr", img[:, :, :2])
    with pytest.raises(OSError):
        musa.read(tmp_path / "missing.exr")


def test_examples_run(root, tmp_path):
    env = dict(os.environ, MUSA_EXAMPLE_SMALL="1", MPLBACKEND="Agg")
    for script in ["roughness_sweep.py", "convergence.py"]:
        out = tmp_path / (script[:-3] + ".png")
        subprocess.run([sys.executable, str(root / "examples" / "python" / script), "-o", str(out)], check=True,
                       env=env, cwd=tmp_path)
        img = musa.read(out)
        assert img.shape[0] > 10 and img.shape[1] > 10 and img.max() > 0, script


def test_denoising_with_either_filter(root):
    scene = musa.load_file(root / "scenes" / "cornell_box.json")
    raw = scene.render(spp=4, resolution=(48, 48))
    for method in ("musa", "oidn"):
        out = scene.render(spp=4, resolution=(48, 48), aovs=True, denoise=method)
        assert out["denoiser"] == method
        assert np.array_equal(out["color"], raw)
        d = out["denoised"]
        assert d.shape == raw.shape and np.isfinite(d).all()
        # smoother than the raw image: less energy between neighbours
        assert np.abs(np.diff(d, axis=1)).mean() < 0.7 * np.abs(np.diff(raw, axis=1)).mean(), method
        assert np.array_equal(scene.render(spp=4, resolution=(48, 48), denoise=method), d)


def test_a_missing_oidn_is_a_one_line_runtime_error(root):
    code = (
        "import musa\n"
        "s = musa.load_file(%r)\n"
        "try:\n"
        "    s.render(spp=1, resolution=(8, 8), denoise='oidn')\n"
        "except RuntimeError as e:\n"
        "    print('ERR', e)\n" % str(root / "scenes" / "cornell_box.json")
    )
    env = dict(os.environ, MUSA_OIDN_LIBRARY="/nonexistent/libOpenImageDenoise.so.2")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.startswith("ERR Open Image Denoise not found") and out.count("\n") == 1, out
