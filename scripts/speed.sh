#!/usr/bin/env bash
# Issue 7's speed run: llvmpipe (Mesa, via OSMesa) and illum on the same 1920x1080 sphere scenes,
# alternating per thread count (llvmpipe t1, illum t1, llvmpipe t2, illum t2), then the pairing
# table (scripts/speed_table.py) written to docs/speed_table.md. About 4 minutes on the idle
# machine plus the first build. Environment: BUILD_DIR (default build/speed), JOBS (default 2),
# MIN_TIME (seconds per repetition, default 0.2). Keep the machine otherwise idle: both sides
# are timed on wall clock.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build/speed}
jobs=${JOBS:-2}
min_time=${MIN_TIME:-0.2}
out=$build/speed
mkdir -p "$out" docs
revision=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
if [[ -n "$(git status --porcelain -- include bench 2>/dev/null)" ]]; then revision="$revision + uncommitted changes"; fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DILLUM_BUILD_BENCHMARKS=ON -DILLUM_WITH_MESA=ON > "$out/cmake.log"
cmake --build "$build" --target speed_bench peer_bench -j "$jobs"

export MESA_SHADER_CACHE_DISABLE=true
args=(--benchmark_format=json --benchmark_min_time="$min_time" --benchmark_repetitions=3
      --benchmark_report_aggregates_only=true)
peer_filter='1920x1080/(clear_only|uv(20k|200k)/((dir1|mix8)/(gl_flat|gl_smooth)|mix8/glsl_blinn_phong))'
load_start=$(cut -d' ' -f1-3 /proc/loadavg)
started=$(date -u '+%Y-%m-%d %H:%M UTC')
for t in 1 2; do
  echo "== llvmpipe, LP_NUM_THREADS=$t" >&2
  LP_NUM_THREADS=$t "$build/bench/peer_bench" "${args[@]}" --benchmark_filter="$peer_filter" > "$out/peer_t$t.json"
  echo "== illum, $t thread(s)" >&2
  "$build/bench/speed_bench" "${args[@]}" --benchmark_filter="/t$t(/|$)" > "$out/illum_t$t.json"
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
python3 scripts/speed_table.py --peer1 "$out/peer_t1.json" --peer2 "$out/peer_t2.json" \
  --illum "$out/illum_t1.json" "$out/illum_t2.json" --revision "$revision" --started "$started" \
  --load "1/5/15-minute load average at start: $load_start, at end: $load_end" > docs/speed_table.md
echo "wrote docs/speed_table.md" >&2
