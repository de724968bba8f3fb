# The README's tour is compiled and run, so it never rots.
add_test(NAME readme:tour
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DWORK=${CMAKE_CURRENT_BINARY_DIR}/readme
          -DCXX=${CMAKE_CXX_COMPILER} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_readme.cmake)
set_tests_properties(readme:tour PROPERTIES LABELS no_sanitize)
