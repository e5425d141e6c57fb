# Snapshots: the HDF5 layout read back, the cadence, the exports (unit); and the field's own
# tools reading them, h5py, yt and SPLASH, after a short run of the program (validation).
sphlab_test(test_io LABEL unit
  SOURCES test_snapshot.cpp test_checkpoint.cpp
  LIBS sphlab_io)
target_compile_definitions(test_io PRIVATE SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

sphlab_test(test_io_clients LABEL validation
  SOURCES test_snapshot_clients.cpp
  LIBS sphlab_io)
target_compile_definitions(test_io_clients PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_io_clients sphlab)

# Checkpoint and restart through the program: kill -9 and resume, SIGINT and SIGTERM, refusals.
sphlab_test(test_restart LABEL validation
  SOURCES test_restart.cpp
  LIBS sphlab_io sphlab_media_readers)
target_compile_definitions(test_restart PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_restart sphlab)

# Frame data: read back bit for bit, drawn again to the live frame's pixels, damage refused.
# It draws frames with Mesa, so it carries the render tests' sanitizer suppressions for Mesa.
sphlab_test(test_frame_data LABEL unit
  SOURCES test_frame_data.cpp ${PROJECT_BINARY_DIR}/tests/render/sanitizer_suppressions.cpp
  LIBS sphlab_frame_views sphlab_frame_data sphlab_render)
