# ab_compile_check: scripts/ab.sh's in-process A/B driver (bench/ab/) built as an A/A of this
# tree (both sides from include/) at -O0, only so the harness keeps compiling against the
# library it measures; its frames are not for timing. Measure with scripts/ab.sh, which builds
# the two sides from two revisions with speed_bench's flags.
foreach(side a b)
  add_library(ab_side_${side} OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/ab/ab_side.cpp)
  target_link_libraries(ab_side_${side} PRIVATE illum::illum)
  target_include_directories(ab_side_${side} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(ab_side_${side} PRIVATE illum=illum_${side} peer=peer_${side}
                                                     ILLUM_AB_SIDE=side_${side})
  illum_project_options(ab_side_${side})
  target_compile_options(ab_side_${side} PRIVATE -O0)
endforeach()
add_executable(ab_compile_check ${CMAKE_CURRENT_SOURCE_DIR}/ab/ab_main.cpp $<TARGET_OBJECTS:ab_side_a>
                                $<TARGET_OBJECTS:ab_side_b>)
illum_project_options(ab_compile_check)
