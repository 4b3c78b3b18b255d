#!/usr/bin/env bash
# Renders a fixed Cornell box at 256x256 with 1 and 2 threads and reports samples/s,
# rays/s and peak memory, plus environment-map convergence (RMSE at equal spp) for
# BSDF sampling, NEE and MIS. Usage: bench/run.sh [musa binary]
set -euo pipefail
cd "$(dirname "$0")/.."
musa=${1:-build/release/musa}
[ -x "$musa" ] || { echo "build first: make build-release" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "== Cornell box, 256x256, 64 spp, path_tracer_mis, max_bounces 6"
for t in 1 2; do
  line=$("$musa" render scenes/cornell_box.json --spp 64 --threads "$t" -o "$out/cbox.exr" 2>&1 | grep '^rendered')
  echo "threads=$t: ${line#rendered }"
done

echo "== Environment map (chinese_garden_1k), diffuse sphere on a plane, 256x256"
# Reference: MIS at 1024 spp (its own noise is far below that of 16 spp).
hdri="$(pwd)/scenes/envmaps/chinese_garden_1k.hdr"
sed "s|../scenes/envmaps/chinese_garden_1k.hdr|$hdri|" bench/envmap_sphere.json > "$out/ref.json"
"$musa" render "$out/ref.json" --spp 1024 --quiet -o "$out/ref.pfm"
for integ in mats nee mis; do
  sed "s/path_tracer_mis/path_tracer_$integ/" "$out/ref.json" > "$out/s_$integ.json"
  line=$("$musa" render "$out/s_$integ.json" --spp 16 -o "$out/$integ.pfm" 2>&1 | grep '^rendered')
  rmse=$(python3 bench/rmse.py "$out/$integ.pfm" "$out/ref.pfm")
  echo "$integ: 16 spp RMSE $rmse; ${line#rendered }"
done
