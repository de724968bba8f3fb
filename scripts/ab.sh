#!/usr/bin/env bash
# In-process A/B of two versions of the library on speed_bench's frames: both versions are
# compiled into one binary (bench/ab/ab_side.cpp once per side, the library's namespace renamed
# illum_a / illum_b; bench/ab/ab_main.cpp the driver), which draws each scene with side A and
# side B in alternating order, ROUNDS times FRAMES frames a side, and prints each side's median
# ms, the median of the rounds' A/B ratios (> 1: B faster) with the smallest and largest round,
# and whether the two sides' images are identical (colour and depth bytes). The machine noise
# cancels out of a ratio taken within a round far better than between two benchmark runs; an
# A/A (the same version on both sides) shows what is left of it: treat a ratio inside the A/A's
# range as no change.
#
# Usage: bash scripts/ab.sh [-r ROUNDS] [-f FRAMES] A B [scene...]
#   A, B    a git revision (its include/ tree, through git archive) or a directory holding an
#           illum/ header tree (include for the working tree)
#   scene   <uv20k|uv200k>/<dir1|mix8>/<gl_smooth|gl_flat|glsl_blinn_phong>/t<1|2>/<variant>,
#           variant simd_fast_pow or simd_fast_pow_rgba8 (glsl_blinn_phong also simd2_fast_pow and
#           simd2_fast_pow_rgba8), as speed_bench names them; default: Gouraud and flat into rgba8,
#           1 light, both spheres, 1 thread, and Phong 8 lights two batches a call into rgba8 on 20k
# Defaults: ROUNDS 20, FRAMES 10. Environment: BUILD_DIR (default build/ab, relative to the
# checkout), CXX (default g++). Both sides are built from this checkout's bench/ab/ab_side.cpp
# and bench/peer.hpp by bench/ab/CMakeLists.txt, with speed_bench's flags (Release, -march=native
# -ffp-contract=off, GCC's inline limits raised: cmake/illum_native_simd.cmake); a revision whose
# API the scenes do not match fails to compile. About 1-3 minutes to build.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=20
frames=10
while getopts r:f: option; do
  case $option in
    r) rounds=$OPTARG ;;
    f) frames=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if (( $# < 2 )); then
  echo "usage: bash scripts/ab.sh [-r ROUNDS] [-f FRAMES] A B [scene...]" >&2
  exit 2
fi
out=${BUILD_DIR:-build/ab}
cxx=${CXX:-g++}
mkdir -p "$out"

# headers <revision or directory> <destination>: the illum/ header tree at <destination>/illum
headers() {
  rm -rf "$2"
  mkdir -p "$2"
  if [[ -d $1/illum ]]; then
    cp -r "$1/illum" "$2/"
  else
    git archive "$1" include | tar -x -C "$2" --strip-components=1
  fi
  # newer than the last build's objects (git archive keeps the commit's times): always rebuilt
  find "$2" -type f -exec touch {} +
}
headers "$1" "$out/a"
headers "$2" "$out/b"
echo "A: $1, B: $2" >&2
shift 2
scenes=("$@")
if (( ${#scenes[@]} == 0 )); then
  scenes=(uv20k/dir1/gl_smooth/t1/simd_fast_pow_rgba8 uv200k/dir1/gl_smooth/t1/simd_fast_pow_rgba8
          uv20k/dir1/gl_flat/t1/simd_fast_pow_rgba8 uv200k/dir1/gl_flat/t1/simd_fast_pow_rgba8
          uv20k/mix8/glsl_blinn_phong/t1/simd2_fast_pow_rgba8)
fi

# bench/ab/CMakeLists.txt: the two sides with speed_bench's flags (cmake/illum_native_simd.cmake)
abs=$(cd "$out" && pwd)
cmake -S bench/ab -B "$abs/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
      -DILLUM_AB_A="$abs/a" -DILLUM_AB_B="$abs/b" > "$out/cmake.log"
cmake --build "$abs/build" -j "$(nproc)" > "$out/build.log" || { cat "$out/build.log" >&2; exit 1; }
"$out/build/ab" "$rounds" "$frames" "${scenes[@]}"
