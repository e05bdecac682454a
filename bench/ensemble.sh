#!/usr/bin/env bash
# Wall time of an ensemble: `granwave green` making R realisations of N grains (prepare + run +
# analyze, run.method = "hybrid": the transient recorded, the final state by the static solve),
# issue 9 §5's target being R = 20 at N = 10 000 in <= 10 min on a 2-core machine.
#
#   bench/ensemble.sh [--n N] [--realizations R] [--jobs "J ..."] [--threads T] [--method M]
#                     [--mpi K] [--work DIR] [--keep]
#
# Each --jobs value (default: "0", green's own choice, one process per core) makes the whole
# ensemble afresh in WORK/jobs<J> (default WORK /tmp/granwave-ensemble-n<N>); --mpi K also runs
# it under `mpirun -n K`. Prints per ensemble the wall and CPU time, per realisation the
# preparation and run wall times from its log, and the load average before and after. Uses
# build/granwave (override with GRANWAVE). Nothing here asserts on a time.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
GW=${GRANWAVE:-$ROOT/build/granwave}
N=10000
R=20
JOBS="0"
THREADS=""
METHOD=hybrid
MPI=0
WORK=""
KEEP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --n) N=$2; shift 2 ;;
    --realizations) R=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --threads) THREADS=$2; shift 2 ;;
    --method) METHOD=$2; shift 2 ;;
    --mpi) MPI=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --keep) KEEP=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
WORK=${WORK:-/tmp/granwave-ensemble-n$N}
[ -x "$GW" ] || { echo "no $GW: build it first (cmake --build build --target granwave)" >&2; exit 2; }
mkdir -p "$WORK"
SCENE=$WORK/scene.toml
sed -e "s/^n_grains = .*/n_grains = $N/" "$ROOT/scenes/paper/p2e3.toml" > "$SCENE"
printf '\n[analysis]\nrealizations = %s\n' "$R" >> "$SCENE"
THREAD_ARGS=()
[ -n "$THREADS" ] && THREAD_ARGS=(--threads "$THREADS")

echo "granwave $("$GW" --version | cut -d' ' -f2-), $(nproc) cores, scene scenes/paper/p2e3.toml with N = $N," \
     "run.method = $METHOD, $R realisations"

# Per realisation: the wall times of prepare and run as the stages print them in the log.
per_realisation() {
  local out=$1 prep run
  for d in $(ls -d "$out"/realization_* 2> /dev/null | sort -V); do
    [ -f "$d/green.log" ] || continue
    prep=$(grep -m1 '^wall time' "$d/green.log" | awk '{print $3}' || true)
    run=$(grep -m1 '^run: done in' "$d/green.log" | awk '{print $4}' || true)
    printf '  %-16s prepare %6s s  run %6s\n' "$(basename "$d")" "${prep:-?}" "${run:-?}"
  done
}

ensemble() {  # label, then the command
  local label=$1 out=$2; shift 2
  rm -rf "$out"
  local before after t
  before=$(uptime | sed 's/.*load average: //')
  /usr/bin/time -o "$out.time" -f "%e %U %S" "$@" > "$out.stdout" 2> "$out.stderr" || true
  after=$(uptime | sed 's/.*load average: //')
  read -r wall user sys < <(tail -1 "$out.time")
  printf '%-22s wall %7.1f s = %5.2f min  (%.1f s per realisation)  CPU %7.1f s (%.1f s per realisation)  load before %s, after %s\n' \
    "$label" "$wall" "$(echo "$wall / 60" | bc -l)" "$(echo "$wall / $R" | bc -l)" \
    "$(echo "$user + $sys" | bc -l)" "$(echo "($user + $sys) / $R" | bc -l)" "$before" "$after"
  per_realisation "$out"
  grep -q '^wave speed' "$out.stdout" || { echo "  FAILED: see $out.stderr" >&2; tail -3 "$out.stderr" >&2; }
}

for j in $JOBS; do
  ARGS=(green "$SCENE" --set run.method="$METHOD" --out "$WORK/jobs$j" "${THREAD_ARGS[@]}")
  [ "$j" != 0 ] && ARGS+=(--jobs "$j")
  ensemble "green --jobs ${j/#0/auto}" "$WORK/jobs$j" "$GW" "${ARGS[@]}"
done
if [ "$MPI" -gt 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  ensemble "mpirun -n $MPI" "$WORK/mpi$MPI" mpirun -n "$MPI" "$GW" green "$SCENE" --set run.method="$METHOD" \
    --out "$WORK/mpi$MPI" "${THREAD_ARGS[@]}"
fi
[ "$KEEP" = 1 ] || find "$WORK" -mindepth 1 -maxdepth 1 -type d -exec rm -rf {} +  # the logs stay
