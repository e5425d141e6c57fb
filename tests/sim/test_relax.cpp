// Relaxation (sim/ic/relax.hpp) is bounded and says why a body did not settle; a scene whose
// body does not settle is an unstable set-up (sim/scene/build.hpp).
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/ic/relax.hpp"
#include "sim/ic/sphere.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab {
namespace {

const std::filesystem::path roche = std::filesystem::path(SPHLAB_SOURCE_DIR) / "scenes/roche.toml";

// The Roche moon at 300 particles, asked for an equilibrium no damped body reaches
// (E_kin/|E_pot| < 1e-30) within 4 dynamical times.
Scene unsettled_moon() {
  return load_scene(roche, {"resolution.particles=300", "cache_relaxed_bodies=false",
                            "bodies.moon.relax_kinetic_ratio=1e-30",
                            "bodies.moon.relax_max_dynamical_times=4"});
}

TEST(Relaxation, StopsAtItsBoundAndSaysWhy) {
  const Scene scene = unsettled_moon();
  std::vector<std::string> lines;
  try {
    build_initial_state(scene, [&](const std::string& line) { lines.push_back(line); });
    FAIL() << "a body that cannot settle was accepted";
  } catch (const UnstableSetup& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("moon"), std::string::npos) << what;
    EXPECT_NE(what.find("did not settle"), std::string::npos) << what;
    EXPECT_NE(what.find("4 dynamical times"), std::string::npos) << what;  // the bound reached
  }
}

TEST(Relaxation, ReportsProgressAndItsTimeStaysWithinTheBound) {
  Scene scene = unsettled_moon();
  const BodySpec& moon = scene.bodies.back();
  ic::SphereSpec sphere;
  sphere.particles = 300;
  sphere.mass = moon.mass;
  sphere.radius = moon.radius;
  sphere.polytrope_index = moon.polytrope_profile;
  Particles body = ic::lattice_sphere(sphere);
  PhysicsConfig physics = scene.physics;
  physics.gravity.softening = 0.1 * moon.radius;  // what the scene's builder would resolve
  long calls = 0;
  const ic::RelaxReport report =
      ic::relax_body(body, physics, moon.radius, moon.relax_settings,
                     [&](const ic::RelaxReport& r) {
                       ++calls;
                       EXPECT_EQ(r.steps, calls);  // once a step, in order
                     });
  EXPECT_FALSE(report.converged);
  EXPECT_EQ(calls, report.steps);
  // The first step to reach the bound ends it: past it by at most that step.
  EXPECT_GE(report.time, 4 * report.dynamical_time);
  EXPECT_LT(report.time, 4.5 * report.dynamical_time);
  EXPECT_FALSE(report.failure.empty());
}

TEST(Relaxation, ACollapsingTimeStepEndsItWithTheDiagnosis) {
  // At Courant number 1 the damped proto-Earth's steps collapse (this once spun for minutes).
  const Scene scene = load_scene(std::filesystem::path(SPHLAB_SOURCE_DIR) / "scenes/giant_impact.toml",
                                 {"resolution.particles=1500", "cache_relaxed_bodies=false",
                                  "integrator.courant=1"});
  try {
    build_initial_state(scene, [](const std::string&) {});
    FAIL() << "a relaxation whose step collapsed was accepted";
  } catch (const UnstableSetup& error) {
    EXPECT_NE(std::string(error.what()).find("time step collapsed"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace sphlab
