# kernel_bench: the illumination equation per shaded point (model x lights x light kind x
# scalar x colour x math policy), the SIMD batch version and the pay-for-what-you-use pairs.
# Built for this machine's ISA (-march=native) so native_simd<float> has 16 lanes on AVX-512.
add_executable(kernel_bench ${CMAKE_CURRENT_SOURCE_DIR}/kernel_bench.cpp)
target_link_libraries(kernel_bench PRIVATE benchmark::benchmark illum::illum)
illum_project_options(kernel_bench)
target_compile_options(kernel_bench PRIVATE -march=native)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_ps) when inlining sqrt.
  target_compile_options(kernel_bench PRIVATE -Wno-uninitialized)
endif()
