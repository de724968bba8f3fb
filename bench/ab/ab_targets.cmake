# illum_ab_driver(<executable> <side a's include directory> <side b's include directory>):
# scripts/ab.sh's in-process A/B driver. bench/ab/ab_side.cpp is compiled once per side, against
# that directory's illum/ headers with the library's namespace renamed (illum_a, illum_b), as the
# object libraries <executable>_a and <executable>_b, and linked with bench/ab/ab_main.cpp.
# Used by bench/ab/CMakeLists.txt (scripts/ab.sh's build) and bench/ab.cmake (the compile check).
function(illum_ab_driver exe include_a include_b)
  set(dir ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  foreach(side a b)
    add_library(${exe}_${side} OBJECT ${dir}/ab_side.cpp)
    target_include_directories(${exe}_${side} PRIVATE ${include_${side}} ${dir}/..)
    target_compile_definitions(${exe}_${side} PRIVATE illum=illum_${side} peer=peer_${side}
                                                      ILLUM_AB_SIDE=side_${side})
    target_compile_features(${exe}_${side} PRIVATE cxx_std_20)
    target_link_libraries(${exe}_${side} PRIVATE glm::glm)
  endforeach()
  find_package(Threads REQUIRED)
  add_executable(${exe} ${dir}/ab_main.cpp $<TARGET_OBJECTS:${exe}_a> $<TARGET_OBJECTS:${exe}_b>)
  target_compile_features(${exe} PRIVATE cxx_std_20)
  target_include_directories(${exe} PRIVATE ${dir}/..)
  target_link_libraries(${exe} PRIVATE Threads::Threads)
endfunction()
