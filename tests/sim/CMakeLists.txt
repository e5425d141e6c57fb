# Simulation tests: physics properties with reasoned tolerances, and the scene checks.
sphlab_test(test_sim_unit LABEL unit
  SOURCES
    test_kernels.cpp
    test_eos.cpp
    test_neighbours.cpp
    test_smoothing.cpp
    test_accretion.cpp
    test_time_bins.cpp
    test_leapfrog.cpp
    test_driver.cpp
    test_relax_key.cpp
    test_sink_formation.cpp
    test_relax.cpp
    test_physical_limits.cpp
    test_gravity.cpp
    test_nature.cpp
    test_simd.cpp
    test_hydro_lanes.cpp
    test_dissipation.cpp
    test_periodic.cpp
    test_initial_conditions.cpp
    test_regions.cpp
    test_scene.cpp
    test_particles.cpp
    test_reconstruction.cpp
  LIBS sphlab_sim GSL::gsl)
target_compile_definitions(test_sim_unit PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_sim_unit sphlab)

sphlab_test(test_sim_validation LABEL validation
  SOURCES
    test_conservation.cpp
    test_kepler.cpp
    test_scene_gravity.cpp
    test_determinism.cpp
  LIBS sphlab_sim)
target_compile_definitions(test_sim_validation PRIVATE
  SPHLAB_BINARY="$<TARGET_FILE:sphlab>" SPHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_sim_validation sphlab)

# What the program hands the renderer of a simulation (sim/app/frame_view).
sphlab_test(test_frame_view LABEL unit
  SOURCES test_frame_view.cpp
  LIBS sphlab_frame_views)

# The gravity, neighbour, hydro-lane, periodic-box and reconstruction tests once more, against the portable lanes (sim/CMakeLists.txt),
# named portable/<test> so that ctest and its reports tell them from test_sim_unit's.
if(TARGET sphlab_lanes_portable)
  add_executable(test_sim_portable test_gravity.cpp test_neighbours.cpp test_hydro_lanes.cpp
                 test_periodic.cpp test_reconstruction.cpp)
  target_link_libraries(test_sim_portable PRIVATE sphlab_lanes_portable GTest::gtest_main)
  gtest_discover_tests(test_sim_portable TEST_PREFIX portable/
    PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()
