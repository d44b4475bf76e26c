#!/bin/bash
# How the verifier's figures move with its sampling: isolayer-verify alone on one finished run
# (default: a bunny run in DIR), once with the defaults and once per setting below, printing the
# README's sampling table (volume, coverage, outside, unsupported curved / planar, colliding head
# moves of the swept printhead, wall seconds and peak KiB under GNU time).
#   bench/verify_sampling.sh DIR
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
d=${1:?usage: bench/verify_sampling.sh RUN_DIR}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "| setting | volume | coverage | outside | unsupported mm², curved / planar | colliding head moves (poses checked) | s, KiB |"
echo "|---|---:|---:|---:|---:|---:|---|"
for s in "" "verify.voxel_mm=0.2" "verify.voxel_mm=0.35 verify.outside_tolerance_mm=0.31" "verify.sample_spacing_mm=0.25" \
         "verify.sample_spacing_mm=1.0" "machine.sweep_tolerance_mm=0.1" "machine.sweep_tolerance_mm=1.0" \
         "machine.block=false machine.carriage=false"; do
  args=()
  for kv in $s; do args+=(--set "$kv"); done
  t=$( { /usr/bin/time -f "%e, %M" "$here/build/bin/isolayer-verify" "$d/post.h5" "$d/field.h5" -o "$out/v.h5" -q \
         "${args[@]}" 2>&1 >/dev/null || true; } | tail -1)
  /usr/bin/python3 - "$out/v.h5" "${s:-defaults}" "$t" <<'PY'
import json, sys, h5py
v = json.loads(h5py.File(sys.argv[1], "r").attrs["report"])["verify"]
c = v["collisions"]
print(f"| {sys.argv[2]} | {100 * v['volume_ratio']:.1f} % | {100 * v['coverage']:.2f} % | {100 * v['fraction_outside']:.3f} % "
      f"| {v['unsupported_area_mm2']:.0f} / {v['planar_unsupported_area_mm2']:.0f} | {c['material'] + c['plate']} of {c['head_moves']} ({c['head_poses']}) "
      f"| {sys.argv[3]} |")
PY
done
