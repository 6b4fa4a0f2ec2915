#!/usr/bin/env bash
# Set-up, Release build, and a render of the built-in default scene to snell.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target snell
./build/release/snell render -o "${1:-snell.png}"
echo "image: $(pwd)/${1:-snell.png}"
