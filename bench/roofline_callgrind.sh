#!/usr/bin/env bash
# The roofline of a response step, redoable (bench/README.md §7): what each part of a step costs
# per contact or per grain against what this core can do.
#   1. The core, measured (CPU time of one thread, best of repetitions): the clock from a chain of
#      dependent integer adds (1 cycle each), the latency and throughput of divsd / sqrtsd and
#      their 4-wide AVX2 forms, the FMA throughput (the pipes), a triad at L2-, L3- and DRAM-sized
#      arrays. A small C program compiled here with `cc`; the load is printed beside it.
#   2. granwave_bench_response's parts (KickDrift, PairForces mu0 / mu0.3, Accumulate, Step mu0 /
#      mu0.3, one thread) under callgrind with its cache simulation: instructions, D1 and LL misses
#      per call of each part, hence per contact (pair loop) or per grain, from callgrind's own
#      inclusive cost of the calls (the benchmark's set-up is not in them; the misses of a part
#      repeated alone depend on what it left in the caches, so the run's own rows in 3. differ).
#   3. `granwave run` of the scene for --max-time under callgrind, probes every 10 steps, a field
#      snapshot every 50, the wave field every 10: the same per call of RunRecorder::sample (with
#      ResponseStress::probes inside), ::snapshot (ResponseStress::field), ::wave_sample
#      (WaveFieldBinner::bin), of the run's calls of 10 steps and of the kicks inside them.
#   4. The pair loop's conditional branches and their simulated mispredictions per pair.
# Instructions and simulated misses do not depend on the machine's load; the wall times are
# granwave_bench_response's own (run it beside this, and write down `uptime`).
#
# Usage: bench/roofline_callgrind.sh [--bin-dir build-bench] [--packing /tmp/p1e4/packing.h5]
#                                    [--scene scenes/paper/p2e3.toml] [--max-time 2.6e-6]
#                                    [--ll 1048576,16,64] [--no-machine]
# --ll: the simulated last level (size,assoc,line); default this core's L2 (1 MB), so "LL misses"
# are the lines that come from L3 or beyond. --ll 33554432,16,64 simulates the L3 instead.
# Needs valgrind and cc. N = 10⁴ takes ~10 min of CPU under callgrind.
set -euo pipefail
bins=build-bench
packing=/tmp/p1e4/packing.h5
scene=scenes/paper/p2e3.toml
max_time=2.6e-6  # [s] about 200 steps of the paper packing p2e3 at N = 10⁴
ll=1048576,16,64
machine=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin-dir) bins="$2"; shift 2 ;;
    --packing) packing="$2"; shift 2 ;;
    --scene) scene="$2"; shift 2 ;;
    --max-time) max_time="$2"; shift 2 ;;
    --ll) ll="$2"; shift 2 ;;
    --no-machine) machine=0; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
dir=$(mktemp -d /tmp/granwave-roofline.XXXXXX)
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); profiles in $dir" >&2
# The simulated caches: this core's L1d (48 KB, 12-way) and L1i (32 KB, 8-way), LL as --ll.
cache=(--cache-sim=yes --I1=32768,8,64 --D1=49152,12,64 --LL="$ll")

if [[ $machine == 1 ]]; then
  cat >"$dir/machine.c" <<'EOF'
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
#define BEST(body, n) ({ double b = 1e30; for (int r = 0; r < 7; ++r) { double t0 = now(); body; double t = now() - t0; if (t < b) b = t; } b / (n); })
#define X4(i) i "\n\t" i "\n\t" i "\n\t" i
static void triad(long n, int reps) {
  double *a = malloc(8 * n), *b = malloc(8 * n), *c = malloc(8 * n);
  for (long k = 0; k < n; ++k) { a[k] = 0; b[k] = 1; c[k] = 2; }
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    double t0 = now();
    for (long k = 0; k < n; ++k) a[k] = b[k] + 0.5 * c[k];
    double t = now() - t0;
    if (t < best) best = t;
    __asm__ volatile("" ::"r"(a) : "memory");
  }
  printf("triad 3 x %.2f MB: %.1f GB/s (24 B an element, best of %d)\n", 8e-6 * n, 24e-9 * n / best, reps);
  free(a); free(b); free(c);
}
int main(void) {
  const long n = 20000000;
  double tc = BEST(({ long x = 0; for (long k = 0; k < n; k += 8) __asm__ volatile(X4("add $1,%0") "\n\t" X4("add $1,%0") : "+r"(x)); }), n);
  printf("clock (dependent adds) %.2f GHz\n", 1e-9 / tc);
  __asm__ volatile("mov $0x3ff0000000000001,%%rax\n\tvmovq %%rax,%%xmm1\n\tvbroadcastsd %%xmm1,%%ymm1\n\tvmovapd %%ymm1,%%ymm0" ::: "rax", "xmm0", "xmm1");
#define LAT(i) BEST(({ for (long k = 0; k < n; k += 4) __asm__ volatile(X4(i) ::: "xmm0"); }), n) / tc
#define THR(i) BEST(({ for (long k = 0; k < n; k += 4) __asm__ volatile(i "%%xmm2\n\t" i "%%xmm3\n\t" i "%%xmm4\n\t" i "%%xmm5" ::: "xmm2", "xmm3", "xmm4", "xmm5"); }), n) / tc
#define THRY(i) BEST(({ for (long k = 0; k < n; k += 4) __asm__ volatile(i "%%ymm2\n\t" i "%%ymm3\n\t" i "%%ymm4\n\t" i "%%ymm5" ::: "xmm2", "xmm3", "xmm4", "xmm5"); }), n) / tc
  printf("divsd        latency %5.1f  throughput %5.2f cycles\n", LAT("vdivsd %%xmm1,%%xmm0,%%xmm0"), THR("vdivsd %%xmm1,%%xmm1,"));
  printf("sqrtsd       latency %5.1f  throughput %5.2f cycles\n", LAT("vsqrtsd %%xmm0,%%xmm0,%%xmm0"), THR("vsqrtsd %%xmm1,%%xmm1,"));
  printf("vdivpd ymm   latency %5.1f  throughput %5.2f cycles (4 doubles)\n", LAT("vdivpd %%ymm1,%%ymm0,%%ymm0"), THRY("vdivpd %%ymm1,%%ymm1,"));
  printf("vsqrtpd ymm  latency %5.1f  throughput %5.2f cycles (4 doubles)\n", LAT("vsqrtpd %%ymm0,%%ymm0"), THRY("vsqrtpd %%ymm1,"));
  /* the pair kernel's 2 divisions and 2 square roots, independent: one unit if the times add */
  printf("2 divsd + 2 sqrtsd, independent: %5.2f cycles\n", 4 * BEST(({ for (long k = 0; k < n; k += 4) __asm__ volatile(
      "vdivsd %%xmm1,%%xmm1,%%xmm2\n\tvsqrtsd %%xmm1,%%xmm1,%%xmm3\n\tvdivsd %%xmm1,%%xmm1,%%xmm4\n\tvsqrtsd %%xmm1,%%xmm1,%%xmm5"
      ::: "xmm2", "xmm3", "xmm4", "xmm5"); }), n) / tc);
  printf("mulsd        latency %5.1f\n", LAT("vmulsd %%xmm1,%%xmm0,%%xmm0"));
  double tf = BEST(({ for (long k = 0; k < n; k += 4) __asm__ volatile(
      "vfmadd231pd %%ymm1,%%ymm1,%%ymm2\n\tvfmadd231pd %%ymm1,%%ymm1,%%ymm3\n\tvfmadd231pd %%ymm1,%%ymm1,%%ymm4\n\tvfmadd231pd %%ymm1,%%ymm1,%%ymm5\n\t"
      "vfmadd231pd %%ymm1,%%ymm1,%%ymm6\n\tvfmadd231pd %%ymm1,%%ymm1,%%ymm7\n\tvfmadd231pd %%ymm1,%%ymm1,%%ymm8\n\tvfmadd231pd %%ymm1,%%ymm1,%%ymm9"
      ::: "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9"); }), 2 * n) / tc;
  printf("vfmadd231pd ymm: %.2f a cycle (%.1f flops a cycle)\n", 1 / tf, 8 / tf);
  double tm = BEST(({ for (long k = 0; k < n; k += 4) __asm__ volatile(
      "vmulsd %%xmm1,%%xmm1,%%xmm2\n\tvmulsd %%xmm1,%%xmm1,%%xmm3\n\tvaddsd %%xmm1,%%xmm1,%%xmm4\n\tvaddsd %%xmm1,%%xmm1,%%xmm5\n\t"
      "vmulsd %%xmm1,%%xmm1,%%xmm6\n\tvmulsd %%xmm1,%%xmm1,%%xmm7\n\tvaddsd %%xmm1,%%xmm1,%%xmm8\n\tvaddsd %%xmm1,%%xmm1,%%xmm9"
      ::: "xmm2", "xmm3", "xmm4", "xmm5", "xmm6", "xmm7", "xmm8", "xmm9"); }), 2 * n) / tc;
  printf("scalar mulsd + addsd mixed: %.2f a cycle\n", 1 / tm);
  triad(1L << 16, 5000);  /* 1.5 MB: L2 (1 MB) and L3 */
  triad(3L << 16, 2000);  /* 4.7 MB: L3, the size of the pair arrays at N = 1e4 */
  triad(1L << 21, 100);   /* 50 MB: the benchmark's Triad, beyond L3 */
  triad(1L << 23, 20);    /* 200 MB: DRAM */
  return 0;
}
EOF
  cc -O2 -mavx2 -mfma "$dir/machine.c" -o "$dir/machine"
  echo "## the core (load $(cut -d' ' -f1-3 /proc/loadavg))"
  "$dir/machine"
  echo
fi

# Sums, over every call of each function whose name contains its pattern, the calls and
# their inclusive cost (callgrind's "calls=" lines and the cost line after each), then prints one
# row per pattern: calls and per-call Ir, D1 misses, LL misses.
per_call() {  # per_call FILE LABEL=PATTERN ...
  local f="$1"; shift
  local IFS=';'
  awk -v specs="$*" '
    BEGIN { n = split(specs, s, ";"); for (k = 1; k <= n; ++k) { e = index(s[k], "="); lab[k] = substr(s[k], 1, e - 1); pat[k] = substr(s[k], e + 1) } }
    /^events:/ { for (i = 2; i <= NF; ++i) col[$i] = i - 1; next }
    /^c?fn=/ {
      c = substr($0, 1, 1) == "c"; t = $0; sub(/^c?fn=/, "", t)
      if (match(t, /^\([0-9]+\)/)) { id = substr(t, 2, RLENGTH - 2); r = substr(t, RLENGTH + 2); if (r != "") nm[id] = r; t = nm[id] }
      if (c) callee = t
      next
    }
    /^calls=/ {
      split(substr($0, 7), cs, " "); nc = cs[1]
      getline
      # A function, not its OpenMP-outlined body ("[clone ._omp_fn.N]", which it calls), unless
      # the pattern names the body (the lambda of the pair loop is inlined into part_pair_forces).
      for (k = 1; k <= n; ++k) if (index(callee, pat[k]) > 0 && (index(callee, "[clone") == 0 || index(pat[k], "[clone") > 0)) {
        calls[k] += nc
        for (e in col) cost[k, e] += $(col[e] + 1)
      }
    }
    END {
      for (k = 1; k <= n; ++k) {
        c = calls[k] > 0 ? calls[k] : 1
        printf "%s|%d|%.6g|%.6g|%.6g\n", lab[k], calls[k], cost[k, "Ir"] / c, (cost[k, "D1mr"] + cost[k, "D1mw"]) / c,
               (cost[k, "DLmr"] + cost[k, "DLmw"]) / c
      }
    }' "$f"
}

# 2. The parts of a step, one thread, N from the packing.
GRANWAVE_BENCH_PACKING="$packing" GRANWAVE_BENCH_THREADS=1 OMP_WAIT_POLICY=PASSIVE \
  valgrind --tool=callgrind "${cache[@]}" --callgrind-out-file="$dir/parts.cg" \
  "$bins/bench/granwave_bench_response" --benchmark_filter='Response/.*/(KickDrift|PairForces|Accumulate|Step)/.*threads:1' \
  --benchmark_min_time=0.3 >"$dir/parts.txt" 2>"$dir/parts.log"
pairs=$(grep -m1 -o 'pairs=[0-9.]*k' "$dir/parts.txt" | tr -dc '0-9.' | awk '{ printf "%d", $1 * 1000 + 0.5 }')
grains=$(grep -m1 -o 'grains=[0-9.]*k' "$dir/parts.txt" | tr -dc '0-9.' | awk '{ printf "%d", $1 * 1000 + 0.5 }')
pf() {  # the parallel body of part_pair_forces for ResponseContact<$1, false, false>
  echo "part_pair_forces()::{lambda(auto:1 const&, auto:2)#1}::operator()<granwave::ResponseContact<$1, false, false>, std::integral_constant<bool, $1> >(granwave::ResponseContact<$1, false, false> const&, std::integral_constant<bool, $1>) const [clone ._omp_fn.0]"
}
per_call "$dir/parts.cg" \
  'KickDrift mu0.3=ResponseEngine::part_kick_drift()' "PairForces mu0=$(pf false)" \
  "PairForces mu0.3=$(pf true)" 'Accumulate mu0.3=ResponseEngine::part_accumulate()' \
  'Step mu0=step_kernel<false, false, false, false>(long)' \
  'Step mu0.3=step_kernel<false, true, false, false>(long)' >"$dir/parts.rows"

# 3. The recorder's parts in a real run.
OMP_WAIT_POLICY=PASSIVE valgrind --tool=callgrind "${cache[@]}" --callgrind-out-file="$dir/run.cg" \
  "$bins/granwave" run "$scene" --packing "$packing" --out "$dir/run" --threads 1 --quiet \
  --set run.max_time="$max_time" --set probes.every=10 --set probes.snapshot_every=50 \
  --set probes.snapshot_until=1 --set probes.wave_every=10 --set run.checkpoint_every=0 >"$dir/run.txt" 2>"$dir/run.log"
per_call "$dir/run.cg" \
  'RunRecorder::sample=RunRecorder::sample(' 'RunRecorder::snapshot=RunRecorder::snapshot(' \
  'RunRecorder::wave_sample=RunRecorder::wave_sample(' \
  'WaveFieldBinner::bin=WaveFieldBinner::bin(' 'ResponseStress::probes=ResponseStress::probes(' \
  'ResponseStress::field=ResponseStress::field(' '10 steps mu0.3=step_kernel<false, true, false, false>(long)' \
  'kick + drift in a step=kick_drift<true>()' 'force sum + closing kick in a step=accumulate<true, true>(' \
  'RunRecorder::finish=RunRecorder::finish(' >"$dir/run.rows"

echo "## instructions and simulated misses per call (D1 48 KB, LL = $ll), N = $grains, $pairs pairs"
echo
echo "| part | calls | instructions / call | D1 misses / call | LL misses / call | per pair of the list or per grain: instructions, D1, LL misses, bytes past L1, past LL |"
echo "|---|---|---|---|---|---|"
awk -F'|' -v pairs="$pairs" -v grains="$grains" '
  { pair = $1 ~ /^(PairForces|Step)/; per = pair ? pairs : grains; unit = pair ? "pair" : "grain"
    printf "| %s | %d | %.4g | %.4g | %.4g | %.1f, %.2f, %.2f, %.0f B, %.0f B per %s |\n", $1, $2, $3, $4, $5,
           $3 / per, $4 / per, $5 / per, 64 * $4 / per, 64 * $5 / per, unit }' "$dir/parts.rows"
awk -F'|' -v grains="$grains" '{ printf "| %s | %d | %.4g | %.4g | %.4g | %.1f, %.2f, %.2f per grain |\n",
  $1, $2, $3, $4, $5, $3 / grains, $4 / grains, $5 / grains }' "$dir/run.rows"

# 4. The pair loop's branches under callgrind's branch simulation (a simple predictor, not the
# core's): conditional branches and their mispredictions per pair.
GRANWAVE_BENCH_PACKING="$packing" GRANWAVE_BENCH_THREADS=1 OMP_WAIT_POLICY=PASSIVE \
  valgrind --tool=callgrind --branch-sim=yes --callgrind-out-file="$dir/branches.cg" \
  "$bins/bench/granwave_bench_response" --benchmark_filter='Response/.*/PairForces/.*threads:1' \
  --benchmark_min_time=0.3 >"$dir/branches.txt" 2>"$dir/branches.log"
echo
echo "| pair loop | conditional branches a pair | mispredicted a pair (simulated) |"
echo "|---|---|---|"
for mu in false true; do
  # A cost line here is: position, Ir, Bc, Bcm, Bi, Bim (the events of --branch-sim).
  awk -v pat="$(pf $mu)" -v pairs="$pairs" -v mu="$mu" '
    /^c?fn=/ { c = substr($0, 1, 1) == "c"; t = $0; sub(/^c?fn=/, "", t)
      if (match(t, /^\([0-9]+\)/)) { id = substr(t, 2, RLENGTH - 2); r = substr(t, RLENGTH + 2); if (r != "") nm[id] = r; t = nm[id] }
      if (c) callee = t; next }
    /^calls=/ { split(substr($0, 7), cs, " "); nc = cs[1]; getline
      if (index(callee, pat) > 0) { calls += nc; bc += $3; bcm += $4 } }
    END { printf "| %s | %.2f | %.3f |\n", mu == "true" ? "mu 0.3" : "mu 0", bc / calls / pairs, bcm / calls / pairs }' "$dir/branches.cg"
done
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
