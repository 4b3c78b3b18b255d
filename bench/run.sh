#!/usr/bin/env bash
# Renders a fixed Cornell box at 256x256 with 1 and 2 threads and reports samples/s,
# rays/s and peak memory, plus environment-map convergence (RMSE at equal spp) for
# BSDF sampling, NEE and MIS, of the samplers, and of the denoiser. Usage: bench/run.sh [musa binary]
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
echo "raw Embree probe, 2 threads (compare with the render's rays/s and its share of any-hit rays):"
"$musa" raybench scenes/cornell_box.json --threads 2

# References (MIS, sobol, another seed than the renders they judge): the env-map scene at
# 16384 spp, the Cornell box at 4096, rendered once and kept in bench/.cache (delete a file
# to render it again, e.g. after a change that alters the image's expected value).
hdri="$(pwd)/scenes/envmaps/chinese_garden_1k.hdr"
sed "s|../scenes/envmaps/chinese_garden_1k.hdr|$hdri|" bench/envmap_sphere.json > "$out/ref.json"
sed 's/"type": "independent"/"type": "sobol"/' "$out/ref.json" > "$out/env_ref.json"
sed 's/"type": "independent"/"type": "sobol"/' scenes/cornell_box.json |
  sed "s|\"meshes/|\"$(pwd)/scenes/meshes/|g" > "$out/cbox_ref.json"
mkdir -p bench/.cache
reference() {  # scene name, spp: renders bench/.cache/run_<name>_ref_<spp>.pfm unless it exists
  local cached="bench/.cache/run_$1_ref_$2.pfm"
  if [ ! -f "$cached" ]; then
    echo "(rendering the $1 reference at $2 spp, once)"
    # Into the cache only once finished (an interrupted render saves a partial image and exits non-zero).
    "$musa" render "$out/$1_ref.json" --spp "$2" --seed 977 --quiet -o "$out/$1_ref_new.pfm"
    mv "$out/$1_ref_new.pfm" "$cached"
  fi
  cp "$cached" "$out/$1_ref.pfm"
}
reference env 16384
reference cbox 4096

echo "== Environment map (chinese_garden_1k), diffuse sphere on a plane, 256x256: RMSE at 16 spp against the 16384-spp reference"
for integ in mats nee mis; do
  sed "s/path_tracer_mis/path_tracer_$integ/" "$out/ref.json" > "$out/s_$integ.json"
  line=$("$musa" render "$out/s_$integ.json" --spp 16 -o "$out/$integ.pfm" 2>&1 | grep '^rendered')
  rmse=$(python3 bench/rmse.py "$out/$integ.pfm" "$out/env_ref.pfm")
  echo "$integ: 16 spp RMSE $rmse; ${line#rendered }"
done

echo "== Samplers: RMSE at equal spp against the references (256x256, MIS)"
for scene in env cbox; do
  for sampler in independent cmj sobol zsobol; do
    sed "s/\"type\": \"sobol\"/\"type\": \"$sampler\"/" "$out/${scene}_ref.json" > "$out/${scene}_$sampler.json"
    row="$scene $sampler:"
    for spp in 16 64; do
      "$musa" render "$out/${scene}_$sampler.json" --spp $spp --quiet -o "$out/${scene}_$sampler.pfm"
      row="$row  ${spp} spp RMSE $(python3 bench/rmse.py "$out/${scene}_$sampler.pfm" "$out/${scene}_ref.pfm")"
    done
    echo "$row"
  done
done

echo "== Denoiser: RMSE against the same references, raw and --denoise (sobol, 256x256)"
for scene in env cbox; do
  row="$scene:"
  for spp in 1 16 64; do
    line=$("$musa" render "$out/${scene}_sobol.json" --spp $spp --denoise -o "$out/${scene}_dn.pfm" 2>&1 | grep '^denoised in')
    raw=$(python3 bench/rmse.py "$out/${scene}_dn.pfm" "$out/${scene}_ref.pfm")
    dn=$(python3 bench/rmse.py "$out/${scene}_dn_denoised.pfm" "$out/${scene}_ref.pfm")
    row="$row  ${spp} spp RMSE raw $raw, denoised $dn (${line#denoised })"
  done
  echo "$row"
done
