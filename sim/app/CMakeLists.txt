# What the render thread is given of a simulation, as a library of its own so that tests can
# check it without running the program.
add_library(sphlab_frame_views STATIC frame_view.cpp)
target_link_libraries(sphlab_frame_views PUBLIC sphlab_sim sphlab_render_core sphlab_frame_data)

# What a run checks and holds before it starts (thread and memory limits, its locked output
# folder), as a library of its own so that tests can exercise it without running the program.
add_library(sphlab_run_support STATIC run_folder.cpp run_limits.cpp)
target_link_libraries(sphlab_run_support PUBLIC sphlab_common PRIVATE fmt::fmt OpenMP::OpenMP_CXX)

# A sweep's plan (members, their names), manifest and report, and the outcomes measured on a
# member's folder: apart from the program so that tests check them directly.
find_package(nlohmann_json 3.10 REQUIRED)
add_library(sphlab_sweep STATIC sweep_plan.cpp sweep_manifest.cpp sweep_report.cpp
                                sweep_outcomes.cpp)
target_link_libraries(sphlab_sweep PUBLIC sphlab_common nlohmann_json::nlohmann_json
                      PRIVATE sphlab_io sphlab_analysis fmt::fmt)
target_compile_definitions(sphlab_sweep PRIVATE SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The sphlab program: the command line on top of the sim, render and validate libraries.
add_executable(sphlab
  main.cpp
  run_command.cpp
  resume.cpp
  stop_signals.cpp
  wait_policy.cpp
  bench_command.cpp
  bench_gravity.cpp
  bench_step.cpp
  bench_timesteps.cpp
  progress_display.cpp
  validate_command.cpp
  export_command.cpp
  render_command.cpp
  sweep_command.cpp
  sweep_montage.cpp
)
# The renderer and encoder are not linked: render/media.hpp loads them from the plugin
# sphlab_media when a command first draws, so the plugin is built with the program.
target_link_libraries(sphlab PRIVATE sphlab_sim sphlab_io sphlab_render_core sphlab_validation
                      CLI11::CLI11 fmt::fmt)
add_dependencies(sphlab sphlab_media)
target_compile_definitions(sphlab PRIVATE SPHLAB_VERSION="${PROJECT_VERSION}"
                                   SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sphlab PRIVATE sphlab_frame_views sphlab_run_support sphlab_sweep)
set_target_properties(sphlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Mesa is not built with the sanitizers: the program, which the tests run under them too, carries
# the test binaries' suppressions for it (tests/render/*.supp).
if(SPHLAB_SANITIZE)
  file(READ ${PROJECT_SOURCE_DIR}/tests/render/tsan.supp SPHLAB_TSAN_SUPPRESSIONS)
  file(READ ${PROJECT_SOURCE_DIR}/tests/render/lsan.supp SPHLAB_LSAN_SUPPRESSIONS)
  configure_file(${PROJECT_SOURCE_DIR}/tests/render/sanitizer_suppressions.cpp.in
                 sanitizer_suppressions.cpp @ONLY)
  target_sources(sphlab PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/sanitizer_suppressions.cpp)
endif()
