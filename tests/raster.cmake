# Rasterizer, interpolators (shading models) and renderer tests.
foreach(t raster_test interpolate_test renderer_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    illum_add_test(${t})
  endif()
endforeach()
