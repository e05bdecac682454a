#!/usr/bin/env bash
# Builds (installing missing packages first) and runs the default test suite with ctest.
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}  # no spinning waits when two test processes share 2 cores
cd "$(dirname "$0")/.."
bash scripts/setup.sh --readers  # with LAMMPS and ParaView, which tests/io checks the exports against
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs"
