# The gallery's rasterized demos rendered by the sequential scalar reference and by the tiled
# and SIMD paths, compared bit for bit: with GCC at -march=native (gallery_native_test), with
# clang at the default ISA (gallery_test, under the sanitizers in scripts/test.sh).
illum_add_simd_identity_test(gallery_test INCLUDES ${PROJECT_SOURCE_DIR}/examples GCC_NATIVE_ONLY FRAMES)
