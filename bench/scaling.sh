#!/usr/bin/env bash
# Triangle-count scaling: load time, render time and peak memory for wavy grids of 10k,
# 100k, 1M and 10M triangles (bench/make_grid.py), rendered at 256x256, 16 spp, direct
# light, with each BVH layout ("accelerator": {"compact": false / true}; the default,
# "auto", is compact above 1M primitives). Memory per triangle is the peak's growth over
# the 10k grid of the same layout, divided by the triangles added.
# Usage: bench/scaling.sh [musa binary] [largest count]
set -euo pipefail
cd "$(dirname "$0")/.."
musa=${1:-build/release/musa}
largest=${2:-10000000}
[ -x "$musa" ] || { echo "build first: make build-release" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf "%10s %8s %10s %10s %12s %12s %12s\n" triangles layout load_s render_s Msamples/s peak_MiB bytes/tri
declare -A base_mem base_tri
for n in 10000 100000 1000000 10000000; do
  [ "$n" -le "$largest" ] || break
  tri=$(python3 bench/make_grid.py "$n" "$out/grid.obj")
  for compact in false true; do
  layout=$([ $compact = true ] && echo compact || echo fast)
  cat > "$out/grid.json" <<JSON
{"camera": {"transform": {"from": [0, 1.2, 1.6], "at": [0, 0, 0]}, "vfov": 45, "resolution": [256, 256]},
 "accelerator": {"compact": $compact},
 "sampler": {"type": "sobol", "samples": 16}, "integrator": {"type": "path_tracer_mis", "max_bounces": 1},
 "background": 0.5,
 "surfaces": [{"type": "mesh", "filename": "grid.obj", "material": {"type": "lambertian", "albedo": 0.6}},
              {"type": "quad", "size": 1, "material": {"type": "diffuse_light", "emit": 5},
               "transform": [{"rotate": [90, 1, 0, 0]}, {"translate": [0.5, 2, 0.5]}]}]}
JSON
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
  printf "%10s %8s %10s %10s %12s %12s %12s\n" "$tri" "$layout" "${load:-?}" "${render:-?}" "${sps:-?}" "$mem" "$per"
  done
done
