# The simulation library: particles, kernels, EOS, octree and neighbours, gravity, hydro forces,
# smoothing lengths, time steps, integrators, initial conditions, scenes and the run loop.
add_library(sphlab_sim STATIC
  core/particles.cpp
  eos/eos.cpp
  tree/octree.cpp
  tree/neighbours.cpp
  gravity/direct.cpp
  gravity/multipoles.cpp
  gravity/barnes_hut.cpp
  gravity/fmm.cpp
  gravity/gravity.cpp
  gravity/point_masses.cpp
  timestep/global_step.cpp
  timestep/individual_step.cpp
  timestep/time_bins.cpp
  integrators/beeman.cpp
  integrators/leapfrog.cpp
  ic/sphere.cpp
  ic/relax.cpp
  ic/distributions.cpp
  ic/collision.cpp
  ic/cloud.cpp
  ic/relax_cache.cpp
  sinks/accretion.cpp
  sinks/formation.cpp
  run/simulation.cpp
  run/diagnostics_csv.cpp
  run/partial_text_file.cpp
  run/step_log.cpp
  run/runner.cpp
  scene/units.cpp
  scene/toml_reader.cpp
  scene/scene.cpp
  scene/build.cpp
)
target_include_directories(sphlab_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_sim PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX sphlab_analytic
  tomlplusplus::tomlplusplus fmt::fmt)
