# illum_native_simd_options(<target>): this machine's ISA (-march=native: 16 float lanes with
# AVX-512) without FMA contraction, so SIMD fragments compute exactly what the scalar ones do
# (docs/speed.md). GCC 12 leaves scalar_traits<simd>::select and safe_normalize<batch_vec3> out
# of line at the default limits (a call per select, batches passed through memory): raised here;
# it also warns inside its own avx512fintrin.h (_mm512_undefined_ps) when inlining sqrt.
function(illum_native_simd_options target)
  target_compile_options(${target} PRIVATE -march=native -ffp-contract=off)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE --param=max-inline-insns-single=2000 --param=max-inline-insns-auto=400
                                             --param=inline-unit-growth=1000 --param=large-function-growth=1000
                                             --param=early-inlining-insns=200 --param=max-inline-insns-small=200
                                             -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endfunction()
