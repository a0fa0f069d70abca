# Google Benchmark programs: bench/*_bench.cpp, one executable each.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cobuild::sim benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE COBUILD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cobuild_aux_settings(${name})
endforeach()
