#!/usr/bin/env bash
# Builds granwave, then runs the default scene end to end into outputs/default/:
# prepare (packing.h5) -> run (run.h5, events.jsonl) -> analyze -> render -> figures.
set -euo pipefail
# Threads that wait sleep instead of spinning: on a shared or busy machine spinning waits make
# two threads slower than one by orders of magnitude.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
cd "$(dirname "$0")/.."
bash scripts/setup.sh --target granwave  # the tests are scripts/test.sh's business
scene=scenes/default.toml
out=outputs/default
gw=build/granwave
$gw prepare "$scene" --out "$out"
$gw run "$scene" --out "$out"
$gw analyze "$out/run.h5" --out "$out"
$gw render "$out/run.h5" --frames --out "$out"
$gw figures "$out/analysis.h5" "$out/run.h5" "$out/packing.h5" --out "$out/figures"
written=$(ls "$out" | tr '\n' ' ')
echo "run_default: read $out/report.md first; wrote in $out/: $written"
