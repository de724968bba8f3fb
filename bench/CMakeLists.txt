# Google Benchmark programs. Each area adds its benchmarks in bench/<area>.cmake.
find_package(benchmark REQUIRED)
include(${PROJECT_SOURCE_DIR}/cmake/illum_warnings.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/illum_native_simd.cmake)
file(GLOB ILLUM_BENCH_AREAS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(area ${ILLUM_BENCH_AREAS})
  include(${area})
endforeach()
