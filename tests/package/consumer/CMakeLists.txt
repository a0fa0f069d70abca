# A project outside cobuild that uses coord the two ways a user can: find_package against an
# installed cobuild (default), or add_subdirectory of a cobuild source tree's coord/
# (-DCOBUILD_COORD_SOURCE=path/to/cobuild/coord). tests/package/consumer.cmake drives it.
cmake_minimum_required(VERSION 3.25)
project(cobuild_consumer LANGUAGES CXX)

set(COBUILD_COORD_SOURCE "" CACHE PATH "cobuild's coord/ to add_subdirectory instead of find_package")
option(CONSUMER_WERROR "Warnings are errors" OFF)

if(COBUILD_COORD_SOURCE)
  add_subdirectory(${COBUILD_COORD_SOURCE} cobuild-coord)
else()
  find_package(cobuild 0.1 REQUIRED COMPONENTS coord)
endif()

add_executable(two_agent_auction two_agent_auction.cpp)
target_link_libraries(two_agent_auction PRIVATE cobuild::coord)
target_compile_options(two_agent_auction PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 $<$<BOOL:${CONSUMER_WERROR}>:-Werror>)
