#!/usr/bin/env bash
# bench/field.sh [MODELS_DIR]: runs build/bin/isolayer-bench-field (build it first with
# `cmake --build build -j2`) on bunny.obj (heat, compared with exact geodesics) and
# bunny_large.stl (heat only), with the field stage's default options, and prints a markdown
# table. Targets: field_s < 0.5 s on bunny.obj and < 10 s on bunny_large.stl.
# If bunny_large.stl fails with the defaults it is run again with --remesh never, so that the
# table still has its read and geodesic figures. The raw key=value lines go to stderr.
# Exit status 1 when a run failed or missed its target.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
models="${1:-$root/../shared/models}"
[[ -d "$models" ]] || { echo "field.sh: no models directory $models" >&2; exit 1; }
models="$(cd "$models" && pwd)"
bench="$root/build/bin/isolayer-bench-field"
[[ -x "$bench" ]] || { echo "field.sh: $bench is missing; build with: cmake --build $root/build -j2" >&2; exit 1; }

# key=value lookup in one result line; "-" when absent.
get() { local v; v="$(tr ' ' '\n' <<<"$2" | sed -n "s/^$1=//p")"; echo "${v:--}"; }
# A fraction as a percentage.
pct() { awk -v x="$1" 'BEGIN { if (x == "-") print "-"; else printf "%.1f %%", 100 * x }'; }

rows=() notes=() bad=0
run() {  # run TARGET_S LABEL MODEL [OPTIONS...]; sets $status
  local target="$1" label="$2" model="$3"; shift 3
  local line
  status=0
  line="$("$bench" "$models/$model" "$@" 2>/dev/null)" || status=$?
  echo "$line" >&2
  local field verdict error total
  field="$(get field_s "$line")"
  error="$(sed -n 's/.* error="\(.*\)"$/\1/p' <<<"$line")"
  if [[ -n "$error" ]]; then
    verdict="FAILED (note $((${#notes[@]} + 1)))" bad=1
    notes+=("$error")
  elif [[ "$field" == - ]]; then
    verdict="FAILED (exit $status)" bad=1
  else
    verdict="$(awk -v f="$field" -v t="$target" 'BEGIN { print (f < t ? "met" : "MISSED") }') (< $target s)"
    [[ "$verdict" == met* ]] || bad=1
  fi
  total="$(awk -v r="$(get read_s "$line")" -v f="$field" 'BEGIN { if (f == "-") print "-"; else printf "%.3f", r + f }')"
  rows+=("| $label | $(get faces_in "$line") → $(get faces "$line") | $(get vertices "$line") | $(get read_s "$line") \
| $(get remesh_s "$line") | $(get geodesic_s "$line") | $field | $total | $(get peak_rss_mib "$line") | $verdict \
| $(pct "$(get rel_mean "$line")") / $(pct "$(get rel_max "$line")") | $(get abs_mean_mm "$line") / $(get abs_max_mm "$line") |")
}

run 0.5 bunny.obj bunny.obj --compare-exact
run 10 bunny_large.stl bunny_large.stl
if ((status != 0)); then run 10 "bunny_large.stl, --remesh never" bunny_large.stl --remesh never; fi

echo "| model | faces in → prepared | vertices | read s | remesh s | geodesic s | field s | read+field s | peak MiB | field target | heat vs exact rel. mean / max | abs. mean / max mm |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---|---|---|"
printf '%s\n' "${rows[@]}"
echo
for i in "${!notes[@]}"; do echo "Note $((i + 1)): ${notes[$i]}"; done
echo "Times in s, median of 3 runs (read: once). field = compute_field; remesh and geodesic time those"
echo "steps of it again on their own. Errors: vertices with exact distance > 1 mm. Peak memory: ru_maxrss"
echo "before the exact solve."
exit "$bad"
