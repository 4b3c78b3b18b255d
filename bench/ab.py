#!/usr/bin/env python3
"""Two musa binaries, or musa from the command line against musa from Python, rendering
the same scenes at the same settings in interleaved rounds (A, B, A, B, ...), so that a
machine whose speed drifts slows both alike. Reports per scene the medians of each side's
render seconds (from musa's summary line, or Scene.last_stats), the ratio of the medians
and the median of the per-round ratios, and the machine's vector ISA.

    bench/ab.py --a /tmp/old/build/release/musa --b build/release/musa      # two builds
    build/venv/bin/python bench/ab.py --b python                              # CLI vs Python
    bench/ab.py --b build/release/musa --a-flags=--one-path                  # one path vs batched
    bench/ab.py --b build/release/musa --b-accel '{"robust": false}'        # a scene's accelerator keys
"""
import argparse
import json
import os
import pathlib
import re
import statistics
import subprocess
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENES = ["scenes/cornell_box.json", "bench/envmap_sphere.json", "scenes/media/blue_media.json"]


def isa():
    flags = set()
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
                break
    model = ""
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    widest = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE4.2" if "sse4_2" in flags else "SSE2"
    return f"{model}; widest vector ISA {widest}; {os.cpu_count()} threads"


def cli_seconds(binary, scene, args, out):
    stats = out + ".json"
    t0 = time.perf_counter()
    r = subprocess.run([binary, "render", str(ROOT / scene), *args, "-q", "-o", out, "--stats", stats],
                       capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode == 0 and os.path.exists(stats):
        with open(stats) as f:
            return json.load(f)["seconds"], wall
    # A build without --stats: its summary line (0.1 s resolution).
    t0 = time.perf_counter()
    r = subprocess.run([binary, "render", str(ROOT / scene), *args, "-o", out], capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    m = re.search(r"at \d+ spp in ([\d.]+)s", r.stderr)
    if not m:
        raise SystemExit(f"no summary line from {binary}:\n{r.stderr}")
    return float(m.group(1)), wall


def with_accelerator(scene, keys, made):
    """The scene with `keys` merged into its "accelerator", written beside it (its relative
    paths keep their meaning) as a hidden file that main() removes; the scene itself if none."""
    if not keys:
        return scene
    text = (ROOT / scene).read_text()
    doc = json.loads(re.sub(r"^\s*//.*$", "", text, flags=re.M))  # (darts scenes may open with // lines)
    doc.setdefault("accelerator", {}).update(keys)
    path = (ROOT / scene).with_name(f".ab_{len(made)}_{pathlib.Path(scene).name}")
    path.write_text(json.dumps(doc))
    made.append(path)
    return str(path.relative_to(ROOT))


def python_seconds(scene, spp, res, out):
    import musa

    t0 = time.perf_counter()
    s = musa.load_file(ROOT / scene)
    img = s.render(spp=spp, resolution=res, seed=1)
    musa.write(out, img)
    return s.last_stats["seconds"], time.perf_counter() - t0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--a", default=str(ROOT / "build" / "release" / "musa"), help="a musa binary")
    p.add_argument("--b", default="python", help="another musa binary, or 'python' for the Python package")
    p.add_argument("--rounds", type=int, default=8)
    p.add_argument("--spp", type=int, default=16)
    p.add_argument("--resolution", default="256x256")
    p.add_argument("--scenes", nargs="*", default=SCENES)
    p.add_argument("--a-flags", default="", help="more `musa render` flags for A (e.g. --one-path)")
    p.add_argument("--b-flags", default="", help="more `musa render` flags for B")
    p.add_argument("--a-accel", default="", help="JSON merged into each scene's \"accelerator\" for A")
    p.add_argument("--b-accel", default="", help="the same for B")
    args = p.parse_args()
    a_accel, b_accel = (json.loads(x) if x else {} for x in (args.a_accel, args.b_accel))
    res = tuple(int(v) for v in args.resolution.split("x"))
    cli_args = ["--spp", str(args.spp), "--resolution", args.resolution, "--seed", "1"]
    print(isa())
    print(f"A = {args.a} {args.a_flags} {args.a_accel}; B = {args.b} {args.b_flags} {args.b_accel}; "
          f"{args.rounds} interleaved rounds, {args.spp} spp at {args.resolution}")
    print("| scene | A median s | B median s | B/A ratio of medians | median of B/A ratios | A wall | B wall |")
    print("|---|---|---|---|---|---|---|")
    made = []
    try:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "x.exr")
            for scene in args.scenes:
                scene_a, scene_b = with_accelerator(scene, a_accel, made), with_accelerator(scene, b_accel, made)
                a, b, aw, bw = [], [], [], []
                for _ in range(args.rounds):
                    ta, wa = cli_seconds(args.a, scene_a, cli_args + args.a_flags.split(), out)
                    if args.b == "python":
                        tb, wb = python_seconds(scene_b, args.spp, res, out)
                    else:
                        tb, wb = cli_seconds(args.b, scene_b, cli_args + args.b_flags.split(), out)
                    a.append(ta), b.append(tb), aw.append(wa), bw.append(wb)
                ma, mb = statistics.median(a), statistics.median(b)
                ratios = statistics.median([y / x for x, y in zip(a, b)])
                print(f"| {scene} | {ma:.3f} | {mb:.3f} | {mb / ma:.3f} | {ratios:.3f} | "
                      f"{statistics.median(aw):.3f} | {statistics.median(bw):.3f} |", flush=True)
    finally:
        for path in made:
            path.unlink(missing_ok=True)


if __name__ == "__main__":
    main()
