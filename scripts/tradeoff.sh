#!/usr/bin/env bash
# One command for the speed/accuracy report: builds the peer (Mesa llvmpipe via OSMesa), illum's
# frame benchmarks and the accuracy tool in Release, runs them (llvmpipe at 1 and 2 threads,
# Google Benchmark JSON), and writes docs/tradeoff.md and docs/tradeoff.svg (scripts/tradeoff.py).
# Takes about 8-10 minutes on 2 cores plus the first build (~5 minutes). Environment: BUILD_DIR
# (default build/tradeoff), JOBS (default 2), MIN_TIME (benchmark seconds per repetition, default
# 0.2), ACCURACY_WIDTH/ACCURACY_HEIGHT (default 960x540), QUICK=1 (1080p and 20k triangles only).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build/tradeoff}
jobs=${JOBS:-2}
min_time=${MIN_TIME:-0.2}
out=$build/tradeoff
mkdir -p "$out" docs
# the source the binaries are built from (uncommitted changes under include/, bench/, tools/ noted)
revision=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if [[ -n "$(git status --porcelain -- include bench tools 2>/dev/null)" ]]; then revision="$revision + uncommitted changes"; fi

fresh=()
if [[ ! -f "$build/CMakeCache.txt" ]]; then fresh=(-DILLUM_BUILD_TESTS=OFF -DILLUM_BUILD_EXAMPLES=OFF); fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DILLUM_BUILD_BENCHMARKS=ON -DILLUM_WITH_MESA=ON "${fresh[@]}" \
      > "$out/cmake.log"
targets="peer_bench accuracy_report"
if cmake --build "$build" --target help | grep -q '\btrade_bench\b'; then targets="$targets trade_bench"; fi
cmake --build "$build" --target $targets -j "$jobs"

export MESA_SHADER_CACHE_DISABLE=true
bench_args=(--benchmark_format=json --benchmark_min_time="$min_time" --benchmark_repetitions=3
            --benchmark_report_aggregates_only=true)
# accuracy images at 960x540 (a quarter of the benchmark frames' pixels) keep the run short;
# the per-pixel error figures do not depend on the resolution except at the silhouette.
accuracy_args=(--width "${ACCURACY_WIDTH:-960}" --height "${ACCURACY_HEIGHT:-540}")
filter=.
if [[ "${QUICK:-0}" == 1 ]]; then accuracy_args+=(--quick); filter='1920x1080'; fi

load_start=$(cut -d' ' -f1-3 /proc/loadavg)
echo "== accuracy" >&2
"$build/bench/accuracy_report" "${accuracy_args[@]}" > "$out/accuracy.json"

# llvmpipe reads LP_NUM_THREADS once, at the first context: one process per thread count.
# peer_bench raises glibc's malloc trim/mmap thresholds itself (mallopt); --peer_default_malloc
# keeps the defaults, measured once on the 1080p scenes to show what they cost.
for threads in 1 2; do
  echo "== llvmpipe, LP_NUM_THREADS=$threads" >&2
  LP_NUM_THREADS=$threads "$build/bench/peer_bench" "${bench_args[@]}" --benchmark_filter="$filter" \
    > "$out/peer_t$threads.json"
done
echo "== llvmpipe, glibc default malloc" >&2
LP_NUM_THREADS=2 "$build/bench/peer_bench" --peer_default_malloc "${bench_args[@]}" \
  --benchmark_filter='1920x1080/(clear_only|uv200k/(dir1|mix8)/(gl_smooth|glsl_blinn_phong))' > "$out/peer_default_malloc.json"

illum_json=""
if [[ -x "$build/bench/trade_bench" ]]; then
  echo "== illum" >&2
  "$build/bench/trade_bench" "${bench_args[@]}" --benchmark_filter="$filter" > "$out/illum.json"
  illum_json="$out/illum.json"
fi

load_end=$(cut -d' ' -f1-3 /proc/loadavg)
compiler=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
compiler_version="$("$compiler" --version | head -n 1) (-O3 -DNDEBUG, CMake Release)"
python3 scripts/tradeoff.py --accuracy "$out/accuracy.json" --peer1 "$out/peer_t1.json" --peer2 "$out/peer_t2.json" \
  --peer-default-malloc "$out/peer_default_malloc.json" ${illum_json:+--illum "$illum_json"} \
  --compiler "$compiler_version" --load "1/5/15-minute load average at start: $load_start, at end: $load_end" --command "scripts/tradeoff.sh" --revision "$revision" \
  --out-md docs/tradeoff.md --out-svg docs/tradeoff.svg
echo "wrote docs/tradeoff.md and docs/tradeoff.svg" >&2
