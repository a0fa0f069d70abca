# The box2d robots' controllers: they see their own robot's percept and memory only, and build
# without Box2D (the ControlLayer test checks that nothing under box2d/control includes it).
file(GLOB cobuild_box2d_control_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/box2d/control/*.cpp)
add_library(cobuild_box2d_control OBJECT ${cobuild_box2d_control_sources})
target_include_directories(cobuild_box2d_control
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cobuild_box2d_control PRIVATE cobuild::coord)
cobuild_target_settings(cobuild_box2d_control)

file(GLOB cobuild_physics_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/kinematic/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/box2d/*.cpp)
add_library(cobuild_physics STATIC ${cobuild_physics_sources}
                                   $<TARGET_OBJECTS:cobuild_box2d_control>)
add_library(cobuild::physics ALIAS cobuild_physics)
set_target_properties(cobuild_physics PROPERTIES EXPORT_NAME physics)
target_include_directories(cobuild_physics
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Box2D stays an implementation detail: no public header of physics includes it.
target_link_libraries(cobuild_physics PUBLIC cobuild::coord PRIVATE box2d::box2d)
cobuild_target_settings(cobuild_physics)
