# Google Benchmark programs: bench/*_bench.cpp, one executable each.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cobuild::sim benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE COBUILD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cobuild_aux_settings(${name})
endforeach()
# render_bench draws and encodes in-process and decodes with OpenCV's reader.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
target_link_libraries(render_bench PRIVATE cobuild::render opencv_videoio)
# startup_bench spawns the cobuild binary (it links nothing of cobuild's itself).
target_compile_definitions(startup_bench PRIVATE COBUILD_BIN_DEFAULT="$<TARGET_FILE:cobuild>")
add_dependencies(startup_bench cobuild)
# box2d_floor_bench steps the backend's own Box2D world bare: it reaches into physics' internals.
target_include_directories(box2d_floor_bench PRIVATE ${PROJECT_SOURCE_DIR}/physics)
target_link_libraries(box2d_floor_bench PRIVATE box2d::box2d)
