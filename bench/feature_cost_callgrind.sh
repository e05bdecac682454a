#!/usr/bin/env bash
# The feature-cost table in instructions, which no load on the machine changes: runs
# granwave_feature_cost once under callgrind (it dumps one profile per configuration through
# callgrind's client requests) and prints each optional piece's instructions against the
# baseline. Instructions are not time (a cache miss costs more than an add), but on a shared
# machine they are the figure that means something; the wall-clock table is feature_cost's own.
#
# Usage: bench/feature_cost_callgrind.sh [--bin build/bench/granwave_feature_cost] [--steps 400]
#                                        [any other granwave_feature_cost option]
# Needs valgrind. 400 steps of N = 2 500 take a few minutes under callgrind.
set -euo pipefail
bin=build/bench/granwave_feature_cost
steps=400
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
dir=$(mktemp -d /tmp/granwave-feature-cost-cg.XXXXXX)
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); profiles in $dir" >&2
OMP_WAIT_POLICY=PASSIVE valgrind --tool=callgrind --callgrind-out-file="$dir/cg.%p" \
  "$bin" --repeat 1 --steps "$steps" --threads 1 "${args[@]}" >"$dir/table.txt" 2>"$dir/valgrind.log"
head -1 "$dir/table.txt"
# One line per dump: "<configuration>|<instructions>".
for f in "$dir"/cg.*; do
  name=$(sed -n 's/^desc: Trigger: Client Request: //p' "$f" | head -1)
  [[ -n "$name" ]] || continue
  ir=$(grep -m1 -E '^(summary|totals):' "$f" | awk '{print $2}')
  echo "$name|$ir"
done >"$dir/totals.txt"
samples=$(grep -o '([0-9]* samples' "$dir/table.txt" | tr -dc '0-9')
snapshots=$(grep -o 'snapshots ([0-9]*)' "$dir/table.txt" | tr -dc '0-9')
awk -F'|' -v steps="$steps" -v samples="$samples" -v snaps="$snapshots" '
  { ir[$1] = $2 }
  END {
    b = ir["baseline"]
    printf "\n| piece | instructions | cost vs baseline | per event |\n|---|---|---|---|\n"
    printf "| baseline (engine + run checks) | %.4g | - | %.3g /step |\n", b, b / steps
    f = ir["friction off"]; printf "| friction + rotation (baseline - friction off) | %.4g | %+.1f %% | %.3g /step |\n", f, 100 * (b - f) / b, (b - f) / steps
    d = ir["dashpot"]; printf "| dashpot | %.4g | %+.1f %% | %.3g /step |\n", d, 100 * (d - b) / b, (d - b) / steps
    p = ir["probes"]; printf "| probe sampling (%d samples) | %.4g | %+.1f %% | %.3g /sample |\n", samples, p, 100 * (p - b) / b, (p - b) / samples
    e = ir["probes+events"]; printf "| event detection (probes+events - probes) | %.4g | %+.2f %% | %.3g /sample |\n", e, 100 * (e - p) / b, (e - p) / samples
    s = ir["snapshots"]; printf "| whole-field snapshots (%d) | %.4g | %+.1f %% | %.3g /snapshot |\n", snaps, s, 100 * (s - b) / b, (s - b) / snaps
    o = ir["baseline: output"]; printf "| whole-field output (once) | %.4g | %+.1f %% | once |\n", o, 100 * o / b
  }' "$dir/totals.txt"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
