# What sim/, render/ and validate/ share (common/): files written under a temporary name.
sphlab_test(test_common LABEL unit
  SOURCES test_partial_file.cpp test_text.cpp
  LIBS sphlab_common)
