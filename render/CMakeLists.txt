# render draws with OpenCV's core and imgproc only; PNGs go through libpng and videos through
# FFmpeg's libraries, so nothing pulls OpenCV's imgcodecs (GDAL, Poppler, HDF5) or videoio
# (GStreamer). Only the recorder module (src/) links render: the cobuild binary does not.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(COBUILD_LIBAV REQUIRED IMPORTED_TARGET
                  libavcodec libavformat libavutil)
find_package(Threads REQUIRED)  # the background encoder thread

file(GLOB cobuild_render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cobuild_render STATIC ${cobuild_render_sources})
add_library(cobuild::render ALIAS cobuild_render)
set_target_properties(cobuild_render PROPERTIES EXPORT_NAME render)
# render reads plain data from coord and physics headers; it does not link the physics backends.
target_include_directories(cobuild_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../physics/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cobuild_render PUBLIC cobuild::coord opencv_core opencv_imgproc)
# FFmpeg's and libpng's headers stay inside the render module. Imported targets' include dirs
# are SYSTEM includes.
target_link_libraries(cobuild_render PRIVATE PkgConfig::COBUILD_LIBAV PNG::PNG Threads::Threads)
cobuild_target_settings(cobuild_render)
