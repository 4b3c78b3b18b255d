"""Relative MSE and time of the raw render, musa's filter and Open Image Denoise at 4, 16
and 64 spp, against a high-spp reference of another seed, on the Cornell box and a crop of
the kitchen preview. Needs the Python package and pyoidn (make python).

    build/venv/bin/python bench/denoisers.py [--ref-spp 1024]
"""
import argparse
import os
import pathlib
import platform
import time

import numpy as np

import musa

ROOT = pathlib.Path(__file__).resolve().parents[1]


def rel_mse(a, ref):
    return float(np.mean((a - ref) ** 2 / (ref ** 2 + 0.01)))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ref-spp", type=int, default=512)
    p.add_argument("--save", help="folder for the 16-spp images (raw, musa, oidn) of each scene")
    args = p.parse_args()
    cases = [
        ("Cornell box 128x128", ROOT / "scenes" / "cornell_box.json", dict(resolution=(128, 128))),
        ("kitchen preview, crop 240x135 at (360, 200)", ROOT / "scenes" / "kitchen" / "kitchen.json",
         dict(crop=(360, 200, 600, 335))),
    ]
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} threads")
    print("| scene | spp | raw | musa's filter | OIDN | musa's time | OIDN's time |")
    print("|---|---|---|---|---|---|---|")
    for name, path, kw in cases:
        scene = musa.load_file(path)
        ref = scene.render(spp=args.ref_spp, seed=1000, **kw)
        for spp in (4, 16, 64):
            row = {}
            times = {}
            for method in ("musa", "oidn"):
                t0 = time.perf_counter()
                out = scene.render(spp=spp, seed=1, aovs=True, denoise=method, **kw)
                # the denoising's time: the feature pass and the filter (the wall time less the render's)
                times[method] = time.perf_counter() - t0 - scene.last_stats["seconds"]
                row["raw"], row[method] = out["color"], out["denoised"]
            e = {k: rel_mse(v, ref) for k, v in row.items()}
            print(f"| {name} | {spp} | {e['raw']:.5f} | {e['musa']:.5f} | {e['oidn']:.5f} | "
                  f"{times['musa']:.2f} s | {times['oidn']:.2f} s |", flush=True)
            if args.save and spp == 16:
                tag = path.stem
                for k, v in row.items():
                    musa.write(pathlib.Path(args.save) / f"{tag}_{k}.png", v, exposure=1)


if __name__ == "__main__":
    main()
