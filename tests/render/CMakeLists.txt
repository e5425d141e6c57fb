# Render tests (render/ library). Readers in media_readers.* decode what render/ writes with
# libpng and libav directly, independent of the code under test.

# Mesa is not built with sanitizers; tsan.supp and lsan.supp silence reports inside it only, and
# are compiled into the test binary so ctest and direct runs both use them.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp SPHLAB_TSAN_SUPPRESSIONS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp SPHLAB_LSAN_SUPPRESSIONS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS tsan.supp lsan.supp)
configure_file(sanitizer_suppressions.cpp.in sanitizer_suppressions.cpp @ONLY)

# The readers, as a library: the restart and re-render tests decode movies with them too.
add_library(sphlab_media_readers STATIC media_readers.cpp)
target_include_directories(sphlab_media_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_media_readers PUBLIC sphlab_render PkgConfig::LIBAV PNG::PNG)

sphlab_test(test_render LABEL unit
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/sanitizer_suppressions.cpp
    test_bench.cpp
    test_camera_path.cpp
    test_colour_map.cpp
    test_column_density.cpp
    test_movie_pipeline.cpp
    test_overlay.cpp
    test_particle_renderer.cpp
    test_png_writer.cpp
    test_splat_builder.cpp
    test_trails.cpp
    test_video_encoder.cpp
  LIBS sphlab_media_readers)

# Not a test: the renderer's frame rate by mode, size and particle count (see its header).
add_executable(sphlab_render_bench render_bench_main.cpp)
target_link_libraries(sphlab_render_bench PRIVATE sphlab_render)
