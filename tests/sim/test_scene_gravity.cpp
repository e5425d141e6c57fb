// The Roche scene with the cell-cell method stays close to the same run with direct summation.
#include <gtest/gtest.h>

#include <filesystem>

#include "sim/run/simulation.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab {
namespace {

Particles run(const std::string& method) {
  const Scene scene = load_scene(std::filesystem::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml",
                                 {"resolution.particles=800", "bodies.moon.relax=false",
                                  "physics.gravity.method=" + method});
  InitialState state = build_initial_state(scene, [](const std::string&) {});
  Simulation sim(state.physics, std::move(state.gas), std::move(state.points));
  sim.initialise(true);
  while (sim.time() < 0.3 * 3600) sim.step(1e30);  // 0.3 h: a tenth of an orbit, ~60 steps
  Particles p = sim.gas();
  std::vector<std::uint32_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) by_id[p.id[i]] = static_cast<std::uint32_t>(i);
  p.permute(by_id);
  return p;
}

TEST(SceneGravity, FmmRunStaysCloseToDirectRun) {
  const Particles direct = run("direct");
  const Particles fmm = run("fmm");
  ASSERT_EQ(direct.size(), fmm.size());
  double sum = 0;
  for (std::size_t i = 0; i < direct.size(); ++i)
    sum += (fmm.position[i] - direct.position[i]).squaredNorm();
  const double rms = std::sqrt(sum / direct.size());
  // Force errors of ~1e-3 (theta = 0.34) displace particles by ~1e-3 of how far forces moved
  // them; the unrelaxed lattice moon settles and is stretched by several hundred km in 0.3 h,
  // and SPH's pressure waves spread the differences. Measured 0.67 km; the bound, 2 km, is
  // 1/870 of the moon's radius, while a wrong force law would be off by tens of km.
  EXPECT_LT(rms, 2e3) << "rms difference " << rms << " m";
}

}  // namespace
}  // namespace sphlab
