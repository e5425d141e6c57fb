# Outcome measures of a state (bound mass, orbiting mass, escaping mass, sinks, central
# density): on plain arrays and the Roche limit of sim/analytic, so that sweeps and tests use it
# without the simulation or HDF5.
add_library(sphlab_analysis STATIC outcomes.cpp)
target_include_directories(sphlab_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sphlab_analysis PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE sphlab_analytic)
