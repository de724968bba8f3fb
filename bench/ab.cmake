# ab_compile_check: scripts/ab.sh's in-process A/B driver (bench/ab/) built as an A/A of this
# tree (both sides from include/) at -O0, only so the harness keeps compiling against the
# library it measures; its frames are not for timing. Measure with scripts/ab.sh, which builds
# bench/ab/CMakeLists.txt with the two sides from two revisions and speed_bench's flags.
include(${CMAKE_CURRENT_SOURCE_DIR}/ab/ab_targets.cmake)
illum_ab_driver(ab_compile_check ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include)
foreach(target ab_compile_check ab_compile_check_a ab_compile_check_b)
  illum_project_options(${target})
  target_compile_options(${target} PRIVATE -O0)
endforeach()
