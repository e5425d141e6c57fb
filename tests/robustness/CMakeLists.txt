# The hostile-input list (label robustness): through the built program, every key of the scene
# schema with hostile values, damaged encodings, unusable output folders, damaged relax-cache
# entries and absurd resource requests. One test per key or fault (151 here), meant to take at
# most 2 min on two cores. The cache is shared by the label's tests so that each tiny body relaxes once.
sphlab_test(test_robustness LABEL robustness SOURCES test_robustness.cpp LIBS sphlab_sim)
target_compile_definitions(test_robustness PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPHLAB_ROBUSTNESS_CACHE="${CMAKE_CURRENT_BINARY_DIR}/relax-cache")
add_dependencies(test_robustness sphlab)
