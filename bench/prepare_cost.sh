#!/usr/bin/env bash
# Cost of `granwave prepare` against N and pressure: prepares a copy of scenes/default.toml at
# each N and pressure, one OpenMP thread, and prints the phase times the preparation records
# (packing.h5 /stats/*_seconds, wall clock) and their work (FIRE steps of the compression and of
# the servo, Newton iterations: /stats/*_fire_steps, newton_iterations), the wall and CPU (user)
# time, the servo iterations, phi and Z, with the load (uptime) beside each row. Nothing is
# asserted: the figures are for the reader (bench/README.md). On a loaded machine read cpu_s and
# the work counts, not the wall-clock columns.
#   bench/prepare_cost.sh [granwave binaries] [N list] [pressure list [N/m]] [seed list] [repeats]
# Several binaries (one quoted, space-separated list) run interleaved, A B A B, `repeats` times:
#   bench/prepare_cost.sh "old/granwave build/granwave" "2500 10000" "2e3 2e1" "1 2 3" 3
# e.g. bench/prepare_cost.sh build/granwave "2500 5000 10000 20000 40000 100000" "2e3 2e1" "1"
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bins="${1:-$here/build/granwave}"
ns="${2:-2500 5000 10000 20000 40000}"
pressures="${3:-2e3 2e1}"
seeds="${4:-1}"
repeats="${5:-1}"
work="$(mktemp -d "${TMPDIR:-/tmp}/prepare_cost.XXXXXX")"
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
fmt="%-7s %-6s %-4s %8s %8s %8s %8s %7s %7s %5s %5s %8s %8s %7s %6s  %-22s %s\n"
printf "$fmt" N p_N/m seed gas_s compr_s servo_s newton_s compr_n servo_n newt_n iters wall_s cpu_s phi Z \
  "load (1, 5, 15 min)" binary
for n in $ns; do
  for p in $pressures; do
    for seed in $seeds; do
      for ((rep = 0; rep < repeats; ++rep)); do
        for bin in $bins; do
          scene="$work/s.toml"
          sed -e "s/^n_grains = .*/n_grains = $n/" -e "s/^pressure = .*/pressure = $p/" -e "s/^seed = .*/seed = $seed/" \
            "$here/scenes/default.toml" > "$scene"
          out="$work/out"
          rm -rf "$out"
          load="$(uptime | sed 's/.*load average: //')"
          /usr/bin/time -f "%e %U" -o "$work/time" "$bin" prepare "$scene" --out "$out" --quiet > "$work/log" 2>&1 ||
            { echo "N=$n p=$p seed=$seed $bin: prepare failed:"; tail -5 "$work/log"; continue; }
          read -r wall cpu < "$work/time"
          phases="$(grep "^phases" "$work/log" | sed "s/[^0-9. ]//g" || true)"
          read -r gas compr servo newton <<< "${phases:-- - - -}"
          counts="$(grep "^work" "$work/log" | sed "s/[^0-9 ]//g" || true)"
          read -r compr_n servo_n newt_n <<< "${counts:-- - -}"
          iters="$(grep '^wall time' "$work/log" | sed 's/.*(\([0-9]*\) servo.*/\1/')"
          phi="$(grep '^packing frac' "$work/log" | sed 's/.*phi = //')"
          z="$(grep '^coordination' "$work/log" | sed 's/.*Z = \([0-9.]*\).*/\1/')"
          printf "$fmt" "$n" "$p" "$seed" "$gas" "$compr" "$servo" "$newton" \
            "$compr_n" "$servo_n" "$newt_n" "$iters" "$wall" "$cpu" "$phi" "$z" "$load" "$bin"
        done
      done
    done
  done
done
