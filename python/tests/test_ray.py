"""The Ray driver (musa.ray) on a local Ray cluster on loopback with two worker
processes: the image of a distributed render is the single-process render's bit for bit;
workers need no shared files; a worker killed mid-task is retried and its samples merged
once; a killed driver resumes from its checkpoint to the same image; a part for the wrong
scene, seed or range is rejected, not merged; frames of an animation are tasks too."""
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

ray = pytest.importorskip("ray", reason="Ray is not installed: make test installs ray==2.61.0 into build/venv, and "
                          "it could not be installed on this machine")

import musa  # noqa: E402
import musa.ray as mray  # noqa: E402

RES = (48, 36)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A Ray cluster of one node on loopback with two CPUs (two worker processes for tasks
    of one thread), and this process its driver."""
    ray_cli = os.path.join(os.path.dirname(sys.executable), "ray")
    address = f"127.0.0.1:{free_port()}"
    temp = tmp_path_factory.mktemp("ray")
    subprocess.run([ray_cli, "start", "--head", "--node-ip-address", "127.0.0.1", "--port", address.split(":")[1],
                    "--num-cpus", "2", "--include-dashboard", "false", "--disable-usage-stats",
                    "--object-store-memory", str(100 * 1024 * 1024), "--temp-dir", str(temp)],
                   check=True, capture_output=True)
    try:
        ray.init(address=address, logging_level="ERROR", log_to_driver=False)
        yield address
    finally:
        ray.shutdown()
        subprocess.run([ray_cli, "stop", "--force"], capture_output=True)


def cornell(root):
    return str(root / "scenes" / "cornell_box.json")


def cornell_with_fov(root, folder, name, fov):
    """A copy of the Cornell box (meshes and all) in `folder` with another field of view."""
    if not (folder / "meshes" / "cbox").exists():
        shutil.copytree(root / "scenes" / "meshes" / "cbox", folder / "meshes" / "cbox")
    path = folder / name
    text = open(cornell(root)).read()
    assert '"vfov": 39.3077' in text
    path.write_text(text.replace('"vfov": 39.3077', f'"vfov": {fov}'))
    return path


@pytest.mark.parametrize("tasks", [None, 3])
def test_a_distributed_render_is_the_single_process_render(cluster, root, tmp_path, tasks):
    out = tmp_path / "out.exr"
    job = mray.RayRender([cornell(root)], [str(out), str(tmp_path / "out.png")], spp=40, seed=3, resolution=RES,
                         tasks=tasks, progress=False)
    stats = job.run()
    assert stats["tasks"] == (tasks or len(musa.pass_plan(40))) and stats["rejected"] == 0
    assert stats["parts"] == len(musa.pass_plan(40))  # one per pass, whatever the tasks
    single = musa.load_file(cornell(root)).render(spp=40, seed=3, resolution=RES)
    assert np.array_equal(musa.read(out), single)
    assert (tmp_path / "out.png").exists() and not (tmp_path / "out.checkpoint.exr").exists()
    # The file is the one musa render writes: a finished render, without sums.
    assert musa.part_info(out)["samples"] == (0, 40)


def test_workers_need_no_shared_files(cluster, root, tmp_path):
    # A scene of meshes, textures and an OBJ's material library, copied and then removed
    # once the driver has read it: the workers render from what was shipped.
    copy = tmp_path / "scenes"
    shutil.copytree(root / "scenes" / "meshes", copy / "meshes")
    shutil.copytree(root / "scenes" / "textures", copy / "textures")
    shutil.copy(root / "scenes" / "banana.json", copy / "banana.json")
    single = musa.load_file(copy / "banana.json").render(spp=8, resolution=RES)
    job = mray.RayRender([str(copy / "banana.json")], [str(tmp_path / "out.exr")], spp=8, resolution=RES,
                         progress=False)
    assert any(f.endswith(".png") or f.endswith(".jpg") for f in job.frames[0].bundle.files)
    assert any(f.endswith(".obj") for f in job.frames[0].bundle.files)
    shutil.rmtree(copy)
    job.run()
    assert np.array_equal(musa.read(tmp_path / "out.exr"), single)


def test_a_worker_killed_mid_task_is_retried_and_counted_once(cluster, root, tmp_path):
    log = tmp_path / "tasks"
    log.mkdir()
    killed = []

    def kill_first_worker():
        deadline = time.monotonic() + 60
        while not killed and time.monotonic() < deadline:
            for name in os.listdir(log):
                pid = int(name.split("-")[0])
                os.kill(pid, signal.SIGKILL)
                killed.append((pid, name))
                return
            time.sleep(0.005)

    watcher = threading.Thread(target=kill_first_worker)
    watcher.start()
    job = mray.RayRender([cornell(root)], [str(tmp_path / "out.exr")], spp=128, seed=5, resolution=(96, 72), tasks=2,
                         progress=False, task_log=str(log))
    stats = job.run()
    watcher.join()
    assert killed, "no task started"
    pid, first = killed[0]
    starts = sorted(os.listdir(log))
    # The killed task ran again in another process, and its passes were merged once.
    again = [n for n in starts if n.split("-")[1] == first.split("-")[1] and n != first]
    assert again, starts
    assert stats["parts"] == len(musa.pass_plan(128)) and stats["rejected"] == 0
    single = musa.load_file(cornell(root)).render(spp=128, seed=5, resolution=(96, 72))
    assert np.array_equal(musa.read(tmp_path / "out.exr"), single)


def test_a_killed_driver_resumes_from_its_checkpoint(cluster, root, tmp_path):
    out = tmp_path / "out.exr"
    ckpt = tmp_path / "out.checkpoint.exr"
    cmd = [sys.executable, "-m", "musa.ray", "render", cornell(root), "--spp", "160", "--seed", "2", "--resolution",
           "96x72", "--tasks", "10", "--checkpoint", "0", "--address", cluster, "-q", "-o", str(out)]
    driver = subprocess.Popen(cmd)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and driver.poll() is None:
        if ckpt.exists() and musa.part_info(ckpt)["samples"][1] >= 16:
            break
        time.sleep(0.01)
    assert driver.poll() is None, "the driver finished before it could be killed"
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    saved = musa.part_info(ckpt)
    assert 0 < saved["samples"][1] < 160 and not out.exists()
    r = subprocess.run(cmd + ["--resume"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    single = musa.load_file(cornell(root)).render(spp=160, seed=2, resolution=(96, 72))
    assert np.array_equal(musa.read(out), single)
    assert not ckpt.exists()


def test_a_wrong_part_is_rejected_not_merged(root, tmp_path):
    scene = musa.load_file(cornell(root))
    job = mray.RayRender([cornell(root)], [str(tmp_path / "out.exr")], spp=8, seed=3, resolution=RES, progress=False)
    frame = job.frames[0]
    job._expect(frame)

    other = cornell_with_fov(root, tmp_path, "other.json", 41)

    def part(name, of=scene, **kw):
        path = tmp_path / f"{name}.exr"
        settings = dict(spp=8, seed=3, resolution=RES)
        settings.update(kw)
        of.render(output=path, **settings)
        return path.read_bytes()

    wrong = {
        "seed": part("seed", seed=4, samples=(0, 4)),
        "samples": part("range", samples=(0, 2)),
        "resolution": part("size", resolution=(40, 30), samples=(0, 4)),
        "scene_hash": part("scene", of=musa.load_file(other), samples=(0, 4)),
    }
    for key, data in wrong.items():
        with pytest.raises(musa.MergeError, match=f"rejected: its {key} is"):
            job.accept(frame, [(0, 4)], [data])
        assert frame.merger.run_end == 0 and frame.merger.info() is None
    with pytest.raises(musa.MergeError, match="2 parts for 1 passes"):
        job.accept(frame, [(0, 4)], [wrong["seed"], wrong["seed"]])
    job.accept(frame, [(0, 4)], [part("right", samples=(0, 4))])
    assert frame.merger.run_end == 4
    with pytest.raises(musa.MergeError, match="overlap"):  # the same part twice is merged once
        job.accept(frame, [(0, 4)], [part("again", samples=(0, 4))])


def test_frames_of_an_animation_are_tasks_too(cluster, root, tmp_path):
    frames = []
    for i, fov in enumerate((35, 45)):
        frames.append(str(cornell_with_fov(root, tmp_path, f"f{i}.json", fov)))
    pattern = str(tmp_path / "frame{frame:02d}.exr")
    stats = mray.RayRender(frames, [pattern], spp=20, resolution=RES, progress=False).run()
    assert stats["parts"] == 2 * len(musa.pass_plan(20))
    for i, path in enumerate(frames):
        single = musa.load_file(path).render(spp=20, resolution=RES)
        assert np.array_equal(musa.read(tmp_path / f"frame{i:02d}.exr"), single)


def test_command_line_errors_are_one_line(tmp_path):
    r = subprocess.run([sys.executable, "-m", "musa.ray", "render", str(tmp_path / "missing.json"), "-o",
                        str(tmp_path / "x.exr")], capture_output=True, text=True)
    assert r.returncode == 1
    assert r.stderr.startswith("error: ") and r.stderr.count("\n") == 1 and "missing.json" in r.stderr, r.stderr
    r = subprocess.run([sys.executable, "-m", "musa.ray", "render", "a.json", "b.json", "-o", "x.exr"],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "frame number" in r.stderr, r.stderr
