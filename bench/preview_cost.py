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
import threading
import time

from playwright.sync_api import sync_playwright

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def isa():
    flags = open("/proc/cpuinfo").read()
    return "AVX-512" if " avx512f" in flags else "AVX2" if " avx2" in flags else "SSE"


def browser_cpu_seconds():
    """CPU time used so far by every Chromium process (the browser, its GPU and renderers)."""
    total = 0
    for pid in subprocess.run(["pgrep", "-f", "/usr/lib/chromium/"], capture_output=True, text=True).stdout.split():
        try:
            fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            total += int(fields[11]) + int(fields[12])
        except (OSError, IndexError, ValueError):
            pass  # gone
    return total / os.sysconf("SC_CLK_TCK")


def render(musa, scene, args, preview, page=None):
    """samples/s of one render and, watched, the CPU seconds the browser spent meanwhile."""
    with tempfile.TemporaryDirectory() as d:
        stats = os.path.join(d, "stats.json")
        cmd = [musa, "render", scene, *args, "--stats", stats, "-o", os.path.join(d, "out.exr")]
        if preview:
            cmd.append("--preview")
        proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
        spent = 0
        if preview:
            url = None
            for line in proc.stderr:
                m = re.search(r"preview: (\S+)", line)
                if m:
                    url = m.group(1)
                    break
            # The page was opened before the render (a browser's start-up is not the
            # preview's cost), and now goes to the render's address; it polls and fetches
            # images by itself while this script only waits (no calls into the browser,
            # whose round trips would be counted against the preview).
            threading.Thread(target=proc.stderr.read, daemon=True).start()
            before = browser_cpu_seconds()
            page.goto(url)
            proc.wait()
            spent = browser_cpu_seconds() - before
            page.goto("about:blank")
        else:
            proc.stderr.read()
        proc.wait()
        s = json.load(open(stats))
        return s["samples"] / s["seconds"], spent, s["seconds"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--musa", default=os.path.join(ROOT, "build", "release", "musa"))
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell_box.json"))
    p.add_argument("--args", default="--spp 1024 --resolution 256x256")
    a = p.parse_args()
    alone, watched, browser_cpu, seconds = [], [], [], []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=["--no-sandbox"])
        page = browser.new_page()
        page.goto("about:blank")
        time.sleep(5)  # let the browser settle
        for _ in range(a.rounds):
            alone.append(render(a.musa, a.scene, a.args.split(), False)[0])
            rate, spent, secs = render(a.musa, a.scene, a.args.split(), True, page)
            watched.append(rate)
            browser_cpu.append(spent)
            seconds.append(secs)
        browser.close()
    ratios = [w / b for b, w in zip(alone, watched)]
    print(f"{os.cpu_count()} cores, widest vector ISA {isa()}; {a.scene} {a.args}; {a.rounds} interleaved rounds")
    print(f"alone:   median {statistics.median(alone) / 1e6:.3f} M samples/s ({', '.join(f'{x / 1e6:.3f}' for x in alone)})")
    print(f"watched: median {statistics.median(watched) / 1e6:.3f} M samples/s ({', '.join(f'{x / 1e6:.3f}' for x in watched)})")
    print(f"browser CPU while watching: median {statistics.median(browser_cpu):.2f} s per render of "
          f"{statistics.median(seconds):.1f} s ({', '.join(f'{x:.2f}' for x in browser_cpu)})")
    print(f"watched/alone: ratio of medians {statistics.median(watched) / statistics.median(alone):.3f}, "
          f"median of ratios {statistics.median(ratios):.3f}")


if __name__ == "__main__":
    main()
