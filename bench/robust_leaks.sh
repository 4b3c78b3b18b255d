#!/usr/bin/env bash
# Rays that leak out of closed meshes with and without Embree's robust mode, as triangles
# and as quads (see robust_leaks.cpp). Usage: bench/robust_leaks.sh [rays per mesh and mode]
set -euo pipefail
cd "$(dirname "$0")"
rays=${1:-20000000}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
g++ -O2 -std=c++17 robust_leaks.cpp -o "$out/robust_leaks" -lembree3
echo "== Rays from inside closed meshes that miss them (Embree scene flags)"
for quads in 0 1; do
  "$out/robust_leaks" 256 "$rays" 0 "$quads"
  "$out/robust_leaks" 64 "$rays" 1 "$quads"
done
