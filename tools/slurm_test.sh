#!/usr/bin/env bash
# CI step: `snell farm slurm` against a real Slurm. Starts a single-node cluster on this
# machine (tools/slurm_local.sh), runs the tests labelled slurm (`ctest --preset slurm`,
# tests/slurm_farm_test.cpp) on the Release build, and stops the daemons again. When Slurm
# cannot run here (slurm_local.sh exits 3 and says why) the step is skipped, not failed.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x build/release/snell_tests ]; then
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$(nproc)"
fi
status=0
bash tools/slurm_local.sh start || status=$?
if [ "$status" -eq 3 ]; then
    echo "slurm tests: SKIPPED: slurmd cannot run on this machine (the reason is above)"
    exit 0
fi
[ "$status" -eq 0 ] || exit "$status"
trap 'bash tools/slurm_local.sh stop' EXIT
ctest --preset slurm
