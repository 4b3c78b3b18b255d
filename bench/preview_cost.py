"""What watching a render costs it: `musa render` alone against `musa render --preview`
with one headless Chromium (Debian's, through Playwright) showing the page for the whole
render, in interleaved rounds. Reports the medians of samples/s (from --stats), the ratio
of medians and the median of ratios, and the machine's vector ISA.

    build/venv/bin/python bench/preview_cost.py --musa build/release/musa --rounds 5
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import tempfile

from playwright.sync_api import sync_playwright

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def isa():
    flags = open("/proc/cpuinfo").read()
    return "AVX-512" if " avx512f" in flags else "AVX2" if " avx2" in flags else "SSE"


def render(musa, scene, args, preview, browser=None):
    with tempfile.TemporaryDirectory() as d:
        stats = os.path.join(d, "stats.json")
        cmd = [musa, "render", scene, *args, "--stats", stats, "-o", os.path.join(d, "out.exr")]
        if preview:
            cmd.append("--preview")
        proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
        watcher = None
        if preview:
            url = None
            for line in proc.stderr:
                m = re.search(r"preview: (\S+)", line)
                if m:
                    url = m.group(1)
                    break

            # The browser was started before the render (its start-up is not the preview's
            # cost); the page polls and reloads the image until the render ends.
            page = browser.new_page()
            page.goto(url)
            while proc.poll() is None:
                page.wait_for_timeout(200)
            page.close()
        proc.stderr.read()
        proc.wait()
        s = json.load(open(stats))
        return s["samples"] / s["seconds"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--musa", default=os.path.join(ROOT, "build", "release", "musa"))
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell_box.json"))
    p.add_argument("--args", default="--spp 256 --resolution 256x256")
    a = p.parse_args()
    alone, watched = [], []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=["--no-sandbox"])
        for _ in range(a.rounds):
            alone.append(render(a.musa, a.scene, a.args.split(), False))
            watched.append(render(a.musa, a.scene, a.args.split(), True, browser))
        browser.close()
    ratios = [w / b for b, w in zip(alone, watched)]
    print(f"{os.cpu_count()} cores, widest vector ISA {isa()}; {a.scene} {a.args}; {a.rounds} interleaved rounds")
    print(f"alone:   median {statistics.median(alone) / 1e6:.3f} M samples/s ({', '.join(f'{x / 1e6:.3f}' for x in alone)})")
    print(f"watched: median {statistics.median(watched) / 1e6:.3f} M samples/s ({', '.join(f'{x / 1e6:.3f}' for x in watched)})")
    print(f"watched/alone: ratio of medians {statistics.median(watched) / statistics.median(alone):.3f}, "
          f"median of ratios {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
