# Test suite: Catch2 unit tests (one file per public header), static concept checks,
# compile-fail tests, header self-containment, and packaging/consumer tests.
find_package(Catch2 2 REQUIRED)
include(Catch)
include(${PROJECT_SOURCE_DIR}/cmake/illum_warnings.cmake)

add_library(illum_catch_main STATIC catch_main.cpp)
target_link_libraries(illum_catch_main PUBLIC Catch2::Catch2 illum::illum)
illum_project_options(illum_catch_main)
# Catch2's own implementation (runner, reporters), not the code under test: unoptimised, it
# compiles in 17 s instead of 40 s (g++ -O3) and 52 s (clang -O1 with ASan + UBSan).
target_compile_options(illum_catch_main PRIVATE -O0)

# Compile options for the tests that draw many full frames (FRAMES below) and for the
# fuzzers, after the build's own flags. scripts/test.sh's sanitizer build compiles at -O0 and
# passes -O1 here: under ASan + UBSan at -O0 these ran for minutes (clang 14: execution_test
# 603 s, simd_raster_test 388 s of test time), the fuzzers executed 2.7x fewer inputs, while
# every other test ran in seconds and compiled in about half the time of -O1.
set(ILLUM_FRAME_TESTS_OPTIONS "" CACHE STRING
    "Extra compile options for the frame-drawing tests and the fuzzers (scripts/test.sh: -O1 under the sanitizers)")

# illum_add_test(<name> [sources...] [LIBS libs...] [FRAMES]): a Catch2 executable registered
# with ctest. FRAMES: it draws many full frames, so it gets ILLUM_FRAME_TESTS_OPTIONS.
function(illum_add_test name)
  cmake_parse_arguments(ARG "FRAMES" "" "LIBS" ${ARGN})
  set(sources ${ARG_UNPARSED_ARGUMENTS})
  if(NOT sources)
    set(sources ${name}.cpp)
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE illum_catch_main ${ARG_LIBS})
  illum_project_options(${name})
  if(ARG_FRAMES AND ILLUM_FRAME_TESTS_OPTIONS)
    target_compile_options(${name} PRIVATE ${ILLUM_FRAME_TESTS_OPTIONS})
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" DISCOVERY_TIMEOUT 60)
endfunction()

# illum_add_simd_identity_test(<name> [sources...] [INCLUDES dirs...] [GCC_NATIVE_ONLY] [FRAMES]): a test
# whose SIMD images must equal the scalar ones bit for bit, so it is built without FMA
# contraction; at the default ISA as <name> and, with GCC, also at -march=native (16 float lanes
# with AVX-512) as <name minus _test>_native_test. clang 14 is used at the default ISA only (see
# simd.hpp). GCC_NATIVE_ONLY: with GCC only the native build, for the whole-renderer comparisons
# that are the costliest files to compile (scripts/test.sh's clang build compiles them at the
# default ISA, under the sanitizers); the lane-level tests keep both ISAs with GCC. FRAMES as
# for illum_add_test.
function(illum_add_simd_identity_test name)
  cmake_parse_arguments(ARG "GCC_NATIVE_ONLY;FRAMES" "" "INCLUDES" ${ARGN})
  set(sources ${ARG_UNPARSED_ARGUMENTS})
  if(NOT sources)
    set(sources ${name}.cpp)
  endif()
  set(frames)
  if(ARG_FRAMES)
    set(frames FRAMES)
  endif()
  set(targets)
  if(NOT (ARG_GCC_NATIVE_ONLY AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"))
    illum_add_test(${name} ${sources} ${frames})
    list(APPEND targets ${name})
  endif()
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    string(REGEX REPLACE "_test$" "" stem ${name})
    illum_add_test(${stem}_native_test ${sources} ${frames})
    target_compile_options(${stem}_native_test PRIVATE -march=native -Wno-uninitialized)
    list(APPEND targets ${stem}_native_test)
  endif()
  foreach(t ${targets})
    target_compile_options(${t} PRIVATE -ffp-contract=off)
    if(ARG_INCLUDES)
      target_include_directories(${t} PRIVATE ${ARG_INCLUDES})
    endif()
  endforeach()
endfunction()

# ---- static concept checks (positive and negative static_asserts)
add_library(illum_static_checks OBJECT static/concepts_test.cpp)
target_link_libraries(illum_static_checks PRIVATE illum::illum)
illum_project_options(illum_static_checks)

# ---- tests that run the compiler directly
get_target_property(ILLUM_GLM_INCLUDE glm::glm INTERFACE_INCLUDE_DIRECTORIES)
if(NOT ILLUM_GLM_INCLUDE)
  set(ILLUM_GLM_INCLUDE /usr/include)
endif()
set(ILLUM_COMPILE ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include)
foreach(dir ${ILLUM_GLM_INCLUDE})
  list(APPEND ILLUM_COMPILE -I${dir})
endforeach()

# Every public header compiles on its own: one generated translation unit per header.
file(GLOB_RECURSE ILLUM_PUBLIC_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/include
     ${PROJECT_SOURCE_DIR}/include/illum/*.hpp)
foreach(header ${ILLUM_PUBLIC_HEADERS})
  if(header MATCHES "/detail/")
    continue()
  endif()
  string(MAKE_C_IDENTIFIER ${header} id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(WRITE ${tu}.in "#include <${header}>\n#include <${header}>\nint main() { return 0; }\n")
  configure_file(${tu}.in ${tu} COPYONLY)
  add_test(NAME header:${header} COMMAND ${ILLUM_COMPILE} -Wall -Wextra -Werror ${tu})
  set_tests_properties(header:${header} PROPERTIES LABELS no_sanitize)
endforeach()

# Every public header together, at -Wpedantic, at the default ISA and -march=native (which
# selects the intrinsic paths: F16C, AVX2, AVX-512), with this build's compiler and, when
# installed, the other of g++ / clang++ (clang 14's _cvtss_sh macro once warned in half.hpp).
set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers/all_headers.cpp)
set(all_includes "")
foreach(header ${ILLUM_PUBLIC_HEADERS})
  if(NOT header MATCHES "/detail/")
    string(APPEND all_includes "#include <${header}>\n")
  endif()
endforeach()
file(WRITE ${tu}.in "${all_includes}int main() { return 0; }\n")
configure_file(${tu}.in ${tu} COPYONLY)
set(pedantic_compilers ${CMAKE_CXX_COMPILER})
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_program(ILLUM_OTHER_CXX NAMES clang++ clang++-14)
else()
  find_program(ILLUM_OTHER_CXX NAMES g++ g++-12)
endif()
if(ILLUM_OTHER_CXX)
  list(APPEND pedantic_compilers ${ILLUM_OTHER_CXX})
endif()
set(glm_flags)
foreach(dir ${ILLUM_GLM_INCLUDE})
  list(APPEND glm_flags -I${dir})
endforeach()
foreach(cxx ${pedantic_compilers})
  get_filename_component(cxx_name ${cxx} NAME)
  foreach(isa default native)
    set(isa_flag)
    if(isa STREQUAL "native")
      set(isa_flag -march=native)
    endif()
    add_test(NAME header_pedantic:${cxx_name}:${isa}
             COMMAND ${cxx} -std=c++20 -fsyntax-only ${isa_flag} -Wall -Wextra -Wpedantic -Werror
                     -I${PROJECT_SOURCE_DIR}/include ${glm_flags} ${tu})
    set_tests_properties(header_pedantic:${cxx_name}:${isa} PROPERTIES LABELS no_sanitize)
  endforeach()
endforeach()

# Compile-fail tests: each file must fail to compile with a message naming the unmet
# requirement, given as "// expect: <regex>" in the file.
file(GLOB ILLUM_COMPILE_FAIL ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(file ${ILLUM_COMPILE_FAIL})
  get_filename_component(stem ${file} NAME_WE)
  file(STRINGS ${file} expect REGEX "^// expect: ")
  string(REPLACE "// expect: " "" expect "${expect}")
  add_test(NAME compile_fail:${stem} COMMAND ${ILLUM_COMPILE} ${file})
  set_tests_properties(compile_fail:${stem} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}")
  # and it must really fail: the same file compiles when ILLUM_COMPILE_FAIL_CONTROL is set
  add_test(NAME compile_fail_control:${stem} COMMAND ${ILLUM_COMPILE} -DILLUM_COMPILE_FAIL_CONTROL ${file})
  set_tests_properties(compile_fail:${stem} compile_fail_control:${stem} PROPERTIES LABELS no_sanitize)
endforeach()

# "Drop the headers in": a program built with nothing but -I include and GLM.
add_test(NAME consumer:drop_in
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -I${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/consumer/main.cpp
          -o ${CMAKE_CURRENT_BINARY_DIR}/drop_in_consumer)

# find_package(illum) against an installed copy, and add_subdirectory(illum).
add_test(NAME consumer:find_package
  COMMAND ${CMAKE_COMMAND} -DILLUM_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_fp
          -DMODE=find_package -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
add_test(NAME consumer:add_subdirectory
  COMMAND ${CMAKE_COMMAND} -DILLUM_SOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_as
          -DMODE=add_subdirectory -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer:drop_in consumer:find_package consumer:add_subdirectory PROPERTIES LABELS no_sanitize)

# Each area of the library (rasterizer, mesh, GL facade, robustness, ...) registers its
# tests in its own tests/<area>.cmake, using illum_add_test().
file(GLOB ILLUM_TEST_AREAS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(area ${ILLUM_TEST_AREAS})
  include(${area})
endforeach()
