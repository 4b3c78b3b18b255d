#!/usr/bin/env bash
# What share of render time the environment map takes, by perf's call graphs: the diffuse
# sphere under chinese_garden_1k.hdr (bench/envmap_sphere.json), MIS, one thread.
# Sampling = EnvironmentMap::sampleMap (drawing a direction: row and column search, its
# pdf, the direction, and the radiance lookup of the drawn direction) + the MIS pdf of an
# escaped ray (uvPdf inside LeAndPdf, or pdfMap when a light's pdf is asked for alone);
# radiance = the lookups for escaped rays (LeAndPdf without its uvPdf, and Le), which any
# renderer pays. (Le ends in a tail call of its lookup, which perf then charges to Le's
# caller: before escaped rays went through LeAndPdf, this script counted 5-6% for their
# radiance where about a quarter of the time went.) Needs perf (Debian: linux-perf); prints a note and exits
# 0 without it.
# The same for Mitsuba 3 (scalar_rgb, the harness's envmap_sphere, which is this scene) when
# bench/.venv has it (make bench makes it): sampling = EnvironmentMapEmitter's
# sample_direction + pdf_direction, radiance = its eval, over render_block, so musa's
# share can be read against a peer's measured in the same run.
# Usage: bench/env_cost.sh [musa binary]
set -euo pipefail
cd "$(dirname "$0")/.."
musa=${1:-build/release/musa}
[ -x "$musa" ] || { echo "build first: make build-release" >&2; exit 1; }
command -v perf >/dev/null || { echo "env_cost: perf not installed (apt-get install linux-perf); skipped"; exit 0; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
sed "s|../scenes/envmaps/chinese_garden_1k.hdr|$(pwd)/scenes/envmaps/chinese_garden_1k.hdr|" bench/envmap_sphere.json > "$out/env.json"
if ! perf record -q --call-graph dwarf,16384 -F 1999 -o "$out/perf.data" \
    "$musa" render "$out/env.json" --spp 32 --threads 1 --quiet -o "$out/env.pfm" 2>"$out/perf.err"; then
  echo "env_cost: perf record failed ($(tail -1 "$out/perf.err")); skipped"
  exit 0
fi
perf report -i "$out/perf.data" --children --stdio -g none --sort sym 2>/dev/null > "$out/report.txt"
symbol() {  # inclusive % of the symbol named exactly $1 (empty if none)
  awk -v name="$1" '$3 == "[.]" && $4 == name && NF == 4 {gsub("%", "", $1); print $1; exit}' "$out/report.txt"
}
# The render loop's inclusive share: the largest of its frames'. (perf may list the loop's
# own lambda twice, splitting its samples between the two, but the inlined frames that call
# it hold them all.)
render=$( { grep -F 'musa::render(' "$out/report.txt" || true; } | awk '{gsub("%", "", $1); if ($1 > m) m = $1} END {print m}')
sample=$(symbol 'musa::EnvironmentMap::sampleMap')
pdf=$(symbol 'musa::EnvironmentMap::pdfMap')
uvpdf=$(symbol 'musa::EnvironmentMap::uvPdf')
le=$(symbol 'musa::EnvironmentMap::Le')
leandpdf=$(symbol 'musa::EnvironmentMap::LeAndPdf')
python3 - "$render" "$sample" "$pdf" "$uvpdf" "$le" "$leandpdf" <<'EOF'
import sys
render, sample, pdf, uvpdf, le, leandpdf = (float(x or 0) for x in sys.argv[1:])
# uvPdf is called by pdfMap and by LeAndPdf. The path tracers take an escaped ray's pdf
# from LeAndPdf, so pdfMap appears only where a light's pdf is asked for alone (and its
# share then holds its uvPdf calls).
pdf = pdf if pdf > 0 else uvpdf
le = le + max(0.0, leandpdf - uvpdf)
if render <= 0:
    sys.exit("env_cost: no render samples in the profile")
print("== Environment map's share of render time (perf, 1 thread, envmap_sphere, 32 spp)")
print("sampling (sampleMap + MIS pdf): %.1f%%   radiance of escaped rays (LeAndPdf, Le): %.1f%%"
      % (100 * (sample + pdf) / render, 100 * le / render))
EOF

py=bench/.venv/bin/python
if ! { [ -x "$py" ] && "$py" -c "import mitsuba" 2>/dev/null; }; then
  echo "Mitsuba 3: not in bench/.venv (make bench installs it); its share skipped"
  exit 0
fi
cat > "$out/mi.py" <<'EOF'
import sys
sys.path.insert(0, "bench")
import compare_mitsuba as cm, mitsuba as mi
mi.set_variant("scalar_rgb")
scene = mi.load_dict(cm.mitsuba_scene(mi, cm.SCENES["envmap_sphere"], [256, 256], 32))
mi.render(scene, spp=32)
EOF
if ! perf record -q --call-graph dwarf,16384 -F 999 -o "$out/mi.data" "$py" "$out/mi.py" 2>"$out/mi.err"; then
  echo "Mitsuba 3: perf record failed ($(tail -1 "$out/mi.err")); its share skipped"
  exit 0
fi
perf report -i "$out/mi.data" --children --stdio -g none --sort sym 2>/dev/null > "$out/mi.txt"
python3 - "$out/mi.txt" <<'EOF'
import re, sys
share = {}  # (class, method): the largest inclusive share among its entries
for line in open(sys.argv[1]):
    m = re.match(r"\s*([\d.]+)%\s+[\d.]+%\s+\[\.\]\s+mitsuba::(\w+)<.*>::(\w+)$", line.rstrip())
    if m:
        key = (m.group(2), m.group(3))
        share[key] = max(share.get(key, 0.0), float(m.group(1)))
render = share.get(("SamplingIntegrator", "render_block"), 0.0)
if render <= 0:
    sys.exit("env_cost: no Mitsuba render samples in the profile")
env = lambda f: share.get(("EnvironmentMapEmitter", f), 0.0)
print("Mitsuba 3 scalar_rgb (perf, all threads, the same scene, 32 spp)")
print("sampling (sample_direction + pdf_direction): %.1f%%   radiance of escaped rays (eval): %.1f%%"
      % (100 * (env("sample_direction") + env("pdf_direction")) / render, 100 * env("eval") / render))
EOF
