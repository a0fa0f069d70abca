# Configured (not built) by tests/package/consumer.cmake against the installed cobuild: every
# component and its own dependencies resolve, and a program can link them all.
cmake_minimum_required(VERSION 3.25)
project(cobuild_all_components LANGUAGES CXX)
find_package(cobuild 0.1 REQUIRED COMPONENTS coord physics render sim recording)
foreach(component coord physics render sim recording)
  if(NOT TARGET cobuild::${component} OR NOT cobuild_${component}_FOUND)
    message(FATAL_ERROR "cobuild::${component} is missing after find_package")
  endif()
endforeach()
add_executable(all_components ${CMAKE_CURRENT_SOURCE_DIR}/../consumer/two_agent_auction.cpp)
target_link_libraries(all_components PRIVATE cobuild::coord cobuild::physics cobuild::render
                                             cobuild::sim cobuild::recording)
