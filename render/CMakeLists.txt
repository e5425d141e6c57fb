# The render library: OSMesa drawing, PNG and MP4 output. Independent of sim/: it sees only
# the FrameView snapshots declared in frame.hpp.
#
# In three parts. sphlab_render_core is what needs no graphics or video library (cameras,
# colours, presets, trails, the splat preparation) and the loader of the plugin (media.hpp);
# sphlab_render adds the renderer and encoder themselves, for the tests and tools that link them;
# sphlab_media is the plugin the program loads them from when it first draws or encodes, so that
# a start of the program that does neither does not load OSMesa's and libav's ~140 libraries.
set(sphlab_render_core_sources
  allocator_tuning.cpp
  camera_path.cpp
  camera_projection.cpp
  colour_map.cpp
  particle_colours.cpp
  presets.cpp
  splat_builder.cpp
  trails.cpp
)
set(sphlab_render_media_sources
  bench.cpp
  gl_program.cpp
  movie_pipeline.cpp
  osmesa_context.cpp
  overlay.cpp
  particle_renderer.cpp
  png_writer.cpp
  splat_renderer.cpp
  text_renderer.cpp
  video_encoder.cpp
)

add_library(sphlab_render_core STATIC ${sphlab_render_core_sources} media.cpp)
target_include_directories(sphlab_render_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_render_core PUBLIC sphlab_common Threads::Threads PRIVATE ${CMAKE_DL_LIBS})

add_library(sphlab_render STATIC ${sphlab_render_media_sources})
target_include_directories(sphlab_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_render
  PUBLIC sphlab_render_core sphlab_common Threads::Threads
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV PNG::PNG Freetype::Freetype)

# A shared object needs position-independent code, which the static libraries above are not
# built as; so the plugin compiles its own copies of render/'s and common/'s sources.
add_library(sphlab_media MODULE media_plugin.cpp ${sphlab_render_core_sources}
            ${sphlab_render_media_sources} ${PROJECT_SOURCE_DIR}/common/partial_file.cpp
            ${PROJECT_SOURCE_DIR}/common/plummer.cpp)
target_include_directories(sphlab_media PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_media
  PRIVATE PkgConfig::OSMESA PkgConfig::LIBAV PNG::PNG Freetype::Freetype Threads::Threads)
# Beside the program, where media.cpp looks for it; only its entry point is exported.
set_target_properties(sphlab_media PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Every symbol resolved when it is linked, not when it is loaded; a sanitizer's runtime is in
# the program, so there the plugin's references to it stay open.
if(NOT SPHLAB_SANITIZE AND NOT SPHLAB_FUZZ)
  target_link_options(sphlab_media PRIVATE -Wl,-z,defs)
endif()
