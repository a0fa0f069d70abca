file(GLOB cobuild_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cobuild_sim_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The version is described anew at every build (cmake/cobuild_version.cmake); version.cpp only
# changes, and only recompiles, when the description does.
set(cobuild_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(cobuild_version_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in -DOUTPUT=${cobuild_version_cpp}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/cobuild_version.cmake
  BYPRODUCTS ${cobuild_version_cpp}
  COMMENT "cobuild version"
  VERBATIM)
add_library(cobuild_version STATIC ${cobuild_version_cpp})
add_library(cobuild::version ALIAS cobuild_version)
add_dependencies(cobuild_version cobuild_version_describe)
target_include_directories(cobuild_version PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
cobuild_target_settings(cobuild_version)

add_library(cobuild_sim STATIC ${cobuild_sim_sources})
add_library(cobuild::sim ALIAS cobuild_sim)
target_include_directories(cobuild_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cobuild_sim PUBLIC cobuild::coord cobuild::physics cobuild::render
                                         cobuild::version
                                  PRIVATE tomlplusplus::tomlplusplus)
cobuild_target_settings(cobuild_sim)

add_executable(cobuild main.cpp)
target_link_libraries(cobuild PRIVATE cobuild::sim)
cobuild_target_settings(cobuild)
