# simd_fragments' batched vertex lighting (Gouraud, flat at a provoking vertex) against one shader
# call per vertex: at the default ISA and, with GCC, at -march=native; no FMA contraction, so the
# images must be bit-identical (see simd_raster.hpp).
illum_add_test(simd_vertex_test)
set(ILLUM_SIMD_VERTEX_TESTS simd_vertex_test)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  illum_add_test(simd_vertex_native_test simd_vertex_test.cpp)
  target_compile_options(simd_vertex_native_test PRIVATE -march=native -Wno-uninitialized)
  list(APPEND ILLUM_SIMD_VERTEX_TESTS simd_vertex_native_test)
endif()
foreach(t ${ILLUM_SIMD_VERTEX_TESTS})
  target_compile_options(${t} PRIVATE -ffp-contract=off)
endforeach()
