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
