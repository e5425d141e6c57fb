# The sphlab program: the command line on top of the sim, render and validate libraries.
add_executable(sphlab
  main.cpp
  run_command.cpp
  bench_command.cpp
  bench_gravity.cpp
  bench_timesteps.cpp
  progress_display.cpp
  frame_view.cpp
  validate_command.cpp
)
target_link_libraries(sphlab PRIVATE sphlab_sim sphlab_render sphlab_validation CLI11::CLI11 fmt::fmt)
target_compile_definitions(sphlab PRIVATE SPHLAB_VERSION="${PROJECT_VERSION}"
                                   SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(sphlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
