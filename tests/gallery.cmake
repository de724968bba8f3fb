# The gallery's rasterized demos rendered by the sequential scalar reference and by the tiled
# and SIMD paths, compared bit for bit (gallery_test and, with GCC, gallery_native_test).
illum_add_simd_identity_test(gallery_test INCLUDES ${PROJECT_SOURCE_DIR}/examples)
