# Configures, builds and runs a tiny consumer project against illum, either through an
# installed package (MODE=find_package) or add_subdirectory (MODE=add_subdirectory).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/app)
file(COPY ${CMAKE_CURRENT_LIST_DIR}/main.cpp DESTINATION ${WORK}/app)

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}")
  endif()
endfunction()

if(MODE STREQUAL "find_package")
  run(${CMAKE_COMMAND} -S ${ILLUM_SOURCE} -B ${WORK}/illum-build -DCMAKE_CXX_COMPILER=${CXX}
      -DILLUM_BUILD_TESTS=OFF -DILLUM_BUILD_BENCHMARKS=OFF -DILLUM_BUILD_EXAMPLES=OFF -DILLUM_INSTALL=ON
      -DCMAKE_INSTALL_PREFIX=${WORK}/prefix)
  run(${CMAKE_COMMAND} --install ${WORK}/illum-build)
  file(WRITE ${WORK}/app/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.25)
project(consumer CXX)
find_package(illum 0.1 CONFIG REQUIRED)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE illum::illum)
]=])
  set(extra -DCMAKE_PREFIX_PATH=${WORK}/prefix)
else()
  file(WRITE ${WORK}/app/CMakeLists.txt "cmake_minimum_required(VERSION 3.25)\nproject(consumer CXX)\nadd_subdirectory(\"${ILLUM_SOURCE}\" illum)\nadd_executable(app main.cpp)\ntarget_link_libraries(app PRIVATE illum::illum)\nif(TARGET illum_catch_main OR ILLUM_BUILD_TESTS)\n  message(FATAL_ERROR \"illum's tests must default OFF when it is not the top-level project\")\nendif()\n")
  set(extra "")
endif()
run(${CMAKE_COMMAND} -S ${WORK}/app -B ${WORK}/app-build -DCMAKE_CXX_COMPILER=${CXX} ${extra})
run(${CMAKE_COMMAND} --build ${WORK}/app-build)
run(${WORK}/app-build/app)
