# Snapshots in HDF5 (Debian's serial library, C API) and the formats exported from them: what
# the run writes and the export command converts. Apart from sphlab_sim so that only the
# program and its tests link HDF5.
add_library(sphlab_io STATIC
  hdf5.cpp
  snapshot.cpp
  snapshot_series.cpp
  export.cpp
  checkpoint.cpp
)
target_include_directories(sphlab_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_io PUBLIC sphlab_sim hdf5::hdf5 fmt::fmt)
target_compile_definitions(sphlab_io PRIVATE SPHLAB_VERSION="${PROJECT_VERSION}")

# Frame data ("small dumps"): every frame's FrameView as the movie got it, so that `sphlab
# render` can film a run again and a resumed run can re-draw its first frames. Its own library
# because it speaks render/'s FrameView, which the snapshots (sim/ only) must not see.
add_library(sphlab_frame_data STATIC
  frame_data.cpp
  frame_data_series.cpp
)
target_include_directories(sphlab_frame_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_frame_data PUBLIC sphlab_io sphlab_render_core fmt::fmt)
target_compile_definitions(sphlab_frame_data PRIVATE SPHLAB_VERSION="${PROJECT_VERSION}")
