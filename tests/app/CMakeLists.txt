# What `sphlab` checks before it runs anything: thread and memory limits, the output folder a run
# owns, and the command line's refusals, the last through the built program as a user meets them.
find_package(nlohmann_json 3.10 REQUIRED)  # to write reports for --compare
sphlab_test(test_app LABEL unit
  SOURCES
    test_run_folder.cpp
    test_run_limits.cpp
    test_command_line.cpp
    test_bench_step.cpp
  LIBS sphlab_run_support nlohmann_json::nlohmann_json)
target_compile_definitions(test_app PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app sphlab)

# `sphlab render` through the built program on a small run (a few seconds), its movies read back
# with the render tests' own libav and libpng readers.
sphlab_test(test_render_command LABEL unit
  SOURCES test_render_command.cpp
  LIBS sphlab_media_readers)
target_include_directories(test_render_command PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_render_command PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_render_command sphlab)

# A sweep's plan, manifest and table, without running anything.
sphlab_test(test_sweep LABEL unit
  SOURCES test_sweep.cpp
  LIBS sphlab_sweep)

# Sweeps through the program: refusals, --dry-run, interrupt and re-run, a failing member.
sphlab_test(test_sweep_program LABEL validation
  SOURCES test_sweep_program.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_sweep_program PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_sweep_program PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_sweep_program sphlab)
