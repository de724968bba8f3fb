# Unit tests of the core headers (colour, half, material, light, reflection, illumination, overflow, image,
# and the building blocks: scalar rules, vectors, math policies, errors).
foreach(t color_test half_test material_test light_test reflection_test illumination_test overflow_test image_test
          scalar_test vec_test math_test error_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    illum_add_test(${t})
  endif()
endforeach()
# half.hpp's F16C instruction path (taken when the compiler targets F16C): the same tests.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mf16c ILLUM_HAS_MF16C)
if(ILLUM_HAS_MF16C)
  illum_add_test(half_f16c_test half_test.cpp)
  target_compile_options(half_f16c_test PRIVATE -mf16c)
endif()
