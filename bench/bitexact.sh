#!/usr/bin/env bash
# Renders every scene in scenes/ (and bench/'s own) at a few spp and a small size into
# DIR, one EXR each with its feature images and denoised copy, with the given musa binary; `bench/bitexact.sh --compare A B`
# compares two such folders pixel for pixel (bit for bit). A refactoring that must not
# change images is checked by rendering before and after:
#   bench/bitexact.sh build/test/musa /tmp/before   (on the old commit)
#   bench/bitexact.sh build/test/musa /tmp/after    (on the new one)
#   bench/bitexact.sh --compare /tmp/before /tmp/after
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--compare" ]; then
  status=0
  for f in "$2"/*.exr; do
    n=$(basename "$f")
    if [ ! -f "$3/$n" ]; then echo "missing in $3: $n"; status=1; continue; fi
    # musa writes no time or date into its EXRs: equal images are equal files.
    if ! cmp -s "$f" "$3/$n"; then echo "differs: $n"; status=1; fi
  done
  [ $status = 0 ] && echo "all $(ls "$2"/*.exr | wc -l) images (renders, features, denoised) bit for bit the same"
  exit $status
fi
bin=$1; out=$2; spp=${SPP:-2}
mkdir -p "$out"
for s in $(find scenes bench -name '*.json' | sort); do
  n=$(echo "$s" | tr / _ | sed 's/\.json$//')
  "$bin" render "$s" --spp "$spp" --resolution 96x72 --threads 2 -q --features --denoise -o "$out/$n.exr" || echo "FAILED $s"
done
