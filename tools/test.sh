#!/usr/bin/env bash
# Set-up, Release build and the whole test suite (the README's test command).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
ctest --preset release
