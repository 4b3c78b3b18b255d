#!/usr/bin/env python3
"""Environment-map portals: a 2 m room lit through a 1 x 0.8 m window, rendered with and
without the window as a portal, under a smooth sky and under chinese_garden_1k.hdr (whose
sun shines in). Prints samples/s and the variance per pixel (from two seeds), and the
efficiency gain: (variance x time) without the portal over with it.
Usage: bench/portal.py [musa binary]   (no dependencies beyond Python 3)"""
import json
import math
import os
import re
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MUSA = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "build", "release", "musa")


def write_sky(path, w=128, h=64):
    """A smooth sky with a soft sun lobe, as a PFM."""
    sun = (0.5, 0.5, -0.7071)
    px = []
    for y in range(h - 1, -1, -1):  # PFM rows run bottom to top
        for x in range(w):
            phi, theta = 2 * math.pi * (x + 0.5) / w, math.pi * (y + 0.5) / h
            d = (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))
            s = max(0.0, sum(a * b for a, b in zip(d, sun))) ** 64 * 40
            px += [0.3 + 0.4 * max(0.0, d[1]) + s, 0.4 + 0.5 * d[1] * d[1] + s, 0.6 + 0.3 * max(0.0, d[1]) + 0.8 * s]
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(struct.pack("<%df" % len(px), *px))


def read_pfm(path):
    with open(path, "rb") as f:
        f.readline()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        v = struct.unpack(("<" if scale < 0 else ">") + "f" * (w * h * 3), f.read(12 * w * h))
    return [(v[3 * i] + v[3 * i + 1] + v[3 * i + 2]) / 3 for i in range(w * h)]


def room(background):
    def q(size, xf):
        return {"type": "quad", "size": size, "material": "white", "transform": xf}
    walls = [q(2, [{"rotate": [-90, 1, 0, 0]}]), q(2, [{"rotate": [90, 1, 0, 0]}, {"translate": [0, 2, 0]}]),
             q(2, [{"rotate": [90, 0, 1, 0]}, {"translate": [-1, 1, 0]}]),
             q(2, [{"rotate": [-90, 0, 1, 0]}, {"translate": [1, 1, 0]}]),
             q(2, [{"rotate": [180, 0, 1, 0]}, {"translate": [0, 1, 1]}]),
             # the window wall, z = -1, with an opening x in [-0.5, 0.5], y in [0.8, 1.6]
             q([0.5, 2], {"translate": [-0.75, 1, -1]}), q([0.5, 2], {"translate": [0.75, 1, -1]}),
             q([1, 0.8], {"translate": [0, 0.4, -1]}), q([1, 0.4], {"translate": [0, 1.8, -1]}),
             {"type": "sphere", "radius": 0.3, "material": {"type": "lambertian", "albedo": [0.7, 0.3, 0.2]},
              "transform": {"translate": [0, 0.3, 0]}}]
    return {"camera": {"transform": {"from": [0.5, 1, 0.9], "at": [-0.3, 0.8, -1]}, "vfov": 70,
                       "resolution": [256, 256]},
            "sampler": {"type": "sobol", "samples": 64}, "integrator": {"type": "path_tracer_mis", "max_bounces": 8},
            "background": background, "materials": [{"name": "white", "type": "lambertian", "albedo": 0.7}],
            "surfaces": walls}


def run(scene, tmp, seed):
    out = os.path.join(tmp, "out.pfm")
    log = subprocess.run([MUSA, "render", scene, "--seed", str(seed), "-o", out], capture_output=True, text=True,
                         check=True).stderr
    m = re.search(r"([0-9.]+) ([kM])samples/s", log)
    rate = float(m.group(1)) * (1e3 if m.group(2) == "k" else 1e6)
    return read_pfm(out), rate


def main():
    with tempfile.TemporaryDirectory() as tmp:
        write_sky(os.path.join(tmp, "sky.pfm"))
        garden = os.path.join(HERE, "..", "scenes", "envmaps", "chinese_garden_1k.hdr")
        skies = {"smooth sky": {"type": "envmap", "filename": os.path.join(tmp, "sky.pfm")},
                 "chinese garden (sun in)": {"type": "envmap", "filename": os.path.abspath(garden),
                                             "transform": {"rotate": [162.7, 0, 1, 0]}}}
        portal = [[-0.5, 0.8, -1], [0.5, 0.8, -1], [0.5, 1.6, -1], [-0.5, 1.6, -1]]
        print("%-26s %-7s %12s %14s %10s" % ("sky", "portal", "ksamples/s", "variance/px", "gain"))
        for name, bg in skies.items():
            results = {}
            for use in (False, True):
                b = dict(bg, portal=portal) if use else bg
                path = os.path.join(tmp, "room.json")
                with open(path, "w") as f:
                    json.dump(room(b), f)
                (a, ra), (c, rc) = run(path, tmp, 1), run(path, tmp, 2)
                var = sum((x - y) ** 2 for x, y in zip(a, c)) / (2 * len(a))
                rate = (ra + rc) / 2
                results[use] = (var, rate)
            for use in (False, True):
                var, rate = results[use]
                gain = (results[False][0] / results[False][1]) / (var / rate)
                print("%-26s %-7s %12.1f %14.3g %9.2fx" % (name, "yes" if use else "no", rate / 1e3, var, gain))


if __name__ == "__main__":
    main()
