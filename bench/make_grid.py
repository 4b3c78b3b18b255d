#!/usr/bin/env python3
"""Writes a wavy height-field grid OBJ with about N triangles (2 k^2 for a k x k grid of
quads) over [-1, 1]^2, for the triangle-count scaling benchmark.
Usage: bench/make_grid.py N OUT.obj"""
import math
import sys

n, out = int(sys.argv[1]), sys.argv[2]
k = max(1, round(math.sqrt(n / 2)))
with open(out, "w") as f:
    w = f.write
    for j in range(k + 1):
        y = -1 + 2 * j / k
        w("".join("v %.6f %.6f %.6f\n" % (-1 + 2 * i / k, 0.1 * math.sin(9 * (-1 + 2 * i / k)) * math.cos(7 * y), y)
                  for i in range(k + 1)))
    for j in range(k):
        rows = []
        for i in range(k):
            a = j * (k + 1) + i + 1
            b, c, d = a + 1, a + k + 2, a + k + 1
            rows.append("f %d %d %d\nf %d %d %d\n" % (a, d, c, a, c, b))
        w("".join(rows))
print(2 * k * k)
