"""Rendering across machines on a Ray cluster.

    python -m musa.ray render scene.json --spp 1024 -o out.exr [--address auto]
    musa-ray render frame*.json --spp 256 -o "out/frame{frame:04d}.exr"

The driver loads each scene (checking it as ``musa render`` does), ships the scene file
and every file it reads to the workers through Ray's object store (workers need no shared
file system), and cuts the render into tasks of whole passes of the renderer's plan
(``musa.pass_plan``). Each task renders its passes as parts (``Scene.render(samples=...)``)
and returns them; the driver checks each part (scene, seed, spp, range, size, window) and
merges it (``musa.Merger``), so the image is, bit for bit, the one ``musa render`` gives on
one machine, whatever the number of tasks, workers or retries. A task whose worker dies is
retried by Ray and merged once; the merged film is checkpointed at intervals, and a driver
that was killed continues from its checkpoint with ``--resume``.

The driver runs in Python; the render itself runs in the workers' C++ core.
"""
from __future__ import annotations

import argparse
import hashlib
import os
import signal
import sys
import tempfile
import time
from typing import Dict, List, Optional, Sequence, Tuple

import ray

import musa

Range = Tuple[int, int]

#: How often a task whose part was rejected is sent again before the render fails.
REJECTED_TRIES = 3


# ---------------------------------------------------------------------------------------
# What is shipped: a scene and the files it reads, by path relative to their common folder.


class SceneBundle:
    """A scene file and every file it reads (Scene.files), read into memory with their
    layout relative to a common folder, so a worker rebuilds them anywhere and the
    scene's relative paths resolve as on the driver."""

    def __init__(self, path: str):
        path = os.path.abspath(path)
        self.scene = musa.load_file(path)  # a scene error stops here, on the driver
        self.path = path
        files = [path] + [os.path.abspath(f) for f in self.scene.files]
        root = os.path.commonpath([os.path.dirname(f) for f in files])
        self.relative = os.path.relpath(path, root)
        self.files: Dict[str, bytes] = {}
        digest = hashlib.sha256()
        for f in files:
            rel = os.path.relpath(f, root)
            with open(f, "rb") as fh:
                data = fh.read()
            self.files[rel] = data
            digest.update(rel.encode() + b"\0" + hashlib.sha256(data).digest())
        self.key = digest.hexdigest()[:24]

    @property
    def size(self) -> int:
        return sum(len(d) for d in self.files.values())


_worker_scenes: Dict[str, "musa.Scene"] = {}


def _worker_scene(bundle: dict) -> "musa.Scene":
    """The bundle's scene, rebuilt once per worker process into a folder of its own."""
    scene = _worker_scenes.get(bundle["key"])
    if scene is None:
        folder = tempfile.mkdtemp(prefix="musa-ray-" + bundle["key"][:8] + "-")
        refs = list(bundle["files"].values())
        for rel, data in zip(bundle["files"].keys(), ray.get(refs)):
            target = os.path.join(folder, rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "wb") as fh:
                fh.write(data)
        scene = musa.load_file(os.path.join(folder, bundle["scene"]))
        _worker_scenes[bundle["key"]] = scene
    return scene


@ray.remote(max_retries=3)
def _render_passes(bundle: dict, passes: List[Range], settings: dict, task_log: Optional[str]) -> List[bytes]:
    """Renders each pass as a part of the render; returns their EXRs."""
    if task_log:
        with open(os.path.join(task_log, f"{os.getpid()}-{passes[0][0]}"), "w") as fh:
            fh.write(f"{os.getpid()} {bundle['scene']} {passes}\n")
    scene = _worker_scene(bundle)
    out = []
    with tempfile.TemporaryDirectory(prefix="musa-part-") as d:
        for a, b in passes:
            path = os.path.join(d, f"{a}.exr")
            scene.render(samples=(a, b), output=path, **settings)
            with open(path, "rb") as fh:
                out.append(fh.read())
    return out


# ---------------------------------------------------------------------------------------
# The driver.


def split(passes: List[Range], tasks: int) -> List[List[Range]]:
    """Consecutive passes grouped into at most `tasks` groups of about equal samples."""
    if tasks >= len(passes):
        return [[p] for p in passes]
    tasks = max(1, tasks)
    total = sum(b - a for a, b in passes)
    groups: List[List[Range]] = [[]]
    done = 0
    for a, b in passes:
        # Start a new group once this one has its share (and groups remain).
        if groups[-1] and done >= total * len(groups) / tasks and len(groups) < tasks:
            groups.append([])
        groups[-1].append((a, b))
        done += b - a
    return groups


class Frame:
    """One image of the render: its scene, outputs, checkpoint and merger."""

    def __init__(self, index: int, scene_path: str, outputs: List[str]):
        self.index = index
        self.bundle = SceneBundle(scene_path)
        self.outputs = outputs
        exr = next((o for o in outputs if o.lower().endswith(".exr")), outputs[0])
        self.checkpoint = os.path.splitext(exr)[0] + ".checkpoint.exr"
        self.merger = musa.Merger(0)
        self.expected: dict = {}
        self.done = False


class RayRender:
    """A render of one or more scenes (the frames of an animation) on a Ray cluster.

    spp, seed, resolution (width, height) and crop (x0, y0, x1, y1) override each scene
    file's as in Scene.render. tasks: at most this many tasks per frame (default: one per
    pass of the plan); cpus_per_task: the threads each task renders with (Ray schedules by
    it). checkpoint_seconds: how often the merged film of each frame is written to
    OUT.checkpoint.exr; resume: continue from those files. task_log: a folder where each
    task notes its process id and passes when it starts (to watch, or test, a cluster).
    """

    def __init__(
        self,
        scenes: Sequence[str],
        outputs: Sequence[str],
        spp: Optional[int] = None,
        seed: Optional[int] = None,
        resolution: Optional[Tuple[int, int]] = None,
        crop: Optional[Tuple[int, int, int, int]] = None,
        tasks: Optional[int] = None,
        cpus_per_task: int = 1,
        checkpoint_seconds: float = 60.0,
        resume: bool = False,
        progress: bool = True,
        task_log: Optional[str] = None,
    ):
        if not scenes:
            raise ValueError("no scene given")
        if len(scenes) > 1 and not all("{frame" in o for o in outputs):
            raise ValueError('several scenes need outputs with a frame number, e.g. "out/frame{frame:04d}.exr"')
        if cpus_per_task < 1:
            raise ValueError("cpus_per_task: expected at least 1")
        if tasks is not None and tasks < 1:
            raise ValueError("tasks: expected at least 1")
        self.frames = [Frame(i, s, [o.format(frame=i) for o in outputs]) for i, s in enumerate(scenes)]
        self.settings = dict(spp=spp, seed=seed, resolution=resolution, crop=crop, threads=cpus_per_task)
        self.tasks = tasks
        self.cpus_per_task = cpus_per_task
        self.checkpoint_seconds = checkpoint_seconds
        self.resume = resume
        self.progress = progress
        self.task_log = task_log
        #: Counts of the last run: tasks sent, parts merged, parts rejected, and seconds.
        self.stats = dict(tasks=0, parts=0, rejected=0, seconds=0.0, shipped_bytes=0, ship_seconds=0.0,
                          merge_seconds=0.0)
        self._work = tempfile.mkdtemp(prefix="musa-ray-driver-")

    # -- what a part must be ------------------------------------------------------------

    def _expect(self, frame: Frame) -> None:
        """The record every part of the frame must carry, from a one-sample probe of the
        settings on the driver (the same code that checks them on the command line)."""
        scene = frame.bundle.scene
        probe = os.path.join(self._work, f"probe{frame.index}.exr")
        s = dict(self.settings, threads=1)
        spp = s["spp"] or scene.spp
        s["spp"] = spp
        # A one-pixel crop of the first sample checks every setting without rendering.
        x0, y0 = (s["crop"] or (0, 0, 1, 1))[:2]
        scene.render(**dict(s, crop=(x0, y0, x0 + 1, y0 + 1)), samples=(0, 1), output=probe)
        info = musa.part_info(probe)
        frame.spp = spp
        frame.expected = dict(scene_hash=scene.hash, seed=info["seed"], spp=spp, resolution=info["resolution"])
        res = info["resolution"]
        frame.expected["window"] = tuple(s["crop"]) if s["crop"] else (0, 0, res[0], res[1])
        # What every task of the frame renders with: the same spp and seed, whatever the
        # worker's defaults.
        frame.settings = dict(self.settings, spp=spp, seed=info["seed"])

    def check(self, frame: Frame, passes: Range, path: str) -> None:
        """Raises musa.MergeError unless the part at `path` is the one asked for."""
        info = musa.part_info(path)
        want = dict(frame.expected, samples=tuple(passes), finished=True)
        for key, value in want.items():
            got = tuple(info[key]) if isinstance(info[key], (list, tuple)) else info[key]
            if got != value:
                raise musa.MergeError(f"{path}: rejected: its {key} is {got!r}, not {value!r}")

    def accept(self, frame: Frame, passes: List[Range], parts: List[bytes]) -> None:
        """Checks and merges the parts a task returned (one per pass); raises
        musa.MergeError, merging none of them, if any is not what was asked for."""
        if len(parts) != len(passes):
            raise musa.MergeError(f"task of frame {frame.index}: rejected: {len(parts)} parts for {len(passes)} passes")
        paths = []
        for (a, b), data in zip(passes, parts):
            path = os.path.join(self._work, f"f{frame.index}-{a}-{b}.exr")
            with open(path, "wb") as fh:
                fh.write(data)
            self.check(frame, (a, b), path)
            paths.append(path)
        for path in paths:
            frame.merger.add(path)
            os.remove(path)
            self.stats["parts"] += 1

    # -- running --------------------------------------------------------------------------

    def _plan(self, frame: Frame) -> List[List[Range]]:
        start = 0
        if self.resume and os.path.exists(frame.checkpoint):
            info = musa.part_info(frame.checkpoint)
            for key in ("scene_hash", "seed", "spp", "resolution", "window"):
                got = tuple(info[key]) if isinstance(info[key], (list, tuple)) else info[key]
                if got != frame.expected[key]:
                    raise musa.MergeError(f"{frame.checkpoint}: cannot resume: its {key} is {got!r}, not {frame.expected[key]!r}")
            if info["samples"][0] != 0:
                raise musa.MergeError(f"{frame.checkpoint}: cannot resume: it does not start at sample 0")
            frame.merger.add(frame.checkpoint)
            start = frame.merger.run_end
            self._say(f"frame {frame.index}: resuming {frame.checkpoint} at {start} of {frame.spp} spp")
        if start >= frame.spp:
            return []
        passes = musa.pass_plan(frame.spp, start)
        return split(passes, self.tasks or len(passes))

    def _say(self, text: str) -> None:
        if self.progress:
            sys.stderr.write("\r\033[K" if sys.stderr.isatty() else "")
            print(text, file=sys.stderr, flush=True)

    def run(self) -> dict:
        """Renders every frame and writes its outputs; returns the stats. A KeyboardInterrupt
        writes each frame's checkpoint first (resume=True continues from it)."""
        started = time.monotonic()
        if not ray.is_initialized():
            raise RuntimeError("Ray is not initialised: call ray.init() first (musa-ray does)")
        pending: Dict["ray.ObjectRef", Tuple[Frame, List[Range], int]] = {}
        remote = _render_passes.options(num_cpus=self.cpus_per_task)
        total = samples_done = 0
        for frame in self.frames:
            self._expect(frame)
            groups = self._plan(frame)
            pixels = _pixels(frame.expected["window"])
            total += frame.spp * pixels
            samples_done += frame.merger.run_end * pixels
            if not groups:
                continue
            t = time.monotonic()
            files = {rel: ray.put(data) for rel, data in frame.bundle.files.items()}
            self.stats["shipped_bytes"] += frame.bundle.size
            bundle = ray.put(dict(key=frame.bundle.key, scene=frame.bundle.relative, files=files))
            self.stats["ship_seconds"] += time.monotonic() - t
            frame.bundle_ref = bundle
            for passes in groups:
                ref = remote.remote(bundle, passes, frame.settings, self.task_log)
                pending[ref] = (frame, passes, 0)
                self.stats["tasks"] += 1
        base_done = samples_done
        last_checkpoint = time.monotonic()
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=1.0)
                for ref in ready:
                    frame, passes, tries = pending.pop(ref)
                    parts = ray.get(ref)
                    try:
                        t = time.monotonic()
                        self.accept(frame, passes, parts)
                        self.stats["merge_seconds"] += time.monotonic() - t
                        samples_done += sum(b - a for a, b in passes) * _pixels(frame.expected["window"])
                    except musa.MergeError as e:
                        self.stats["rejected"] += 1
                        self._say(f"warning: {e}")
                        if tries + 1 >= REJECTED_TRIES:
                            raise
                        retry = remote.remote(frame.bundle_ref, passes, frame.settings, self.task_log)
                        pending[retry] = (frame, passes, tries + 1)
                        self.stats["tasks"] += 1
                    self._finish_if_done(frame)
                now = time.monotonic()
                if now - last_checkpoint >= self.checkpoint_seconds:
                    self._write_checkpoints()
                    last_checkpoint = now
                self._show(samples_done, base_done, total, started)
        except BaseException:
            for ref in pending:
                ray.cancel(ref, force=True)
            self._write_checkpoints()
            raise
        for frame in self.frames:
            self._finish_if_done(frame)
        self.stats["seconds"] = time.monotonic() - started
        self._show(samples_done, base_done, total, started, end=True)
        return dict(self.stats)

    def _finish_if_done(self, frame: Frame) -> None:
        if frame.done or frame.merger.run_end < frame.spp:
            return
        frame.merger.write(frame.outputs)
        frame.done = True
        if os.path.exists(frame.checkpoint):
            os.remove(frame.checkpoint)
        for o in frame.outputs:
            self._say(f"wrote {o}")

    def _write_checkpoints(self) -> None:
        for frame in self.frames:
            if not frame.done and frame.merger.info() is not None:
                frame.merger.write(frame.checkpoint)

    def _show(self, done: int, base: int, total: int, started: float, end: bool = False) -> None:
        if not self.progress:
            return
        elapsed = time.monotonic() - started
        rate = (done - base) / elapsed if elapsed > 0 else 0.0
        eta = (total - done) / rate if rate > 0 else float("inf")
        frames = sum(f.done for f in self.frames)
        spp = f"{self.frames[0].merger.run_end}/{self.frames[0].spp} spp" if len(self.frames) == 1 else f"{frames}/{len(self.frames)} frames"
        line = (f"{100.0 * done / max(total, 1):5.1f}% {spp}, {_count(rate)}samples/s, "
                f"{elapsed:.0f} s, ETA {'-' if eta == float('inf') else f'{eta:.0f} s'}")
        if sys.stderr.isatty() and not end:
            sys.stderr.write("\r\033[K" + line)
            sys.stderr.flush()
        elif end or elapsed - getattr(self, "_shown", -1e9) >= 10:  # a log: a line every 10 s
            self._shown = elapsed
            print(("\r\033[K" if sys.stderr.isatty() else "") + line, file=sys.stderr, flush=True)


def _pixels(window) -> int:
    return (window[2] - window[0]) * (window[3] - window[1])


def _count(x: float) -> str:
    for unit, scale in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if x >= scale:
            return f"{x / scale:.2f} {unit}"
    return f"{x:.0f} "


# ---------------------------------------------------------------------------------------
# The command line.


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="musa-ray", description="Render musa scenes on a Ray cluster")
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("render", help="Render one scene, or several as the frames of an animation")
    r.add_argument("scenes", nargs="+", help="Scene files (darts JSON); several: one frame each")
    r.add_argument("-o", "--output", action="append", required=True,
                   help='Output image(s), by extension; with several scenes a pattern such as "frame{frame:04d}.exr"')
    r.add_argument("--spp", type=int, help="Samples per pixel (default: the scene's)")
    r.add_argument("--seed", type=int, help="Random seed (default: the scene's, 53 as darts)")
    r.add_argument("--resolution", help="Image size WxH")
    r.add_argument("--crop", help="Render only pixels X0,Y0,X1,Y1")
    r.add_argument("--tasks", type=int, help="At most this many tasks per frame (default: one per pass of the plan)")
    r.add_argument("--cpus-per-task", type=int, default=1, help="Threads of each task (Ray schedules by it)")
    r.add_argument("--checkpoint", type=float, default=60.0, help="Write OUT.checkpoint.exr every SECONDS (default 60)")
    r.add_argument("--resume", action="store_true", help="Continue from OUT.checkpoint.exr where it exists")
    r.add_argument("--address", help="Ray cluster address (default: start a local one; 'auto': the running one)")
    r.add_argument("--num-cpus", type=int, help="CPUs of the local cluster started when no --address is given")
    r.add_argument("-q", "--quiet", action="store_true", help="No progress output")
    args = parser.parse_args(argv)

    try:
        resolution = _ints(args.resolution, 2, "--resolution", "WxH") if args.resolution else None
        crop = _ints(args.crop, 4, "--crop", "X0,Y0,X1,Y1") if args.crop else None
        job = RayRender(args.scenes, args.output, spp=args.spp, seed=args.seed, resolution=resolution, crop=crop,
                        tasks=args.tasks, cpus_per_task=args.cpus_per_task, checkpoint_seconds=args.checkpoint,
                        resume=args.resume, progress=not args.quiet)
    except (musa.SceneError, musa.MergeError, ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    init = dict(address=args.address) if args.address else dict(num_cpus=args.num_cpus, include_dashboard=False)
    ray.init(logging_level="ERROR", log_to_driver=False, **init)
    signal.signal(signal.SIGTERM, signal.default_int_handler)  # killed politely: checkpoint as on Ctrl-C
    try:
        job.run()
    except KeyboardInterrupt:
        print("\ninterrupted: checkpoints written; continue with --resume", file=sys.stderr)
        return 130
    except (musa.SceneError, musa.MergeError, ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    finally:
        ray.shutdown()
    return 0


def _ints(text: str, n: int, option: str, form: str) -> tuple:
    parts = text.replace("x", ",").replace("X", ",").split(",") if n == 2 else text.split(",")
    try:
        values = tuple(int(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != n:
        raise ValueError(f"{option}: expected {form}, got {text!r}")
    return values


if __name__ == "__main__":
    sys.exit(main())
