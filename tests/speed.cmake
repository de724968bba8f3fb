# Execution policies (threads over tiles) and SIMD fragment batches: both compared with the
# sequential scalar reference.
illum_add_test(execution_test FRAMES)

# SIMD fragments against the scalar reference: with GCC at -march=native (16 lanes with AVX-512,
# 8 with AVX2; simd_raster_native_test), with clang at the default ISA (4 lanes with SSE2,
# simd_raster_test, in scripts/test.sh under the sanitizers). Both without FMA contraction, so the
# lanes run the scalar path's IEEE operations and images must be bit-identical (see
# simd_raster.hpp). Two translation units (the paths and the walker; simd_raster_common.hpp
# shared), so a parallel build compiles the halves at once.
illum_add_simd_identity_test(simd_raster_test simd_raster_test.cpp simd_raster_walker_test.cpp GCC_NATIVE_ONLY FRAMES)
