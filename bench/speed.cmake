# speed_bench: issue 7's frames (1 and 2 threads, scalar and SIMD fragments), named to pair with
# peer_bench. Built for this machine's ISA (-march=native: 16 float lanes with AVX-512) and without
# FMA contraction, so the SIMD fragments compute exactly what the scalar ones do (docs/speed.md).
add_executable(speed_bench ${CMAKE_CURRENT_SOURCE_DIR}/speed_bench.cpp)
target_link_libraries(speed_bench PRIVATE illum::illum benchmark::benchmark)
illum_native_simd_options(speed_bench)
illum_project_options(speed_bench)
