# libFuzzer targets (clang only, -DILLUM_BUILD_FUZZERS=ON): fuzz_shading, run by ctest as
# fuzz:shading for a bounded time over the committed seed corpus.
option(ILLUM_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(ILLUM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "ILLUM_BUILD_FUZZERS needs clang (libFuzzer); the fuzzers are not built with ${CMAKE_CXX_COMPILER_ID}")
  else()
    # -gline-tables-only: file and line in the sanitizers' stack traces at half the compile time
    # of full -g (clang 14 -O1, fuzz_raster.cpp: 252 s vs 467 s)
    set(ILLUM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined,float-divide-by-zero -fno-sanitize-recover=all
        -fno-omit-frame-pointer -gline-tables-only)
    # illum_add_fuzzer(<name> <short> [<seconds>]): tests/fuzz/<name>.cpp, corpus tests/fuzz/corpus/<short>/,
    # ctest fuzz:<short> running for <seconds> (default 30).
    function(illum_add_fuzzer name short)
      set(seconds 30)
      if(ARGC GREATER 2)
        set(seconds ${ARGV2})
      endif()
      add_executable(${name} fuzz/${name}.cpp)
      target_link_libraries(${name} PRIVATE illum::illum)
      target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic -Wshadow ${ILLUM_FUZZ_FLAGS}
                                           ${ILLUM_FRAME_TESTS_OPTIONS})
      target_link_options(${name} PRIVATE ${ILLUM_FUZZ_FLAGS})
      # New inputs go to a build-tree corpus (first directory); the committed seeds are read only.
      set(work ${CMAKE_CURRENT_BINARY_DIR}/fuzz/${short})
      file(MAKE_DIRECTORY ${work}/corpus ${work}/artifacts)
      add_test(NAME fuzz:${short}
        COMMAND ${name} -max_total_time=${seconds} -rss_limit_mb=2048 -artifact_prefix=${work}/artifacts/
                ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${short})
      set_tests_properties(fuzz:${short} PROPERTIES LABELS fuzz TIMEOUT 300
        ENVIRONMENT "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
    endfunction()
    illum_add_fuzzer(fuzz_shading shading)
    illum_add_fuzzer(fuzz_raster raster)
    illum_add_fuzzer(fuzz_gl gl)
  endif()
endif()
