"""Convergence of the samplers: RMSE against a high-spp reference, by spp, for each
sampler on the Cornell box, plotted log-log with matplotlib.

    python examples/python/convergence.py -o convergence.png
"""
import argparse
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import musa  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
SMALL = os.environ.get("MUSA_EXAMPLE_SMALL") == "1"  # the tests' tiny size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default="convergence.png")
    args = parser.parse_args()
    size = (24, 24) if SMALL else (128, 128)
    counts = [1, 2, 4, 8] if SMALL else [1, 2, 4, 8, 16, 32, 64, 128]
    base = musa.load_json(ROOT / "scenes" / "cornell_box.json")
    reference = musa.load_dict(dict(base, sampler={"type": "sobol", "samples": 1}), base_dir=ROOT / "scenes").render(
        spp=64 if SMALL else 4096, seed=1000, resolution=size)
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=100)
    for sampler in ["independent", "cmj", "sobol", "zsobol"]:
        errors = []
        for spp in counts:
            d = dict(base, sampler={"type": sampler, "samples": spp})
            img = musa.load_dict(d, base_dir=ROOT / "scenes").render(resolution=size, seed=1)
            errors.append(float(np.sqrt(np.mean((img - reference) ** 2))))
        ax.loglog(counts, errors, marker="o", label=sampler)
        print(sampler, " ".join(f"{e:.4f}" for e in errors))
    ax.set_xlabel("samples per pixel")
    ax.set_ylabel("RMSE against the reference")
    ax.set_title("Cornell box: convergence by sampler")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
