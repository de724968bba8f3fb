# The seed's demo gallery (PNG files).
add_library(illum_examples_png STATIC ${CMAKE_CURRENT_SOURCE_DIR}/png.cpp)
target_link_libraries(illum_examples_png PUBLIC illum::illum)
target_include_directories(illum_examples_png PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(gallery ${CMAKE_CURRENT_SOURCE_DIR}/gallery.cpp)
target_link_libraries(gallery PRIVATE illum_examples_png)
illum_project_options(gallery)
