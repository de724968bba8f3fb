# The GL facade: unit tests (defaults, errors, state) and the pixel-by-pixel comparison with
# Mesa llvmpipe through OSMesa (linked with OSMesa alone: -lGL before it would hijack the calls).
illum_add_test(gl_test)
if(ILLUM_WITH_MESA)
  find_library(OSMESA_LIB OSMesa)
  find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
  find_path(STB_INCLUDE_DIR stb/stb_image_write.h)
  if(OSMESA_LIB AND OSMESA_INCLUDE_DIR AND STB_INCLUDE_DIR)
    illum_add_test(gl_conformance_test LIBS ${OSMESA_LIB})
    target_include_directories(gl_conformance_test PRIVATE ${OSMESA_INCLUDE_DIR} ${STB_INCLUDE_DIR})
    # stb_image_write is third-party code compiled in this translation unit
    target_compile_options(gl_conformance_test PRIVATE -Wno-missing-field-initializers)
  else()
    message(STATUS "illum: OSMesa or stb not found, gl_conformance_test skipped")
  endif()
endif()
