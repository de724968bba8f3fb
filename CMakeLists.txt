cmake_minimum_required(VERSION 3.25)
project(illum VERSION 0.1.0 DESCRIPTION "Header-only lighting and shading templates" LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ILLUM_MASTER_PROJECT ON)
else()
  set(ILLUM_MASTER_PROJECT OFF)
endif()

option(ILLUM_BUILD_TESTS "Build the test suite" ${ILLUM_MASTER_PROJECT})
option(ILLUM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${ILLUM_MASTER_PROJECT})
option(ILLUM_BUILD_EXAMPLES "Build the examples (gallery)" ${ILLUM_MASTER_PROJECT})
option(ILLUM_INSTALL "Generate the install target" ${ILLUM_MASTER_PROJECT})
option(ILLUM_SANITIZE "Build tests with -fsanitize=address,undefined" OFF)
option(ILLUM_WITH_MESA "Build the tests and benchmarks that use Mesa (OSMesa) as reference" ON)
option(ILLUM_BUILD_TRADEOFF_TOOLS
       "With the benchmarks, build the speed/accuracy report's accuracy_report and trade_bench (scripts/tradeoff.sh)" ON)

include(GNUInstallDirs)
find_package(glm CONFIG REQUIRED)

add_library(illum INTERFACE)
add_library(illum::illum ALIAS illum)
target_compile_features(illum INTERFACE cxx_std_20)
target_include_directories(illum INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(illum INTERFACE glm::glm)

if(ILLUM_MASTER_PROJECT AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(ILLUM_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/illum DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS illum EXPORT illumTargets)
  set(ILLUM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/illum)
  install(EXPORT illumTargets NAMESPACE illum:: DESTINATION ${ILLUM_CMAKE_DIR})
  configure_package_config_file(cmake/illumConfig.cmake.in ${PROJECT_BINARY_DIR}/illumConfig.cmake
    INSTALL_DESTINATION ${ILLUM_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/illumConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${PROJECT_BINARY_DIR}/illumConfig.cmake ${PROJECT_BINARY_DIR}/illumConfigVersion.cmake
    DESTINATION ${ILLUM_CMAKE_DIR})
  export(EXPORT illumTargets NAMESPACE illum:: FILE ${PROJECT_BINARY_DIR}/illumTargets.cmake)
endif()

if(ILLUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ILLUM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(ILLUM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
