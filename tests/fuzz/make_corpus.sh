#!/usr/bin/env bash
# Rebuilds the fuzz seed corpus in tests/fuzz/corpus/ from the project's scenes, meshes
# and small images rendered by musa itself. Usage: tests/fuzz/make_corpus.sh [MUSA]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
musa="${1:-$root/build/release/musa}"
out="$root/tests/fuzz/corpus"
# Inputs that once crashed a target (regression_*) are kept.
mkdir -p "$out"/{scene,obj,ply,image,part,xml,gltf}
find "$out" -type f ! -name 'regression_*' -delete
cd "$root"

# Scenes: every example scene and every bad input.
for f in $(find scenes -name '*.json' | sort) tests/bad-inputs/*.json; do
  cp "$f" "$out/scene/$(echo "$f" | tr '/' '_')"
done

# Mitsuba XML: the example scenes and the bad ones.
for f in scenes/mitsuba/*.xml tests/bad-inputs/*.xml; do
  cp "$f" "$out/xml/$(echo "$f" | tr '/' '_')"
done

# glTF: the example files and the bad ones (most are valid but for one thing).
for f in scenes/gltf/*.gl* tests/bad-inputs/*.gltf tests/bad-inputs/*.glb; do
  cp "$f" "$out/gltf/$(echo "$f" | tr '/' '_')"
done

# Meshes under 64 KiB, and the bad OBJ files.
for f in $(find scenes -name '*.obj' -size -64k | sort) tests/bad-inputs/data/*.obj; do
  cp "$f" "$out/obj/$(echo "$f" | tr '/' '_')"
done

# PLY: the bad PLY files, and a small mesh in each format with normals, uvs and colours.
cp tests/bad-inputs/data/*.ply "$out/ply/"
python3 - "$out/ply" <<'PY'
import struct, sys
verts = [(0, 0, 0, 0, 0, 1, 0, 0, 255, 0, 0), (1, 0, 0, 0, 0, 1, 1, 0, 0, 255, 0),
         (1, 1, 0, 0, 0, 1, 1, 1, 0, 0, 255), (0, 1, 0.5, 0, 0, 1, 0, 1, 9, 9, 9)]
faces = [(0, 1, 2, 3), (0, 2, 1)]
head = ("ply\nformat %s 1.0\nelement vertex 4\n" + "".join("property float %s\n" % n for n in "x y z nx ny nz u v".split()) +
        "property uchar red\nproperty uchar green\nproperty uchar blue\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n")
with open(sys.argv[1] + "/quad_ascii.ply", "w") as f:
    f.write(head % "ascii")
    for v in verts: f.write(" ".join(str(x) for x in v) + "\n")
    for fc in faces: f.write(" ".join(str(x) for x in (len(fc),) + fc) + "\n")
for name, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
    with open(sys.argv[1] + "/quad_%s.ply" % name, "wb") as f:
        f.write((head % name).encode())
        for v in verts: f.write(struct.pack(e + "8f3B", *v))
        for fc in faces: f.write(struct.pack(e + "B%di" % len(fc), len(fc), *fc))
PY

# Images: a tiny render in every format; the fuzz target's first byte picks the
# extension (0 .png, 1 .jpg, 2 .hdr, 3 .exr, 4 .pfm, 5 .bmp).
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/tiny.json" <<'JSON'
{"camera": {"resolution": [12, 9]}, "sampler": {"samples": 4}, "background": [0.2, 0.4, 0.9],
 "surfaces": [{"type": "sphere", "transform": {"translate": [0, 0, -3]},
   "material": {"type": "lambertian", "albedo": [0.9, 0.5, 0.2]}}]}
JSON
"$musa" render "$tmp/tiny.json" --quiet -o "$tmp/t.png" -o "$tmp/t.jpg" -o "$tmp/t.hdr" -o "$tmp/t.exr" -o "$tmp/t.pfm"
prefix() { { printf "\\$(printf '%03o' "$1")"; cat "$2"; } > "$3"; }
i=0
for ext in png jpg hdr exr pfm; do prefix $i "$tmp/t.$ext" "$out/image/tiny_$ext"; i=$((i + 1)); done
# A 2x2 24-bit BMP, written by hand.
python3 - "$tmp/t.bmp" <<'PY'
import struct, sys
rows = b''.join(bytes([0, 0, 255, 0, 255, 0]) + b'\0\0' for _ in range(2))
hdr = struct.pack('<2sIHHI', b'BM', 54 + len(rows), 0, 0, 54)
info = struct.pack('<IiiHHIIiiII', 40, 2, 2, 1, 24, 0, len(rows), 2835, 2835, 0, 0)
open(sys.argv[1], 'wb').write(hdr + info + rows)
PY
prefix 5 "$tmp/t.bmp" "$out/image/tiny_bmp"
for f in tests/bad-inputs/data/*.{png,pfm,exr,hdr}; do
  case "$f" in *.png) n=0;; *.hdr) n=2;; *.exr) n=3;; *.pfm) n=4;; esac
  prefix $n "$f" "$out/image/bad_$(basename "$f")"
done
# Parts of a render (musa render --samples): a first part, a later one, one with negative
# filter weights, one of a crop window, and an interrupted render.
"$musa" render "$tmp/tiny.json" --quiet --spp 8 --samples 0:4 -o "$out/part/first.exr"
"$musa" render "$tmp/tiny.json" --quiet --spp 8 --samples 4:8 -o "$out/part/later.exr"
"$musa" render "$tmp/tiny.json" --quiet --spp 8 --samples 2:3 --crop 2,2,7,6 -o "$out/part/crop.exr"
sed 's/"resolution": \[12, 9\]}/"resolution": [12, 9], "filter": "mitchell"}/' "$tmp/tiny.json" > "$tmp/signed.json"
"$musa" render "$tmp/signed.json" --quiet --spp 8 --samples 0:2 -o "$out/part/signed.exr"
cp tests/bad-inputs/data/*.exr "$out/part/" 2>/dev/null || true
echo "corpus: $(ls "$out/scene" | wc -l) scenes, $(ls "$out/obj" | wc -l) meshes, $(ls "$out/image" | wc -l) images, $(ls "$out/part" | wc -l) parts"
