# speed_bench: issue 7's frames (1 and 2 threads, scalar and SIMD fragments), named to pair with
# peer_bench. Built for this machine's ISA (-march=native: 16 float lanes with AVX-512) and without
# FMA contraction, so the SIMD fragments compute exactly what the scalar ones do (docs/speed.md).
add_executable(speed_bench ${CMAKE_CURRENT_SOURCE_DIR}/speed_bench.cpp)
target_link_libraries(speed_bench PRIVATE illum::illum benchmark::benchmark)
target_compile_options(speed_bench PRIVATE -march=native -ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 leaves scalar_traits<simd>::select and safe_normalize<batch_vec3> out of line at the
  # default limits (a call per select, batches passed through memory): raise them here.
  target_compile_options(speed_bench PRIVATE --param=max-inline-insns-single=2000 --param=max-inline-insns-auto=400
                                             --param=inline-unit-growth=1000 --param=large-function-growth=1000
                                             --param=early-inlining-insns=200 --param=max-inline-insns-small=200)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_ps) when inlining sqrt.
  target_compile_options(speed_bench PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)
endif()
illum_project_options(speed_bench)
