# The render library: OSMesa drawing, PNG and MP4 output. Independent of sim/: it sees only
# the FrameView snapshots declared in frame.hpp.
add_library(sphlab_render STATIC
  allocator_tuning.cpp
  bench.cpp
  camera_path.cpp
  camera_projection.cpp
  colour_map.cpp
  gl_program.cpp
  movie_pipeline.cpp
  osmesa_context.cpp
  overlay.cpp
  particle_colours.cpp
  particle_renderer.cpp
  png_writer.cpp
  presets.cpp
  splat_builder.cpp
  splat_renderer.cpp
  text_renderer.cpp
  trails.cpp
  video_encoder.cpp
)
target_include_directories(sphlab_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_render
  PUBLIC sphlab_common Threads::Threads
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV PNG::PNG Freetype::Freetype)
