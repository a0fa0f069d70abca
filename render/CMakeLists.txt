file(GLOB cobuild_render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cobuild_render STATIC ${cobuild_render_sources})
add_library(cobuild::render ALIAS cobuild_render)
target_include_directories(cobuild_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# render reads plain data from coord and physics headers; it does not link the physics backends.
target_include_directories(cobuild_render PUBLIC
  $<TARGET_PROPERTY:cobuild_physics,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(cobuild_render PUBLIC cobuild::coord ${OpenCV_LIBS})
target_include_directories(cobuild_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
cobuild_target_settings(cobuild_render)
