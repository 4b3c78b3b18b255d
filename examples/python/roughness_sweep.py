"""A roughness sweep of a rough gold conductor under an environment map, rendered into a
contact sheet: one scene dict, edited per frame, rendered from Python.

    python examples/python/roughness_sweep.py -o sweep.png
"""
import argparse
import os
import pathlib

import numpy as np

import musa

ROOT = pathlib.Path(__file__).resolve().parents[2]
SMALL = os.environ.get("MUSA_EXAMPLE_SMALL") == "1"  # the tests' tiny size


def scene(roughness: float, size: int) -> dict:
    return {
        "camera": {"transform": {"from": [0, 0.6, 3.2], "at": [0, 0.45, 0]}, "vfov": 30, "resolution": [size, size]},
        "integrator": {"type": "path_tracer_mis", "max_bounces": 8},
        "background": {"type": "envmap", "filename": "scenes/envmaps/chinese_garden_1k.hdr", "scale": 1},
        "materials": [
            {"name": "floor", "type": "lambertian",
             "albedo": {"type": "checker", "even": 0.7, "odd": 0.25, "scale": 0.1}},
            {"name": "gold", "type": "rough_conductor", "material": "gold", "roughness": roughness},
        ],
        "surfaces": [
            {"type": "quad", "size": 20, "material": "floor", "transform": {"rotate": [-90, 1, 0, 0]}},
            {"type": "sphere", "radius": 0.45, "material": "gold", "transform": {"translate": [0, 0.45, 0]}},
        ],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="roughness_sweep.png")
    parser.add_argument("--spp", type=int, default=4 if SMALL else 64)
    args = parser.parse_args()
    size = 24 if SMALL else 192
    roughnesses = [0.05, 0.15, 0.3, 0.5, 0.75, 1.0]
    tiles = []
    for r in roughnesses:
        img = musa.load_dict(scene(r, size), base_dir=ROOT).render(spp=args.spp, seed=1)
        tiles.append(img)
        print(f"roughness {r}: mean {img.mean():.4f}")
    gap = np.ones((size, max(1, size // 32), 3), np.float32)
    row = np.concatenate([x for t in tiles for x in (t, gap)][:-1], axis=1)
    musa.write(args.output, row)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
