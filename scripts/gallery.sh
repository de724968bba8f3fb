#!/usr/bin/env bash
# Installs the dependencies (Debian 12), builds the examples and renders the seed's demo
# gallery into ./gallery (or the folder given as $1), one PNG per demo.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-gallery}"
bash scripts/install-deps.sh
cmake -S . -B build/gallery -DCMAKE_BUILD_TYPE=Release -DILLUM_BUILD_TESTS=OFF -DILLUM_BUILD_BENCHMARKS=OFF \
      -DILLUM_BUILD_EXAMPLES=ON
cmake --build build/gallery -j "$(nproc)"
./build/gallery/examples/gallery "$out"
for extra in build/gallery/examples/gl_materials; do
  [ -x "$extra" ] && "$extra" "$out"
done
echo "The gallery is in $(cd "$out" && pwd)"
