# Fuzz targets: the scene loader, the command line's flags, the agent's inbox. With COBUILD_FUZZ
# (the fuzz preset, clang + libFuzzer) they are the programs fuzz_<target> that run.sh fuzz runs;
# in every other build the same code runs the committed corpus and the regression inputs under
# ctest (fuzz_replay_<target>), so a crash once found stays fixed in the gcc and ASan builds.
set(cobuild_fuzz_targets scene_loader cli_args agent_inbox)
foreach(name IN LISTS cobuild_fuzz_targets)
  if(COBUILD_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${name}_fuzz.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_replay_${name})
    add_executable(${target} ${name}_fuzz.cpp replay_main.cpp)
    cobuild_aux_settings(${target})
    add_test(NAME fuzz_replay_${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  target_link_libraries(${target} PRIVATE cobuild::sim)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
endforeach()
