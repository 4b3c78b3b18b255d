#!/usr/bin/env python3
"""RMSE between two PFM images (no dependencies): rmse.py test.pfm reference.pfm"""
import struct
import sys


def read_pfm(path):
    with open(path, "rb") as f:
        magic = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        n = 3 if magic == b"PF" else 1
        fmt = ("<" if scale < 0 else ">") + "f" * (w * h * n)
        return struct.unpack(fmt, f.read(4 * w * h * n))


a, b = read_pfm(sys.argv[1]), read_pfm(sys.argv[2])
print("%.5f" % ((sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)) ** 0.5))
