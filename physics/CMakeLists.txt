file(GLOB cobuild_physics_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/kinematic/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/box2d/*.cpp)
add_library(cobuild_physics STATIC ${cobuild_physics_sources})
add_library(cobuild::physics ALIAS cobuild_physics)
set_target_properties(cobuild_physics PROPERTIES EXPORT_NAME physics)
target_include_directories(cobuild_physics
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Box2D stays an implementation detail: no public header of physics includes it.
target_link_libraries(cobuild_physics PUBLIC cobuild::coord PRIVATE box2d::box2d)
cobuild_target_settings(cobuild_physics)
