# Snapshots: the HDF5 layout read back, the cadence, the exports (unit); and the field's own
# tools reading them, h5py, yt and SPLASH, after a short run of the program (validation).
sphlab_test(test_io LABEL unit
  SOURCES test_snapshot.cpp
  LIBS sphlab_io)
target_compile_definitions(test_io PRIVATE SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
