#!/usr/bin/env bash
# Issue 7's speed run: llvmpipe (Mesa, via OSMesa) and illum on the same 1920x1080 sphere scenes,
# back to back per thread count (llvmpipe t1, illum t1, llvmpipe t2, illum t2; even rounds illum
# first), ROUNDS times over, then the pairing table (scripts/speed_table.py: per-round ratios,
# their median and range)
# written to docs/speed_table.md. About 2.5 minutes a round with MIN_TIME=0.2 on the idle machine,
# plus the first build. Environment: BUILD_DIR (default build/speed), JOBS (default 2), MIN_TIME
# (seconds per repetition, default 0.2), ROUNDS (default 4). Both sides are timed on wall clock:
# keep the machine otherwise idle; the rounds show how much it drifted anyway.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build/speed}
jobs=${JOBS:-2}
min_time=${MIN_TIME:-0.2}
rounds=${ROUNDS:-4}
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
peer() {
  echo "== round $1: llvmpipe, LP_NUM_THREADS=$2" >&2
  LP_NUM_THREADS=$2 "$build/bench/peer_bench" "${args[@]}" --benchmark_filter="$peer_filter" > "$out/peer_t$2_r$1.json"
}
illum() {
  echo "== round $1: illum, $2 thread(s)" >&2
  "$build/bench/speed_bench" "${args[@]}" --benchmark_filter="/t$2(/|$)" > "$out/illum_t$2_r$1.json"
}
# Odd rounds run llvmpipe first, even rounds illum first: on this VM the second of two
# back-to-back runs was measured slower whichever binary it was, so the order alternates.
for r in $(seq 1 "$rounds"); do
  for t in 1 2; do
    if (( r % 2 )); then peer "$r" "$t"; illum "$r" "$t"; else illum "$r" "$t"; peer "$r" "$t"; fi
  done
done
load_end=$(cut -d' ' -f1-3 /proc/loadavg)
python3 scripts/speed_table.py --dir "$out" --rounds "$rounds" --revision "$revision" --started "$started" \
  --load "1/5/15-minute load average at start: $load_start, at end: $load_end" > docs/speed_table.md
echo "wrote docs/speed_table.md" >&2
