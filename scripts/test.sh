#!/usr/bin/env bash
# Builds and runs the whole test suite through ctest: a g++ Release build (with the benchmarks,
# so they are compiled; the trade-off report's tools are left to scripts/tradeoff.sh), then the same
# suite under clang with AddressSanitizer + UndefinedBehaviorSanitizer, then each fuzzer for
# a bounded time. Installs the dependencies first (Debian 12).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)

cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=g++ \
      -DILLUM_BUILD_TESTS=ON -DILLUM_BUILD_BENCHMARKS=ON -DILLUM_BUILD_EXAMPLES=ON -DILLUM_BUILD_TRADEOFF_TOOLS=OFF
cmake --build build/release -j "$jobs"
ctest --test-dir build/release -j "$jobs" --output-on-failure

# No debug info; -O0, half the compile time of -O1 (clang 14 with ASan + UBSan,
# simd_raster_test.cpp: 77 s vs 153 s), except the frame-drawing tests and the fuzzers at -O1,
# the sanitizers' usual level (tests/CMakeLists.txt, ILLUM_FRAME_TESTS_OPTIONS)
cmake -S . -B build/sanitize -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O0" -DILLUM_FRAME_TESTS_OPTIONS=-O1 \
      -DCMAKE_CXX_COMPILER=clang++ \
      -DILLUM_SANITIZE=ON -DILLUM_BUILD_TESTS=ON -DILLUM_BUILD_FUZZERS=ON -DILLUM_BUILD_BENCHMARKS=OFF -DILLUM_BUILD_EXAMPLES=OFF
cmake --build build/sanitize -j "$jobs"
UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
  ctest --test-dir build/sanitize -j "$jobs" --output-on-failure -LE no_sanitize
