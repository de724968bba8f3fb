# Mesh tools: topology and measurements, clean-up, normals, subdivision, generators, OBJ I/O.
foreach(t mesh_test mesh_cleanup_test mesh_normals_test subdivide_test mesh_generators_test)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    illum_add_test(${t})
  endif()
endforeach()

find_package(tinyobjloader QUIET CONFIG)
if(TARGET tinyobjloader::tinyobjloader AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/obj_test.cpp)
  illum_add_test(obj_test LIBS tinyobjloader::tinyobjloader)
  target_compile_definitions(obj_test PRIVATE
    ILLUM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ILLUM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
