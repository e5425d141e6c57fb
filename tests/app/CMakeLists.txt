# What `sphlab` checks before it runs anything: thread and memory limits, the output folder a run
# owns, and the command line's refusals, the last through the built program as a user meets them.
find_package(nlohmann_json 3.10 REQUIRED)  # to write reports for --compare
sphlab_test(test_app LABEL unit
  SOURCES
    test_run_folder.cpp
    test_run_limits.cpp
    test_command_line.cpp
  LIBS sphlab_run_support nlohmann_json::nlohmann_json)
target_compile_definitions(test_app PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app sphlab)

# `sphlab render` through the built program on a small run (a few seconds), its movies read back
# with the render tests' own libav and libpng readers.
sphlab_test(test_render_command LABEL unit
  SOURCES test_render_command.cpp ${PROJECT_SOURCE_DIR}/tests/render/media_readers.cpp
  LIBS sphlab_render PkgConfig::LIBAV PNG::PNG)
target_include_directories(test_render_command PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_render_command PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_render_command sphlab)
