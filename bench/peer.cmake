# The speed/accuracy peer: Mesa llvmpipe through OSMesa (peer_bench), illum's frames of the same
# scenes (trade_bench), and the accuracy report tool (accuracy_report, prints JSON).
# Link OSMesa ONLY: with libGL first on the link line every GL call goes to libGL's dispatch
# (no current GLX context) and silently does nothing.
if(ILLUM_WITH_MESA)
  find_library(OSMESA_LIB OSMesa)
endif()

if(ILLUM_WITH_MESA AND OSMESA_LIB)
  add_executable(peer_bench ${CMAKE_CURRENT_SOURCE_DIR}/peer_bench.cpp)
  target_link_libraries(peer_bench PRIVATE illum::illum benchmark::benchmark ${OSMESA_LIB})
  target_compile_definitions(peer_bench PRIVATE ILLUM_PEER_OSMESA)
  illum_project_options(peer_bench)
elseif(ILLUM_WITH_MESA)
  message(STATUS "illum: libOSMesa not found, peer_bench not built")
endif()

# The speed/accuracy report's tools (scripts/tradeoff.sh); scripts/test.sh leaves them out
# (ILLUM_BUILD_TRADEOFF_TOOLS=OFF): together 234 s of the CI build's compile time.
if(ILLUM_BUILD_TRADEOFF_TOOLS)
  # accuracy_report: JSON error figures of every configuration against the exact reference.
  add_executable(accuracy_report ${PROJECT_SOURCE_DIR}/tools/accuracy_report.cpp)
  target_include_directories(accuracy_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(accuracy_report PRIVATE illum::illum)
  if(ILLUM_WITH_MESA AND OSMESA_LIB)
    target_link_libraries(accuracy_report PRIVATE ${OSMESA_LIB})
    target_compile_definitions(accuracy_report PRIVATE ILLUM_PEER_OSMESA)
  endif()
  illum_project_options(accuracy_report)
  illum_native_simd_options(accuracy_report) # as trade_bench: the SIMD configurations are measured as built for this machine

  # trade_bench: illum's renderer and GL facade on the peer's scenes (names pair with peer_bench).
  add_executable(trade_bench ${CMAKE_CURRENT_SOURCE_DIR}/trade_bench.cpp)
  target_link_libraries(trade_bench PRIVATE illum::illum benchmark::benchmark)
  illum_project_options(trade_bench)
  illum_native_simd_options(trade_bench)
endif()
