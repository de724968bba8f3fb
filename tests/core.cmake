# Unit tests of the core headers (colour, half, material, light, reflection, illumination, overflow, image).
foreach(t color_test half_test material_test light_test reflection_test illumination_test overflow_test image_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    illum_add_test(${t})
  endif()
endforeach()
