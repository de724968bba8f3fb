# Random-scene stress test (float and double renders of seeded random scenes).
illum_add_test(stress_test FRAMES)
# The SIMD-fragment comparison is bit for bit: no FMA contraction (as simd_raster_test).
target_compile_options(stress_test PRIVATE -ffp-contract=off)
