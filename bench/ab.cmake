# ab_bench: scripts/ab.sh's in-process A/B driver (bench/ab/), built here as an A/A of this tree
# (both sides from include/) so the harness keeps compiling against the library it measures;
# scripts/ab.sh builds the real A/B of two revisions. `ab_bench <rounds> <frames> <scene>...`
foreach(side a b)
  add_library(ab_side_${side} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/ab/ab_side.cpp)
  target_link_libraries(ab_side_${side} PRIVATE illum::illum)
  target_include_directories(ab_side_${side} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(ab_side_${side} PRIVATE illum=illum_${side} peer=peer_${side}
                                                     ILLUM_AB_SIDE=side_${side})
  illum_native_simd_options(ab_side_${side})
  illum_project_options(ab_side_${side})
endforeach()
add_executable(ab_bench ${CMAKE_CURRENT_SOURCE_DIR}/ab/ab_main.cpp $<TARGET_OBJECTS:ab_side_a>
                        $<TARGET_OBJECTS:ab_side_b>)
illum_project_options(ab_bench)
