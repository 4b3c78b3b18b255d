#!/usr/bin/env python3
"""Writes cloud.vol, the density grid of scenes/media/cloud.json: a lumpy cloud (a few
overlapping soft balls, carved by value noise) on a 48^3 grid over the unit cube, in
Mitsuba's volume format (the one musa's heterogeneous medium reads).
Usage: scenes/media/make_cloud.py [OUT.vol]"""
import struct
import sys

import numpy as np

n = 48
out = sys.argv[1] if len(sys.argv) > 1 else "cloud.vol"
c = (np.arange(n) + 0.5) / n
z, y, x = np.meshgrid(c, c, c, indexing="ij")  # x fastest in memory
density = np.zeros((n, n, n))
for cx, cy, cz, r in [(0.5, 0.45, 0.5, 0.3), (0.3, 0.4, 0.45, 0.2), (0.7, 0.42, 0.55, 0.22), (0.5, 0.62, 0.45, 0.2)]:
    d = np.sqrt((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) / r
    density = np.maximum(density, np.clip(1 - d, 0, 1))
rng = np.random.default_rng(7)
noise = np.zeros_like(density)
for octave in range(4):  # value noise: random lattices, trilinearly upsampled
    k = 4 * 2 ** octave
    lattice = rng.random((k + 1, k + 1, k + 1))
    g = c * k
    i = np.minimum(g.astype(int), k - 1)
    f = g - i
    def up(a, axis):
        lo = np.take(a, i, axis=axis)
        hi = np.take(a, i + 1, axis=axis)
        shape = [1, 1, 1]
        shape[axis] = n
        w = f.reshape(shape)
        return lo * (1 - w) + hi * w
    noise += up(up(up(lattice, 0), 1), 2) / 2 ** octave
noise /= 1.875
density = np.where(density > 0, np.clip(density * 2.2 - (noise - 0.35) * 0.9, 0, None), 0)
density = (density / density.max()).astype("<f4")
with open(out, "wb") as f:
    f.write(b"VOL" + bytes([3]) + struct.pack("<iiiii", 1, n, n, n, 1))
    f.write(struct.pack("<6f", 0, 0, 0, 1, 1, 1))
    f.write(density.tobytes())
