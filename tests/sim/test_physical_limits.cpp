// Scenes asking for what the arithmetic or the physics cannot hold are refused up front
// (sim/scene/physical_limits.hpp), naming the key: each case once crashed or hung a run.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab {
namespace {

const std::filesystem::path scenes = std::filesystem::path(SPHLAB_SOURCE_DIR) / "scenes";

// The message of the SceneError that loading the Roche scene with `override` throws.
std::string refusal(const std::string& override) {
  try {
    load_scene(scenes / "roche.toml", {override});
  } catch (const SceneError& error) {
    return error.what();
  }
  return "(accepted)";
}

TEST(PhysicalLimits, AbsurdValuesAreRefusedNamingTheirKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"bodies.moon.radius=1e100", "bodies.moon.radius"},     // R^3 overflowed the lattice
      {"bodies.moon.radius=1e308", "bodies.moon.radius"},
      {"bodies.moon.mass=1e308", "bodies.moon.mass"},         // relaxation never ended
      {"physics.viscosity.alpha=1e308", "physics.viscosity.alpha"},
      {"time.end=1e308", "time.end"},                         // infinite after conversion
      {"bodies.moon.velocity=[1e9, 0, 0]", "bodies.moon.velocity"},
      {"bodies.moon.radius=1e7", "physics.sph.h_max"},        // no neighbours within h_max
      // 1e301 frames: the check itself cast the count to an integer, undefined beyond 2^64.
      {"output.interval=1e-300", "output.interval"},
      // Infinite once in metres or seconds, and each ran to exit 0 (tests/robustness).
      {"camera.target=[1e308, 0, 0]", "camera.target"},
      {"bodies.earth.softening=1e308", "bodies.earth.softening"},
      {"physics.sph.h_max=1e308", "physics.sph.h_max"},
      {"integrator.max_dt=1e308", "integrator.max_dt"},
      // Refused as time.end's "expected a number, got 9.6": its range began at infinity.
      {"time.start=1e308", "time.start"},
      // Its square overflowed to infinity and the relaxation stopped as unstable (exit 3).
      {"physics.gravity.softening=1e308", "physics.gravity.softening"},
      {"physics.gravity.softening=1e4", "physics.gravity.softening"},
  };
  for (const auto& [override, key] : cases) {
    const std::string message = refusal(override);
    EXPECT_NE(message.find(key), std::string::npos) << override << ": " << message;
    EXPECT_NE(message.find("roche.toml"), std::string::npos) << message;
  }
}

// The run's steps are estimated up front (the CFL step at the speed sqrt(G M / R)): the Moon's
// mass squeezed into 0.1 km needs ~1e9 steps over the scene's 9.6 h, beyond the default budget
// of 1e8. At 100 km it needs ~1e4, within the default and beyond a budget of 1e3.
TEST(PhysicalLimits, RunsEstimatedToNeedTooManyStepsAreRefused) {
  try {
    load_scene(scenes / "roche.toml", {"bodies.moon.radius=0.1"});
    ADD_FAILURE() << "a 0.5 km moon was accepted";
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find("bodies.moon.radius"), std::string::npos);
    EXPECT_NE(std::string(error.what()).find("steps"), std::string::npos);
  }
  EXPECT_NO_THROW(load_scene(scenes / "roche.toml", {"bodies.moon.radius=100"}));
  EXPECT_THROW(load_scene(scenes / "roche.toml", {"bodies.moon.radius=100", "integrator.max_steps=1e3"}),
               SceneError);
}

TEST(PhysicalLimits, EveryShippedSceneIsWithinThem) {
  for (const auto& entry : std::filesystem::directory_iterator(scenes)) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_scene(entry.path(), {})) << entry.path();
    // And at the largest resolution a user may run them at on one machine.
    EXPECT_NO_THROW(load_scene(entry.path(), {"resolution.particles=1000000"})) << entry.path();
  }
}

}  // namespace
}  // namespace sphlab
