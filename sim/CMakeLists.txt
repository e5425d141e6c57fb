# Analytic references: a leaf library (GSL and common/ only) that the initial-condition builders,
# the unit tests and the validation cases share; nothing of the simulation's.
add_library(sphlab_analytic STATIC
  analytic/lane_emden.cpp
  analytic/jeans.cpp
  analytic/collapse.cpp
  analytic/roche.cpp
  analytic/kernel_integrals.cpp
  analytic/timescales.cpp
  analytic/gsl_support.cpp
)
target_include_directories(sphlab_analytic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_analytic PUBLIC sphlab_common GSL::gsl)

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
  ic/relax_key.cpp
  sinks/accretion.cpp
  sinks/formation.cpp
  run/simulation.cpp
  run/diagnostics_csv.cpp
  run/step_log.cpp
  run/diagnostics.cpp
  run/driver.cpp
  scene/units.cpp
  scene/toml_reader.cpp
  scene/scene.cpp
  scene/physical_limits.cpp
  scene/build.cpp
)
target_include_directories(sphlab_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_sim PUBLIC sphlab_common Eigen3::Eigen OpenMP::OpenMP_CXX sphlab_analytic
  tomlplusplus::tomlplusplus fmt::fmt)
