"""The Ray driver's costs on this machine (build/venv/bin/python bench/ray_scaling.py):

1. speed-up from one to two worker processes (local Ray clusters of 1 and 2 CPUs, tasks of
   one thread), beside the single process with 1 and 2 threads: medians of interleaved
   rounds;
2. overhead per task: the same render cut into 1 .. N tasks, seconds against the task
   count (the slope is what a task costs: scheduling, returning its parts, merging), with
   the driver's shipping and merging seconds;
3. merges of big films: peak memory and seconds of a two-part merge (musa merge) against
   the image size, in a process of its own each.

Prints a report; the figures go into bench/NOTES.md with the machine's first line.
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import ray

import musa
import musa.ray as mray

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenes", "cornell_box.json")


def cpu_line():
    flags = open("/proc/cpuinfo").read()
    model = next((l.split(":", 1)[1].strip() for l in flags.splitlines() if l.startswith("model name")), "?")
    isa = "AVX-512" if " avx512f" in flags else "AVX2" if " avx2" in flags else "SSE"
    return f"{model}, {os.cpu_count()} cores, widest vector ISA {isa}"


def ray_render(cpus, spp, res, tasks=None):
    ray.init(num_cpus=cpus, _node_ip_address="127.0.0.1", include_dashboard=False, logging_level="ERROR",
             log_to_driver=False, object_store_memory=200 * 1024 * 1024)
    try:
        with tempfile.TemporaryDirectory() as d:
            job = mray.RayRender([SCENE], [os.path.join(d, "out.exr")], spp=spp, resolution=res, tasks=tasks,
                                 progress=False)
            t = time.monotonic()
            stats = job.run()
            stats["wall"] = time.monotonic() - t
            return stats
    finally:
        ray.shutdown()


def single(threads, spp, res):
    scene = musa.load_file(SCENE)
    t = time.monotonic()
    scene.render(spp=spp, resolution=res, threads=threads)
    return time.monotonic() - t


def scaling(rounds, spp, res):
    print(f"\n1. speed-up, Cornell box {res[0]}x{res[1]} at {spp} spp, {len(musa.pass_plan(spp))} tasks of one pass")
    rows = {"1 process, 1 thread": [], "1 process, 2 threads": [], "Ray, 1 worker": [], "Ray, 2 workers": []}
    for _ in range(rounds):
        rows["1 process, 1 thread"].append(single(1, spp, res))
        rows["1 process, 2 threads"].append(single(2, spp, res))
        rows["Ray, 1 worker"].append(ray_render(1, spp, res)["wall"])
        rows["Ray, 2 workers"].append(ray_render(2, spp, res)["wall"])
    base = rows["Ray, 1 worker"]
    for name, times in rows.items():
        ratios = [b / t for b, t in zip(base, times)]
        print(f"  {name:22s} median {statistics.median(times):6.2f} s  (rounds {', '.join(f'{t:.2f}' for t in times)})"
              f"  speed-up over Ray 1 worker: ratio of medians {statistics.median(base) / statistics.median(times):.2f},"
              f" median of ratios {statistics.median(ratios):.2f}")


def overhead(rounds, spp, res):
    passes = len(musa.pass_plan(spp))
    counts = sorted({1, 2, 4, 8, passes})
    print(f"\n2. overhead per task, Cornell box {res[0]}x{res[1]} at {spp} spp on 2 workers ({passes} passes)")
    times = {n: [] for n in counts}
    last = {}
    for _ in range(rounds):
        for n in counts:
            st = ray_render(2, spp, res, tasks=n)
            times[n].append(st["wall"])
            last[n] = st
    for n in counts:
        st = last[n]
        print(f"  {n:3d} tasks: median {statistics.median(times[n]):6.2f} s; shipped {st['shipped_bytes'] / 1e6:.2f} MB in "
              f"{st['ship_seconds'] * 1e3:.1f} ms, merged {st['parts']} parts in {st['merge_seconds'] * 1e3:.0f} ms")
    # Least squares of seconds against the task count.
    xs = [n for n in counts for _ in times[n]]
    ys = [t for n in counts for t in times[n]]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    print(f"  slope: {slope * 1e3:.0f} ms per task (with 2 workers: work imbalance at few tasks counts against it)")


def merge_memory(sizes):
    print("\n3. a merge of two parts: peak memory and seconds against the image size")
    empty = '{"camera": {"resolution": [%d, %d]}, "sampler": {"type": "independent", "samples": 2}, "background": 0.5}'
    for side in sizes:
        with tempfile.TemporaryDirectory() as d:
            scene = os.path.join(d, "s.json")
            open(scene, "w").write(empty % (side, side))
            binary = os.environ.get("MUSA_BINARY", os.path.join(ROOT, "build", "release", "musa"))
            for a in (0, 1):
                subprocess.run([binary, "render", scene, "-q", "--samples", f"{a}:{a + 1}", "-o",
                                os.path.join(d, f"p{a}.exr")], check=True)
            code = ("import resource, time, musa, sys; t = time.monotonic(); "
                    "musa.merge(sys.argv[1:3], output=sys.argv[3]); "
                    "print(time.monotonic() - t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
            out = subprocess.run([sys.executable, "-c", code, os.path.join(d, "p0.exr"), os.path.join(d, "p1.exr"),
                                  os.path.join(d, "m.exr")], check=True, capture_output=True, text=True).stdout
            seconds, kib = out.split()
            px = side * side
            print(f"  {side}x{side} ({px / 1e6:.1f} Mpx): {float(seconds):.2f} s, peak {int(kib) / 1024:.0f} MiB "
                  f"({int(kib) * 1024 / px:.0f} bytes per pixel with the interpreter)")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--spp", type=int, default=256)
    p.add_argument("--side", type=int, nargs="*", default=[1024, 2048, 4096])
    args = p.parse_args()
    print(cpu_line())
    scaling(args.rounds, args.spp, (128, 96))
    overhead(args.rounds, args.spp, (128, 96))
    merge_memory(args.side)


if __name__ == "__main__":
    main()
