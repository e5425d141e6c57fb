# What the render thread is given of a simulation, as a library of its own so that tests can
# check it without running the program.
add_library(sphlab_frame_views STATIC frame_view.cpp)
target_link_libraries(sphlab_frame_views PUBLIC sphlab_sim sphlab_render)

# What a run checks and holds before it starts (thread and memory limits, its locked output
# folder), as a library of its own so that tests can exercise it without running the program.
add_library(sphlab_run_support STATIC run_folder.cpp run_limits.cpp)
target_link_libraries(sphlab_run_support PUBLIC sphlab_common PRIVATE fmt::fmt OpenMP::OpenMP_CXX)

# The sphlab program: the command line on top of the sim, render and validate libraries.
add_executable(sphlab
  main.cpp
  run_command.cpp
  resume.cpp
  stop_signals.cpp
  bench_command.cpp
  bench_gravity.cpp
  bench_step.cpp
  bench_timesteps.cpp
  progress_display.cpp
  validate_command.cpp
  export_command.cpp
)
target_link_libraries(sphlab PRIVATE sphlab_sim sphlab_io sphlab_render sphlab_validation CLI11::CLI11
                      fmt::fmt)
target_compile_definitions(sphlab PRIVATE SPHLAB_VERSION="${PROJECT_VERSION}"
                                   SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sphlab PRIVATE sphlab_frame_views sphlab_run_support)
set_target_properties(sphlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
