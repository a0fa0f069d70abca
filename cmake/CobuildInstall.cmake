# `cmake --install`: libraries, headers, the cobuild binary and its recorder module, a CMake
# package (find_package(cobuild COMPONENTS coord physics render sim recording)) and pkg-config
# files. Each component has its own exported targets file; the package config finds each
# requested component's dependencies (coord: Eigen only).
include(CMakePackageConfigHelpers)

set(COBUILD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cobuild)
set(cobuild_components coord physics render sim recording)

# sim's export carries the version library it links (cobuild --version's text).
set(cobuild_sim_extra_targets cobuild_version)
foreach(component IN LISTS cobuild_components)
  install(TARGETS cobuild_${component} ${cobuild_${component}_extra_targets}
          EXPORT cobuild-${component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT cobuild-${component} NAMESPACE cobuild::
          FILE cobuild-${component}-targets.cmake DESTINATION ${COBUILD_INSTALL_CMAKEDIR})
endforeach()

install(DIRECTORY coord/include/ physics/include/ render/include/ src/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS cobuild RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cobuild_recorder LIBRARY DESTINATION ${cobuild_recorder_install_dir})

configure_package_config_file(cmake/cobuild-config.cmake.in
  ${PROJECT_BINARY_DIR}/cobuild-config.cmake INSTALL_DESTINATION ${COBUILD_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cobuild-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cobuild-config.cmake
              ${PROJECT_BINARY_DIR}/cobuild-config-version.cmake
        DESTINATION ${COBUILD_INSTALL_CMAKEDIR})

# pkg-config: cobuild-coord.pc (coord and Eigen), relocatable through ${pcfiledir}.
set(COBUILD_INSTALL_PKGCONFIGDIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH COBUILD_PC_PREFIX_FROM_PCDIR
     ${CMAKE_INSTALL_PREFIX}/${COBUILD_INSTALL_PKGCONFIGDIR} ${CMAKE_INSTALL_PREFIX})
# An ASan build's library needs the sanitizer runtimes at link time.
set(COBUILD_PC_EXTRA_LIBS "")
if(COBUILD_SANITIZE)
  set(COBUILD_PC_EXTRA_LIBS " -fsanitize=address,undefined")
endif()
configure_file(cmake/cobuild-coord.pc.in ${PROJECT_BINARY_DIR}/cobuild-coord.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cobuild-coord.pc DESTINATION ${COBUILD_INSTALL_PKGCONFIGDIR})
