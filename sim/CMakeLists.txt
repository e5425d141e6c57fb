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
  analytic/riemann.cpp
  analytic/sedov.cpp
  analytic/noh.cpp
  analytic/gresho.cpp
  analytic/lagrangian_1d.cpp
  analytic/shear_layer.cpp
)
target_include_directories(sphlab_analytic PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_analytic PUBLIC sphlab_common GSL::gsl)

# The octree, the neighbour search and self-gravity: the code whose vector kernels go through
# sim/core/simd.hpp's lanes (and the tree they walk).
set(lane_sources
  tree/octree.cpp
  tree/neighbours.cpp
  gravity/direct.cpp
  gravity/multipoles.cpp
  gravity/barnes_hut.cpp
  gravity/fmm.cpp
  gravity/gravity.cpp
)

# The simulation library: particles, kernels, EOS, octree and neighbours, gravity, hydro forces,
# smoothing lengths, time steps, integrators, initial conditions, scenes and the run loop.
add_library(sphlab_sim STATIC
  core/particles.cpp
  eos/eos.cpp
  ${lane_sources}
  gravity/point_masses.cpp
  timestep/global_step.cpp
  timestep/individual_step.cpp
  timestep/time_bins.cpp
  integrators/beeman.cpp
  integrators/leapfrog.cpp
  ic/sphere.cpp
  ic/region.cpp
  ic/blast.cpp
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

# The same code with the portable lanes (SPHLAB_SIMD_PORTABLE), for test_sim_portable: -march=native
# builds compile only the AVX-512 lanes into sphlab_sim, so without this copy the code that
# other machines run would never be tested here. With it, what the tests build their particle
# sets from; nothing of sphlab_sim is linked beside it (its inline functions would differ).
if(SPHLAB_PORTABLE_TESTS AND NOT SPHLAB_SIMD_PORTABLE)
  add_library(sphlab_lanes_portable STATIC ${lane_sources} core/particles.cpp ic/distributions.cpp)
  target_compile_definitions(sphlab_lanes_portable PUBLIC SPHLAB_SIMD_PORTABLE)
  target_include_directories(sphlab_lanes_portable PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(sphlab_lanes_portable PUBLIC sphlab_common Eigen3::Eigen OpenMP::OpenMP_CXX)
endif()
