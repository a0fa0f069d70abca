cmake_minimum_required(VERSION 3.25)
project(cobuild VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COBUILD_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(COBUILD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COBUILD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COBUILD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(COBUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)


include(GNUInstallDirs)
include(cmake/CobuildTargets.cmake)
# The static libraries are linked into the recorder module (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Where the recorder module is installed (make_recorder() looks there too).
set(cobuild_recorder_install_dir ${CMAKE_INSTALL_LIBDIR}/cobuild)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(box2d 2.4 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)

add_subdirectory(coord)
add_subdirectory(physics)
add_subdirectory(render)
add_subdirectory(src)
include(cmake/CobuildInstall.cmake)

if(COBUILD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(COBUILD_FUZZ AND NOT COBUILD_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(COBUILD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
