# simd_fragments' batched vertex lighting (Gouraud, flat at a provoking vertex) against one shader
# call per vertex, bit for bit (simd_vertex_test and, with GCC, simd_vertex_native_test).
illum_add_simd_identity_test(simd_vertex_test)
