# Fuzz targets (see fuzz/README.md): one LLVMFuzzerTestOneInput per reader of outside input,
# each calling the library's own code. Every build links each target into a replay driver that
# the test suite runs on the seed corpus and deterministic mutations of it (label fuzz); with
# SPHLAB_FUZZ (clang) each is also a libFuzzer binary, sphlab_fuzz_TARGET, and the suite runs
# it for a few seconds as well.
set(fuzz_scene_reader_libs sphlab_sim)
set(fuzz_relax_cache_libs sphlab_sim)
set(fuzz_report_json_libs sphlab_report)
set(fuzz_snapshot_libs sphlab_io)
set(fuzz_checkpoint_libs sphlab_io)
set(fuzz_frame_data_libs sphlab_frame_data)
set(fuzz_targets scene_reader relax_cache report_json snapshot checkpoint frame_data)

# The seeds: the committed ones (fuzz/corpus/), the shipped scenes, gathered here so that a new
# scene is a seed at once, and the binary ones written by the program's own writers at build
# time (make_seeds.cpp), so that none is kept in git and each follows its format.
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
file(GLOB shipped_scenes CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.toml)
foreach(scene IN LISTS shipped_scenes)
  get_filename_component(name ${scene} NAME)
  configure_file(${scene} ${seeds}/scene_reader/${name} COPYONLY)
endforeach()
add_executable(sphlab_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(sphlab_fuzz_make_seeds PRIVATE sphlab_io sphlab_frame_data sphlab_report)
set(generated_seeds ${seeds}/relax_cache/entry.bin ${seeds}/report_json/report.json
                    ${seeds}/snapshot/snapshot.hdf5 ${seeds}/checkpoint/payload.bin
                    ${seeds}/frame_data/frame_00000.hdf5)
add_custom_command(OUTPUT ${generated_seeds}
  COMMAND sphlab_fuzz_make_seeds ${seeds}
  DEPENDS sphlab_fuzz_make_seeds
  COMMENT "Writing the fuzz seeds that the program's writers make")
add_custom_target(sphlab_fuzz_seeds ALL DEPENDS ${generated_seeds})

# Mutations per seed in the suite's replay: 6.5 s for the four targets in a Release build here
# (2 busy cores), well inside the 60 s the smoke run may take; the TIMEOUT leaves room for
# sanitizer builds through SPHLAB_TEST_TIMEOUT_SCALE.
set(SPHLAB_FUZZ_REPLAY_MUTATIONS 1000 CACHE STRING "Mutations per seed in the fuzz replay tests")
set(SPHLAB_FUZZ_SMOKE_SECONDS 8 CACHE STRING "Seconds each libFuzzer target runs in the suite")
math(EXPR replay_timeout "60 * ${SPHLAB_TEST_TIMEOUT_SCALE}")

add_custom_target(fuzz)
foreach(target IN LISTS fuzz_targets)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(target_seeds ${corpus} ${seeds}/${target})
  list(FILTER target_seeds EXCLUDE REGEX "/corpus/(relax_cache|checkpoint)$")
  file(MAKE_DIRECTORY ${seeds}/${target})

  add_executable(sphlab_fuzz_replay_${target} ${target}.cpp replay_main.cpp sanitizer_options.cpp)
  target_link_libraries(sphlab_fuzz_replay_${target} PRIVATE ${fuzz_${target}_libs})
  add_dependencies(sphlab_fuzz_replay_${target} sphlab_fuzz_seeds)
  add_test(NAME fuzz.replay.${target}
           COMMAND sphlab_fuzz_replay_${target} --mutations ${SPHLAB_FUZZ_REPLAY_MUTATIONS}
                   ${target_seeds}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz.replay.${target} PROPERTIES LABELS fuzz TIMEOUT ${replay_timeout})

  if(SPHLAB_FUZZ)
    add_executable(sphlab_fuzz_${target} ${target}.cpp sanitizer_options.cpp)
    target_link_libraries(sphlab_fuzz_${target} PRIVATE ${fuzz_${target}_libs})
    target_link_options(sphlab_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(sphlab_fuzz_${target} sphlab_fuzz_seeds)
    add_dependencies(fuzz sphlab_fuzz_${target} sphlab_fuzz_replay_${target})
    # libFuzzer writes what it finds into its first folder (kept in the build tree) and only
    # reads the seed folders after it. -timeout: an input that takes 5 s is a hang.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${target})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz.libfuzzer.${target}
             COMMAND sphlab_fuzz_${target} -max_total_time=${SPHLAB_FUZZ_SMOKE_SECONDS}
                     -timeout=5 -print_final_stats=1 ${work} ${target_seeds}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    math(EXPR libfuzzer_timeout "${SPHLAB_FUZZ_SMOKE_SECONDS} + 60")
    set_tests_properties(fuzz.libfuzzer.${target} PROPERTIES LABELS fuzz
                         TIMEOUT ${libfuzzer_timeout})
  endif()
endforeach()
