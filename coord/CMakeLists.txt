# coord is pure: STL and Eigen only. It also builds on its own inside another project,
# add_subdirectory(path/to/cobuild/coord), needing nothing but Eigen.
if(NOT COMMAND cobuild_target_settings)
  include(${CMAKE_CURRENT_LIST_DIR}/../cmake/CobuildTargets.cmake)
endif()
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
include(GNUInstallDirs)

file(GLOB cobuild_coord_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cobuild_coord STATIC ${cobuild_coord_sources})
add_library(cobuild::coord ALIAS cobuild_coord)
set_target_properties(cobuild_coord PROPERTIES EXPORT_NAME coord)
target_include_directories(cobuild_coord
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cobuild_coord PUBLIC Eigen3::Eigen)
cobuild_target_settings(cobuild_coord)
