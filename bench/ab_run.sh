#!/usr/bin/env bash
# A/B wall-time ratio of two granwave binaries on the same `granwave run`, interleaved A B A B
# (the load changes slowly, so neighbouring runs see about the same machine), with the load.
#
#   bench/ab_run.sh A_BINARY B_BINARY PACKING [PAIRS] [-- extra granwave run arguments]
#
# Defaults: 3 pairs; scene scenes/paper/p2e3.toml (dynamic, μ = 0.3, default probes), run.max_time
# 2e-5 s (~700 steps at N = 10⁴), snapshots off. OMP_NUM_THREADS is passed through (default 1).
# Prints each run's wall and user seconds, then the medians and B/A.
set -euo pipefail
a=$1 b=$2 packing=$3
pairs=${4:-3}
shift $(( $# >= 4 ? 4 : 3 ))
[[ ${1:-} == -- ]] && shift
here=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/granwave-ab.XXXXXX)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
run() {  # binary label k -> "wall user"
  /usr/bin/time -f "%e %U" -o "$work/t" "$1" run "$here/scenes/paper/p2e3.toml" --packing "$packing" \
    --out "$work/$2$3" --set run.max_time=2e-5 --set probes.snapshot_every=0 --quiet "${@:4}" >/dev/null
  cat "$work/t"
}
declare -a wa wb
for k in $(seq "$pairs"); do
  ta=$(run "$a" A "$k" "$@"); tb=$(run "$b" B "$k" "$@")
  echo "pair $k: A $ta  B $tb  | $(uptime | sed 's/.*load/load/')"
  wa+=("${ta%% *}"); wb+=("${tb%% *}")
done
median() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
ma=$(median "${wa[@]}"); mb=$(median "${wb[@]}")
echo "threads $OMP_NUM_THREADS: median wall A $ma s, B $mb s, A/B = $(awk -v a="$ma" -v b="$mb" 'BEGIN{printf "%.3f", a/b}') (B faster when > 1)"
