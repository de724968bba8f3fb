# Execution policies (threads over tiles) and SIMD fragment batches: both compared with the
# sequential scalar reference.
illum_add_test(execution_test)

# SIMD fragments against the scalar reference: at the default ISA (4 lanes with SSE2) and, with
# GCC, at -march=native (16 lanes with AVX-512). Both without FMA contraction, so the lanes run
# the scalar path's IEEE operations and images must be bit-identical (see simd_raster.hpp).
# Two translation units (the paths and the walker; simd_raster_common.hpp shared), so a parallel
# build compiles the halves at once: as one file it was the last object of the sanitizer build.
set(ILLUM_SIMD_RASTER_SOURCES simd_raster_test.cpp simd_raster_walker_test.cpp)
illum_add_test(simd_raster_test ${ILLUM_SIMD_RASTER_SOURCES})
set(ILLUM_SPEED_SIMD_TESTS simd_raster_test)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  illum_add_test(simd_raster_native_test ${ILLUM_SIMD_RASTER_SOURCES})
  target_compile_options(simd_raster_native_test PRIVATE -march=native -Wno-uninitialized)
  list(APPEND ILLUM_SPEED_SIMD_TESTS simd_raster_native_test)
endif()
foreach(t ${ILLUM_SPEED_SIMD_TESTS})
  target_compile_options(${t} PRIVATE -ffp-contract=off)
endforeach()
