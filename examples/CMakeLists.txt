# Example programs; the gallery renders the seed's demos into PNG files.
include(${PROJECT_SOURCE_DIR}/cmake/illum_warnings.cmake)
file(GLOB ILLUM_EXAMPLE_AREAS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(area ${ILLUM_EXAMPLE_AREAS})
  include(${area})
endforeach()
