#!/usr/bin/env bash
# Cost of `granwave prepare` against N and pressure: prepares a copy of scenes/default.toml at
# each N and pressure, one OpenMP thread, and prints the phase times the preparation records
# (packing.h5 /stats/*_seconds), the wall and CPU time, phi and Z, with the load (uptime) beside
# each row. Nothing is asserted: the figures are for the reader (bench/README.md).
#   bench/prepare_cost.sh [granwave binary] [N list] [pressure list [N/m]] [seed list]
# e.g. bench/prepare_cost.sh build/granwave "2500 5000 10000 20000 40000 100000" "2e3 2e1" "1"
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$here/build/granwave}"
ns="${2:-2500 5000 10000 20000 40000}"
pressures="${3:-2e3 2e1}"
seeds="${4:-1}"
work="$(mktemp -d "${TMPDIR:-/tmp}/prepare_cost.XXXXXX")"
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
printf "%-7s %-8s %-4s %8s %8s %8s %8s %8s %8s %7s %6s  %s\n" N p_N/m seed gas_s compr_s servo_s newton_s wall_s cpu_s phi Z \
  "load (1, 5, 15 min)"
for n in $ns; do
  for p in $pressures; do
    for seed in $seeds; do
      scene="$work/s.toml"
      sed -e "s/^n_grains = .*/n_grains = $n/" -e "s/^pressure = .*/pressure = $p/" -e "s/^seed = .*/seed = $seed/" \
        "$here/scenes/default.toml" > "$scene"
      out="$work/out"
      rm -rf "$out"
      load="$(uptime | sed 's/.*load average: //')"
      /usr/bin/time -f "%e %U" -o "$work/time" "$bin" prepare "$scene" --out "$out" --quiet > "$work/log" 2>&1 ||
        { echo "N=$n p=$p seed=$seed: prepare failed:"; tail -5 "$work/log"; continue; }
      read -r wall cpu < "$work/time"
      phases="$(grep "^phases" "$work/log" | sed "s/[^0-9. ]//g" || true)"
      read -r gas compr servo newton <<< "${phases:-- - - -}"
      phi="$(grep '^packing frac' "$work/log" | sed 's/.*phi = //')"
      z="$(grep '^coordination' "$work/log" | sed 's/.*Z = \([0-9.]*\).*/\1/')"
      printf "%-7s %-8s %-4s %8s %8s %8s %8s %8s %8s %7s %6s  %s\n" "$n" "$p" "$seed" "$gas" "$compr" "$servo" "$newton" \
        "$wall" "$cpu" "$phi" "$z" "$load"
    done
  done
done
