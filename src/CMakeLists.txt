file(GLOB cobuild_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cobuild_sim_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/recording.cpp ${CMAKE_CURRENT_SOURCE_DIR}/recorder_module.cpp)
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
set_target_properties(cobuild_version PROPERTIES EXPORT_NAME version)
target_include_directories(cobuild_version
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
cobuild_target_settings(cobuild_version)

add_library(cobuild_sim STATIC ${cobuild_sim_sources})
add_library(cobuild::sim ALIAS cobuild_sim)
set_target_properties(cobuild_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(cobuild_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cobuild_sim PUBLIC cobuild::coord cobuild::physics cobuild::version
                                  PRIVATE tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS})
cobuild_target_settings(cobuild_sim)
# `cobuild report` finds bench/plot_sweep.py in the source tree when it is not installed.
set_source_files_properties(cli_merge.cpp PROPERTIES
  COMPILE_DEFINITIONS "COBUILD_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# The recorder (video, PNG frames, timeline), linked in: cobuild::recording, for programs that
# record in-process (make_render_recorder).
add_library(cobuild_recording STATIC recording.cpp)
add_library(cobuild::recording ALIAS cobuild_recording)
set_target_properties(cobuild_recording PROPERTIES EXPORT_NAME recording)
target_link_libraries(cobuild_recording PUBLIC cobuild::sim cobuild::render)
cobuild_target_settings(cobuild_recording)

# ... and as a module that make_recorder() loads on demand, so the cobuild binary starts without
# OpenCV and FFmpeg (a few ms instead of ~190). Its own copies of the static libraries stay
# private to it (--exclude-libs): it exports only its two entry points.
add_library(cobuild_recorder MODULE recorder_module.cpp)
set_target_properties(cobuild_recorder PROPERTIES PREFIX "" OUTPUT_NAME cobuild_recorder
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(cobuild_recorder PRIVATE cobuild::recording)
target_link_options(cobuild_recorder PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
if(NOT COBUILD_SANITIZE)
  target_link_options(cobuild_recorder PRIVATE -Wl,--no-undefined)
endif()
cobuild_target_settings(cobuild_recorder)

# Where make_recorder() looks for the module: next to the running binary (the build tree), the
# installed layout relative to it, the configured install path, this build tree.
file(RELATIVE_PATH cobuild_recorder_from_bindir ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${cobuild_recorder_install_dir})
target_compile_definitions(cobuild_sim PRIVATE
  COBUILD_RECORDER_FILE="$<TARGET_FILE_NAME:cobuild_recorder>"
  COBUILD_RECORDER_FROM_BINDIR="${cobuild_recorder_from_bindir}"
  COBUILD_RECORDER_INSTALLED="${CMAKE_INSTALL_PREFIX}/${cobuild_recorder_install_dir}"
  COBUILD_RECORDER_BUILT="$<TARGET_FILE_DIR:cobuild_recorder>")

add_executable(cobuild main.cpp)
target_link_libraries(cobuild PRIVATE cobuild::sim)
add_dependencies(cobuild cobuild_recorder)  # records through it
cobuild_target_settings(cobuild)
