# Execution policies (threads over tiles) and SIMD fragment batches: both compared with the
# sequential scalar reference.
illum_add_test(execution_test)

# SIMD fragments against the scalar reference: at the default ISA (4 lanes with SSE2) and, with
# GCC, at -march=native (16 lanes with AVX-512). Both without FMA contraction, so the lanes run
# the scalar path's IEEE operations and images must be bit-identical (see simd_raster.hpp).
illum_add_test(simd_raster_test)
set(ILLUM_SPEED_SIMD_TESTS simd_raster_test)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  illum_add_test(simd_raster_native_test simd_raster_test.cpp)
  target_compile_options(simd_raster_native_test PRIVATE -march=native -Wno-uninitialized)
  list(APPEND ILLUM_SPEED_SIMD_TESTS simd_raster_native_test)
endif()
foreach(t ${ILLUM_SPEED_SIMD_TESTS})
  target_compile_options(${t} PRIVATE -ffp-contract=off)
endforeach()
