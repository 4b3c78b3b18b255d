"""Writes torus.ply beside this script: a torus around the y axis (radii 0.35 and 0.12),
48 x 24 quads as two triangles each (Mitsuba 3 reads triangles only), with vertex normals and uv (u around the ring, v around the tube), in binary
little-endian PLY, for scenes/mitsuba/lens.xml. Run: python3 make_torus.py"""
import math
import os
import struct

R, r, NU, NV = 0.35, 0.12, 48, 24
verts, faces = [], []
for i in range(NU + 1):
    a = 2 * math.pi * i / NU
    for j in range(NV + 1):
        b = 2 * math.pi * j / NV
        n = (math.cos(b) * math.cos(a), math.sin(b), math.cos(b) * math.sin(a))
        p = ((R + r * math.cos(b)) * math.cos(a), r * math.sin(b), (R + r * math.cos(b)) * math.sin(a))
        verts.append(p + n + (i / NU, j / NV))
for i in range(NU):
    for j in range(NV):
        k = i * (NV + 1) + j
        faces += [(k, k + 1, k + NV + 2), (k, k + NV + 2, k + NV + 1)]
header = (
    "ply\nformat binary_little_endian 1.0\ncomment musa: scenes/mitsuba/meshes/make_torus.py\n"
    f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n"
    "property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n"
    f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n"
)
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "torus.ply"), "wb") as f:
    f.write(header.encode("ascii"))
    for v in verts:
        f.write(struct.pack("<8f", *v))
    for q in faces:
        f.write(struct.pack("<B3i", 3, *q))
