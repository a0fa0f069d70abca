include(GoogleTest)

# One GoogleTest executable per module: every *.cpp in tests/MODULE/.
function(cobuild_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    COBUILD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" COBUILD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  cobuild_aux_settings(test_${module})
  gtest_discover_tests(test_${module} DISCOVERY_MODE PRE_TEST
                       PROPERTIES ENVIRONMENT "COBUILD_BIN=$<TARGET_FILE:cobuild>")
endfunction()

cobuild_module_tests(coord cobuild::coord)
cobuild_module_tests(physics cobuild::physics)
# The box2d planners are tested on their own, through the backend's private headers.
target_include_directories(test_physics PRIVATE ${PROJECT_SOURCE_DIR}/physics)
target_link_libraries(test_physics PRIVATE box2d::box2d)
# The controllers build without Box2D: nothing under physics/box2d/control includes it.
add_test(NAME control_without_box2d
         COMMAND ${CMAKE_COMMAND} -DPHYSICS_DIR=${PROJECT_SOURCE_DIR}/physics
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/control_without_box2d.cmake)
cobuild_module_tests(sim cobuild::sim)
# The render tests decode what cobuild wrote with OpenCV's own readers.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
cobuild_module_tests(render cobuild::sim cobuild::render opencv_imgcodecs opencv_videoio)
# The BGR -> yuv420p conversion is tested through render's private header.
target_include_directories(test_render PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
# Recording goes through the recorder module, which the tests load from the build tree.
add_dependencies(test_render cobuild_recorder)
add_dependencies(test_sim cobuild_recorder)

add_subdirectory(fuzz)

# The installed package and coord's add_subdirectory, used from a project outside cobuild.
foreach(mode installed subdirectory)
  add_test(NAME package_consumer_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DCOBUILD_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DCOBUILD_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_${mode}
                   -DCXX=${CMAKE_CXX_COMPILER} -DGENERATOR=${CMAKE_GENERATOR}
                   -DWERROR=${COBUILD_WERROR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer.cmake)
endforeach()

# The Slurm round trip: a private single-node Slurm (Debian's slurmctld, slurmd, munge; installed
# when missing) runs a small sweep as a job array through bench/slurm_sweep.sh, and the merged
# shards must equal the same sweep run locally. Exit 77 (skipped): not root and Slurm missing.
add_test(NAME slurm_roundtrip
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_roundtrip.sh $<TARGET_FILE:cobuild>)
set_tests_properties(slurm_roundtrip PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
                                                RESOURCE_LOCK slurm)

# Randomized torture (docs/torture.md): a few thousand kinematic missions under random radio and
# fault models, zero safety violations (exit 3 otherwise); a few small box2d worlds, whose
# violations are reported and do not fail the test (issue 18). Fewer under the sanitizers.
if(COBUILD_SANITIZE)
  set(cobuild_torture_missions 400)
else()
  set(cobuild_torture_missions 3000)
endif()
add_test(NAME torture_kinematic
         COMMAND cobuild torture --missions ${cobuild_torture_missions} --seed 20 --jobs 2
                 --box2d-every 300 --shrink 2 --out ${CMAKE_CURRENT_BINARY_DIR}/torture_failures)
set_tests_properties(torture_kinematic PROPERTIES TIMEOUT 300 PROCESSORS 2)
