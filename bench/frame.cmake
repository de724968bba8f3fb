# frame_bench: whole 1920x1080 frames through renderer<> (each interpolator x {1, 8} lights x
# {20k, 200k}-triangle spheres); counters pixels/s and ms/frame.
add_executable(frame_bench ${CMAKE_CURRENT_SOURCE_DIR}/frame_bench.cpp)
target_link_libraries(frame_bench PRIVATE illum::illum benchmark::benchmark)
illum_project_options(frame_bench)
