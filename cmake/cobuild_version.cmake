# Writes OUTPUT from TEMPLATE with COBUILD_VERSION_STRING: `git describe --tags --dirty` of
# SOURCE_DIR when it has a tag, else PROJECT_VERSION+g<commit>[-dirty], else PROJECT_VERSION
# (a source tree without git). Run at every build (see src/CMakeLists.txt); configure_file only
# rewrites OUTPUT when the text changes, so an unchanged version recompiles nothing.
#   cmake -DSOURCE_DIR=... -DTEMPLATE=... -DOUTPUT=... -DPROJECT_VERSION=... -P cobuild_version.cmake
set(version "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --tags --dirty
                  WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE described
                  RESULT_VARIABLE described_failed OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT described_failed AND described)
    string(REGEX REPLACE "^v" "" version "${described}")
  else()
    execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty
                    WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE commit
                    RESULT_VARIABLE commit_failed OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(NOT commit_failed AND commit)
      set(version "${PROJECT_VERSION}+g${commit}")
    endif()
  endif()
endif()
set(COBUILD_VERSION_STRING "${version}")
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
