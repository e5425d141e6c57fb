# What sim/, render/ and validate/ all use and none of them owns: SI constants, writing files
# under a temporary name, a stopwatch, the Plummer sphere's sampler. Depends on nothing of the
# project's.
add_library(sphlab_common STATIC
  partial_file.cpp
  plummer.cpp
)
target_include_directories(sphlab_common PUBLIC ${PROJECT_SOURCE_DIR})
