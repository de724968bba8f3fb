# The gallery's rasterized demos rendered by the sequential scalar reference and by the tiled
# and SIMD paths, compared bit for bit: at the default ISA and, with GCC, at -march=native (16
# lanes with AVX-512); no FMA contraction (see simd_raster.hpp).
set(ILLUM_GALLERY_TESTS gallery_test)
illum_add_test(gallery_test)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  illum_add_test(gallery_native_test gallery_test.cpp)
  target_compile_options(gallery_native_test PRIVATE -march=native -Wno-uninitialized)
  list(APPEND ILLUM_GALLERY_TESTS gallery_native_test)
endif()
foreach(t ${ILLUM_GALLERY_TESTS})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_compile_options(${t} PRIVATE -ffp-contract=off)
endforeach()
