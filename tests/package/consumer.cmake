# Builds and runs tests/package/consumer against cobuild the way a user would (cmake -P):
#   MODE=installed     `cmake --install` of this build into a scratch prefix; the consumer
#                      finds it with find_package(cobuild COMPONENTS coord) while Box2D,
#                      OpenCV, toml++ and libpng are hidden from it (coord needs only Eigen);
#                      the same source is then compiled with the flags of cobuild-coord.pc,
#                      and tests/package/all_components configured (every component found).
#   MODE=subdirectory  the consumer add_subdirectory()s this source tree's coord/.
# Inputs: MODE, COBUILD_SOURCE_DIR, COBUILD_BINARY_DIR, WORK_DIR, CXX, GENERATOR, WERROR,
# LIBDIR (CMAKE_INSTALL_LIBDIR of the build).
cmake_minimum_required(VERSION 3.25)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "package consumer (${MODE}): ${what} fails (${code}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(consumer ${COBUILD_SOURCE_DIR}/tests/package/consumer)
file(REMOVE_RECURSE ${WORK_DIR})
# No build type: unoptimised, the quickest to compile.
set(configure_args -S ${consumer} -B ${WORK_DIR}/build -G ${GENERATOR} --no-warn-unused-cli
    -DCMAKE_BUILD_TYPE= -DCMAKE_CXX_COMPILER=${CXX} -DCONSUMER_WERROR=${WERROR})

if(MODE STREQUAL "installed")
  set(prefix ${WORK_DIR}/prefix)
  run("cmake --install" ${CMAKE_COMMAND} --install ${COBUILD_BINARY_DIR} --prefix ${prefix})
  foreach(hidden box2d OpenCV tomlplusplus PNG)
    list(APPEND configure_args -DCMAKE_DISABLE_FIND_PACKAGE_${hidden}=ON)
  endforeach()
  list(APPEND configure_args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
elseif(MODE STREQUAL "subdirectory")
  list(APPEND configure_args -DCOBUILD_COORD_SOURCE=${COBUILD_SOURCE_DIR}/coord)
else()
  message(FATAL_ERROR "package consumer: MODE must be installed or subdirectory, not '${MODE}'")
endif()

run("configure" ${CMAKE_COMMAND} ${configure_args})
run("build" ${CMAKE_COMMAND} --build ${WORK_DIR}/build -j 2)
run("the program" ${WORK_DIR}/build/two_agent_auction)
message(STATUS "${run_output}")

if(MODE STREQUAL "installed")
  # cobuild-coord.pc: pkg-config's flags alone build the same program.
  find_program(PKG_CONFIG pkg-config REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
  run("pkg-config" ${PKG_CONFIG} --cflags --libs cobuild-coord)
  string(STRIP "${run_output}" flags)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  set(werror "")
  if(WERROR)
    set(werror -Werror)
  endif()
  run("compiling with pkg-config's flags" ${CXX} -std=c++20 -Wall -Wextra ${werror}
      ${consumer}/two_agent_auction.cpp ${flags} -o ${WORK_DIR}/pc_auction)
  run("the pkg-config build" ${WORK_DIR}/pc_auction)
  # Every other component finds its own dependencies (configured only: building it is slow).
  run("configuring all components" ${CMAKE_COMMAND}
      -S ${COBUILD_SOURCE_DIR}/tests/package/all_components -B ${WORK_DIR}/all -G ${GENERATOR}
      -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
endif()
file(REMOVE_RECURSE ${WORK_DIR})
