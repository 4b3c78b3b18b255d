#!/usr/bin/env bash
# Triangle-count scaling: load time, render time and peak memory for wavy grids of 10k,
# 100k, 1M and 10M triangles (bench/make_grid.py), rendered at 256x256, 16 spp, direct
# light, with each BVH layout ("accelerator": {"compact": false / true}; the default,
# "auto", is compact above 1M primitives), and as 100 copies (10 x 10, each a tenth the
# size) of a grid of a hundredth the triangles, once as instances of one mesh (the
# default for an OBJ file used more than once) and once baked into world space
# ("accelerator": {"instancing": false}). Memory per triangle is the peak's growth over
# the 10k case of the same layout, divided by the triangles added (for instances, the
# triangles the scene shows, not the ones stored).
# Usage: bench/scaling.sh [musa binary] [largest count]
set -euo pipefail
cd "$(dirname "$0")/.."
musa=${1:-build/release/musa}
largest=${2:-10000000}
[ -x "$musa" ] || { echo "build first: make build-release" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf "%10s %10s %10s %10s %12s %12s %12s\n" triangles layout load_s render_s Msamples/s peak_MiB bytes/tri
declare -A base_mem base_tri
for n in 10000 100000 1000000 10000000; do
  [ "$n" -le "$largest" ] || break
  single=$(python3 bench/make_grid.py "$n" "$out/grid.obj")
  copy=$(python3 bench/make_grid.py "$((n / 100))" "$out/tile.obj")
  for layout in fast compact instanced copies; do
  case $layout in
    fast) accel='{"compact": false}'; tri=$single ;;
    compact) accel='{"compact": true}'; tri=$single ;;
    instanced) accel='{"instancing": true}'; tri=$((copy * 100)) ;;
    copies) accel='{"instancing": false}'; tri=$((copy * 100)) ;;
  esac
  python3 - "$layout" "$accel" > "$out/grid.json" <<'PY'
import json, sys
layout, accel = sys.argv[1], json.loads(sys.argv[2])
grey = {"type": "lambertian", "albedo": 0.6}
if layout in ("fast", "compact"):
    meshes = [{"type": "mesh", "filename": "grid.obj", "material": grey}]
else:  # a 10 x 10 array of tenth-size tiles covering the same square
    meshes = [{"type": "mesh", "filename": "tile.obj", "material": grey,
               "transform": [{"scale": 0.1}, {"translate": [-0.9 + 0.2 * i, 0, -0.9 + 0.2 * j]}]}
              for j in range(10) for i in range(10)]
light = {"type": "quad", "size": 1, "material": {"type": "diffuse_light", "emit": 5},
         "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0.5, 2, 0.5]}]}
print(json.dumps({
    "camera": {"transform": {"from": [0, 1.2, 1.6], "at": [0, 0, 0]}, "vfov": 45, "resolution": [256, 256]},
    "accelerator": accel,
    "sampler": {"type": "sobol", "samples": 16}, "integrator": {"type": "path_tracer_mis", "max_bounces": 1},
    "background": 0.5, "surfaces": meshes + [light]}))
PY
  "$musa" render "$out/grid.json" -o "$out/grid.exr" > "$out/log" 2>&1
  read -r load render sps mem < <(python3 - "$out/log" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
def seconds(s):  # "4.2s", "1m 23s", "1h 02m"
    m = re.fullmatch(r"(?:(\d+)h )?(?:(\d+)m )?(?:([\d.]+)s)?(?:(\d+)m)?", s.strip())
    if not m: return float("nan")
    h, mi, se, mi2 = m.groups()
    return int(h or 0) * 3600 + int(mi or mi2 or 0) * 60 + float(se or 0)
load = seconds(re.search(r"^loaded .* in (.*?) \(", text, re.M).group(1))
r = re.search(r"^rendered .* in (.*?): ([\d.]+) ([kMG]?)samples/s.*peak memory ([\d.]+) MiB", text, re.M)
scale = {"": 1e-6, "k": 1e-3, "M": 1, "G": 1e3}[r.group(3)]
print("%.2f %.2f %.2f %s" % (load, seconds(r.group(1)), float(r.group(2)) * scale, r.group(4)))
PY
)
  if [ -z "${base_mem[$layout]:-}" ]; then base_mem[$layout]=$mem; base_tri[$layout]=$tri; per="-"; else
    per=$(python3 -c "print('%.0f' % (($mem - ${base_mem[$layout]}) * 1048576 / ($tri - ${base_tri[$layout]})))"); fi
  printf "%10s %10s %10s %10s %12s %12s %12s\n" "$tri" "$layout" "${load:-?}" "${render:-?}" "${sps:-?}" "$mem" "$per"
  done
done
