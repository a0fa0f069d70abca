file(GLOB cobuild_coord_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cobuild_coord STATIC ${cobuild_coord_sources})
add_library(cobuild::coord ALIAS cobuild_coord)
target_include_directories(cobuild_coord PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# coord is pure: STL and Eigen only.
target_link_libraries(cobuild_coord PUBLIC Eigen3::Eigen)
cobuild_target_settings(cobuild_coord)
