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
# H.264 MP4s are written with FFmpeg's libraries directly (libx264 with a fast preset); the
# headers stay inside the render module. Imported targets' include dirs are SYSTEM includes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(Threads REQUIRED)  # the background encoder thread
target_link_libraries(cobuild_render PRIVATE PkgConfig::LIBAV Threads::Threads)
cobuild_target_settings(cobuild_render)
