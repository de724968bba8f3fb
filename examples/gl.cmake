# The GL facade example: the many-materials sphere grid through illum::gl and through Mesa
# (OSMesa alone, never -lGL before it).
if(ILLUM_WITH_MESA AND TARGET illum_examples_png)
  find_library(ILLUM_EXAMPLES_OSMESA_LIB OSMesa)
  if(ILLUM_EXAMPLES_OSMESA_LIB)
    add_executable(gl_materials ${CMAKE_CURRENT_SOURCE_DIR}/gl_materials.cpp)
    target_link_libraries(gl_materials PRIVATE illum_examples_png ${ILLUM_EXAMPLES_OSMESA_LIB})
    illum_project_options(gl_materials)
  endif()
endif()
