// Box initial conditions (sim/ic/region.hpp, [bodies.NAME] kind = "region"): lattices of
// equal-mass particles whose spacing sets the density, filling regions of a periodic box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "sim/ic/region.hpp"
#include "sim/run/simulation.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab {
namespace {

namespace fs = std::filesystem;
const fs::path sod_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "sod_shock_tube.toml";

// The smallest separation of any two points (brute force; the tests' sets are small).
double nearest_separation(const std::vector<Vec3>& x) {
  double best = INFINITY;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) best = std::min(best, (x[i] - x[j]).norm());
  return best;
}

ic::RegionSpec region(Vec3 lower, Vec3 upper, double density, ic::Lattice lattice) {
  ic::RegionSpec r;
  r.lower = lower;
  r.upper = upper;
  r.density = density;
  r.lattice = lattice;
  r.internal_energy = 2.5;
  r.velocity = ic::UniformVelocity{Vec3(0.5, -1, 0)};
  return r;
}

TEST(Region, CubicLatticeHasTheSpacingOfItsDensity) {
  // m = rho a^3: a = 1/16 at rho = 2 for m = 2 / 16^3; the region 1 x 0.5 x 0.25 holds
  // 16 x 8 x 4 cells exactly, each point half a spacing in from the faces.
  const double a = 1.0 / 16, rho = 2, m = rho * a * a * a;
  const ic::RegionSpec r = region(Vec3(-0.5, 0, 1), Vec3(0.5, 0.5, 1.25), rho, ic::Lattice::cubic);
  const ic::LatticeFit fit = ic::fit_lattice(r, m);
  EXPECT_EQ(fit.cells, (std::array<std::size_t, 3>{16, 8, 4}));
  EXPECT_EQ(fit.count(), 512u);
  const Particles p = ic::fill_region(r, m, 57);
  ASSERT_EQ(p.size(), 512u);
  EXPECT_NEAR(nearest_separation(p.position), a, 1e-14);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double cells_in = (p.position[i][k] - r.lower[k]) / a - 0.5;  // an integer
      ASSERT_NEAR(cells_in, std::round(cells_in), 1e-10);
      ASSERT_GT(p.position[i][k], r.lower[k]);
      ASSERT_LT(p.position[i][k], r.upper[k]);
    }
    ASSERT_EQ(p.mass[i], m);
    ASSERT_EQ(p.internal_energy[i], 2.5);
    ASSERT_EQ(p.velocity[i], Vec3(0.5, -1, 0));
    ASSERT_EQ(p.id[i], i);
  }
  // Its support radius holds 57 neighbours at the lattice's density: 4/3 pi h^3 rho = 57 m.
  EXPECT_NEAR(4.0 / 3.0 * M_PI * std::pow(p.smoothing_length[0], 3) * rho, 57 * m, 1e-12 * m);
}

TEST(Region, FccLatticeIsCloseOrdered) {
  // Four points per cubic cell of side b = (4 m / rho)^(1/3); nearest neighbours b / sqrt(2)
  // apart (12 of them), the close packing.
  const double b = 0.125, rho = 1, m = rho * b * b * b / 4;
  const ic::RegionSpec r = region(Vec3(0, 0, 0), Vec3(0.5, 0.5, 0.75), rho, ic::Lattice::fcc);
  const ic::LatticeFit fit = ic::fit_lattice(r, m);
  EXPECT_EQ(fit.cells, (std::array<std::size_t, 3>{4, 4, 6}));
  const Particles p = ic::fill_region(r, m, 57);
  ASSERT_EQ(p.size(), 4u * 4 * 4 * 6);
  EXPECT_NEAR(nearest_separation(p.position), b / std::sqrt(2.0), 1e-14);
  // An interior point has 12 nearest neighbours.
  const Vec3 centre(0.25, 0.25, 0.375);
  const auto inner = std::min_element(
      p.position.begin(), p.position.end(),
      [&](const Vec3& x, const Vec3& y) { return (x - centre).norm() < (y - centre).norm(); });
  const auto nearest = std::count_if(p.position.begin(), p.position.end(), [&](const Vec3& x) {
    const double d = (x - *inner).norm();
    return d > 0 && d < b / std::sqrt(2.0) * (1 + 1e-9);
  });
  EXPECT_EQ(nearest, 12);
  // The planes normal to each axis sit b/4 from the faces, so that the region's images across
  // periodic faces continue the lattice (b/2 between planes there as inside).
  for (int k = 0; k < 3; ++k) {
    double lowest = INFINITY, highest = -INFINITY;
    for (const Vec3& x : p.position) {
      lowest = std::min(lowest, x[k]);
      highest = std::max(highest, x[k]);
    }
    EXPECT_NEAR(lowest - r.lower[k], b / 4, 1e-14) << k;
    EXPECT_NEAR(r.upper[k] - highest, b / 4, 1e-14) << k;
  }
}

TEST(Region, TotalMassIsDensityTimesVolumeWithinTheLatticeRounding) {
  // Sides that no whole number of ideal cells fits: each axis is rounded to the nearest count
  // of cells (stretched by at most 1 / (2 cells)), so N m differs from rho V by at most the
  // product of those stretches.
  for (const ic::Lattice lattice : {ic::Lattice::cubic, ic::Lattice::fcc})
    for (const double m : {1e-4, 3.3e-5, 7.7e-6}) {
      const ic::RegionSpec r = region(Vec3(-0.3, 0.1, 0), Vec3(0.71, 0.43, 0.29), 1.7, lattice);
      const ic::LatticeFit fit = ic::fit_lattice(r, m);
      const double side = ic::ideal_cell_side(lattice, m, r.density);
      double bound = 1;
      for (int k = 0; k < 3; ++k) {
        const double ideal = (r.upper[k] - r.lower[k]) / side;
        EXPECT_LE(std::abs(static_cast<double>(fit.cells[k]) - ideal), 0.5) << k;
        bound *= 1 + 0.5 / static_cast<double>(fit.cells[k]);
      }
      const double volume = (r.upper - r.lower).prod();
      const Particles p = ic::fill_region(r, m, 57);
      double mass = 0;
      for (double mi : p.mass) mass += mi;
      EXPECT_EQ(p.size(), fit.count());
      EXPECT_NEAR(fit.realised_density(m), mass / volume, 1e-12 * mass / volume);
      EXPECT_LE(std::abs(mass / (r.density * volume) - 1), bound - 1)
          << "m = " << m << ", " << p.size() << " particles";
    }
}

TEST(Region, SodSceneHasEqualMassesAcrossItsDensityJump) {
  // The shipped tube: rho 1 and 0.125 with one particle mass, so the thin gas's fcc cell is
  // twice the dense gas's ((4 m / rho)^(1/3), ratio 8^(1/3)); its 12800 particles fill the
  // lattices exactly (40 x 8 x 8 cells and 2 x 20 x 4 x 4, four points each), so the densities
  // are exact too.
  const Scene scene = load_scene(sod_scene, {});
  ASSERT_EQ(scene.bodies.size(), 3u);
  EXPECT_EQ(scene.particles, 12800u);
  const double cell = 1.0 / 40;
  EXPECT_NEAR(scene.particle_mass, cell * cell * cell / 4, 1e-18);
  std::map<std::string, const BodySpec*> named;
  for (const BodySpec& b : scene.bodies) {
    EXPECT_EQ(b.kind, BodySpec::Kind::region);
    EXPECT_EQ(b.region.lattice, ic::Lattice::fcc);
    named[b.name] = &b;
  }
  const double gamma = std::get<eos::IdealGas>(scene.physics.eos).gamma;
  EXPECT_DOUBLE_EQ(gamma, 5.0 / 3.0);
  EXPECT_EQ(named.at("dense")->particles, 10240u);
  EXPECT_EQ(named.at("thin_right")->particles, 1280u);
  EXPECT_DOUBLE_EQ(named.at("dense")->region.internal_energy, 1.0 / ((gamma - 1) * 1.0));
  EXPECT_DOUBLE_EQ(named.at("thin_left")->region.internal_energy, 0.1 / ((gamma - 1) * 0.125));

  const InitialState state = build_initial_state(scene, [](const std::string&) {});
  ASSERT_EQ(state.gas.size(), 12800u);
  double mass = 0, expected = 0;
  for (double m : state.gas.mass) {
    ASSERT_EQ(m, scene.particle_mass);
    mass += m;
  }
  for (const BodySpec& b : scene.bodies)
    expected += b.region.density * (b.region.upper - b.region.lower).prod();
  EXPECT_NEAR(mass, expected, 1e-12 * expected);  // exact lattices: sum rho V to round-off
  // Spacings: the nearest neighbour (an fcc cell's b / sqrt(2)) deep in each region.
  const auto spacing_near = [&](const Vec3& at) {
    std::vector<Vec3> local;
    for (const Vec3& x : state.gas.position)
      if ((x - at).norm() < 0.15) local.push_back(x);
    return nearest_separation(local);
  };
  EXPECT_NEAR(spacing_near(Vec3(0, 0, 0)), cell / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(spacing_near(Vec3(1.0, 0, 0)), 2 * cell / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(spacing_near(Vec3(-1.0, 0, 0)), 2 * cell / std::sqrt(2.0), 1e-12);
}

TEST(Region, TheRunStartsWithTheScenesInternalEnergy) {
  // An ideal gas's u comes from the scene (P / ((gamma - 1) rho), or internal_energy itself):
  // Simulation::initialise(true), as `sphlab run` calls it, must keep it (only barotropic EOS
  // set u from the density), and the pressure the EOS then gives from the SPH density is the
  // scene's, to the lattice's density error (poly6 at 57 neighbours on the fcc lattice: 0.2 %).
  std::ifstream in(sod_scene);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const bool from_pressure : {true, false}) {
    // Either the scene's pressure, or the dense gas's pressure replaced by its specific internal
    // energy u = 2.25 (P = (gamma - 1) rho u = 1.5).
    std::string edited = text;
    if (!from_pressure) {
      const std::string line = "density = 1.0\npressure = 1.0\n";
      ASSERT_NE(edited.find(line), std::string::npos);
      edited.replace(edited.find(line), line.size(), "density = 1.0\ninternal_energy = 2.25\n");
    }
    const Scene scene = load_scene_text(sod_scene, edited, {});
    const double gamma = std::get<eos::IdealGas>(scene.physics.eos).gamma;
    const double dense_u = from_pressure ? 1.0 / (gamma - 1) : 2.25;
    InitialState state = build_initial_state(scene, [](const std::string&) {});
    Simulation sim(state.physics, std::move(state.gas), std::move(state.points));
    sim.initialise(true);
    const Particles& gas = sim.gas();
    for (std::size_t i = 0; i < gas.size(); ++i) {
      const bool dense = std::abs(gas.position[i].x()) < 0.5;
      const double u = dense ? dense_u : 0.1 / ((gamma - 1) * 0.125);
      ASSERT_DOUBLE_EQ(gas.internal_energy[i], u) << i;
      // Away from the interfaces, where the SPH density blends the two states.
      if (std::abs(std::abs(gas.position[i].x()) - 0.5) > 0.3) {
        const double pressure = dense ? (gamma - 1) * dense_u : 0.1;
        ASSERT_NEAR(gas.pressure[i], pressure, 0.01 * pressure) << gas.position[i].transpose();
      }
    }
  }
}

TEST(Region, AFilledPeriodicBoxStaysStill) {
  // One region filling the whole box, its lattice stretched to fit (sides not a whole number of
  // ideal cells): every particle still sees a mirror-symmetric neighbourhood, across the faces
  // too, so pressure forces cancel to round-off, with either lattice.
  for (const ic::Lattice lattice : {ic::Lattice::cubic, ic::Lattice::fcc}) {
    PhysicsConfig physics;
    physics.gravity.enabled = false;
    physics.eos = eos::IdealGas{5.0 / 3.0};
    physics.domain = {
        .periodic = true, .origin = Vec3(-0.5, -0.3, -0.2), .box = Vec3(1.0, 0.6, 0.4)};
    ic::RegionSpec r =
        region(physics.domain.origin, physics.domain.origin + physics.domain.box, 1.0, lattice);
    r.velocity = ic::UniformVelocity{};
    Simulation sim(physics, ic::fill_region(r, 1.0 / 2900, 57), {});
    sim.initialise(true);
    // The scale of one pressure term, P / (rho h).
    const double scale = sim.gas().pressure[0] / sim.gas().smoothing_length[0];
    for (const Vec3& a : sim.gas().acceleration) ASSERT_LE(a.norm(), 1e-10 * scale);
  }
}

}  // namespace
}  // namespace sphlab

namespace sphlab {
namespace {

TEST(Region, ItsKeysAreInTheSceneSchema) {
  // The robustness label and the fuzzers draw their hostile inputs from the schema the readers
  // record, so a region's keys must be in it with their types and ranges.
  const std::vector<SchemaKey> schema = scene_schema(sod_scene, {});
  const auto find = [&](const std::string& path) -> const SchemaKey* {
    for (const SchemaKey& k : schema)
      if (k.path == path) return &k;
    return nullptr;
  };
  using Type = SchemaKey::Type;
  const std::pair<const char*, Type> expected[] = {
      {"bodies.dense.kind", Type::choice},           {"bodies.dense.min", Type::vector3},
      {"bodies.dense.max", Type::vector3},           {"bodies.dense.lattice", Type::choice},
      {"bodies.dense.density", Type::number},        {"bodies.dense.pressure", Type::number},
      {"bodies.dense.velocity_field", Type::choice}, {"bodies.dense.velocity", Type::vector3},
      {"bodies.dense.colour", Type::vector3}};
  for (const auto& [path, type] : expected) {
    const SchemaKey* key = find(path);
    ASSERT_NE(key, nullptr) << path;
    EXPECT_EQ(key->type, type) << path;
  }
  EXPECT_FALSE(find("bodies.dense.density")->range.contains(0));
  EXPECT_FALSE(find("bodies.dense.pressure")->range.contains(-1));
  EXPECT_EQ(find("bodies.dense.lattice")->choices, (std::vector<std::string>{"cubic", "fcc"}));
  EXPECT_EQ(find("bodies.dense.kind")->choices,
            (std::vector<std::string>{"gas", "point_mass", "region"}));
  // Keys of the other kinds are not asked for a region.
  EXPECT_EQ(find("bodies.dense.mass"), nullptr);
  EXPECT_EQ(find("bodies.dense.relax"), nullptr);
}

}  // namespace
}  // namespace sphlab

namespace sphlab {
namespace {

const fs::path sedov_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "sedov_taylor.toml";
const fs::path noh_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "noh.toml";

TEST(Blast, DepositAddsItsEnergyToTheNearestParticlesByTheKernel) {
  // E = 2.5 into the 57 nearest of a 16^3 cubic lattice about a point off the lattice's
  // symmetry centre: sum m du = E to round-off (1e-12 of E, ~4000 terms), only particles nearer
  // than the support take a share (at most 57 of them), and a nearer particle never takes less.
  ic::RegionSpec r = region(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), 1.0, ic::Lattice::cubic);
  const double m = 1.0 / 4096, u0 = r.internal_energy;
  const Vec3 centre(0.01, -0.02, 0.03);
  r.blast = ic::BlastDeposit{centre, 2.5, 57};
  const Particles p = ic::fill_region(r, m, 57);
  Particles plain = ic::fill_region(region(r.lower, r.upper, 1.0, ic::Lattice::cubic), m, 57);
  const double support = ic::deposit_blast(plain, *r.blast);
  double added = 0;
  std::size_t sharing = 0;
  std::vector<std::pair<double, double>> share;  // (distance, du)
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double du = p.internal_energy[i] - u0, d = (p.position[i] - centre).norm();
    added += p.mass[i] * du;
    ASSERT_GE(du, 0.0);
    if (du > 0) {
      ++sharing;
      ASSERT_LT(d, support);
    }
    share.emplace_back(d, du);
    ASSERT_DOUBLE_EQ(plain.internal_energy[i], p.internal_energy[i]);  // fill_region applied it
  }
  EXPECT_NEAR(added, 2.5, 1e-12 * 2.5);
  EXPECT_LE(sharing, 57u);
  EXPECT_GE(sharing, 40u);  // a lattice shell may straddle the 57th, not half the deposit
  std::sort(share.begin(), share.end());
  for (std::size_t k = 1; k < share.size(); ++k)
    ASSERT_LE(share[k].second, share[k - 1].second + 1e-9);
}

TEST(Blast, OneParticleTakesItAllAndTooManyShareItAll) {
  ic::RegionSpec r = region(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), 1.0, ic::Lattice::cubic);
  const double m = 1.0 / 512, u0 = r.internal_energy;
  for (const std::size_t n : {std::size_t{1}, std::size_t{100000}}) {
    r.blast = ic::BlastDeposit{Vec3(0.01, 0.02, 0.03), 1.0, n};
    const Particles p = ic::fill_region(r, m, 57);
    double added = 0;
    std::size_t sharing = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      added += p.mass[i] * (p.internal_energy[i] - u0);
      sharing += p.internal_energy[i] > u0;
    }
    EXPECT_NEAR(added, 1.0, 1e-12) << n;
    EXPECT_EQ(sharing, n == 1 ? 1u : p.size()) << n;
  }
}

TEST(Region, ConvergingFieldPointsAtItsCentreAtItsSpeed) {
  // Noh's v = -v0 (x - c) / |x - c|: |v| = v0 and v antiparallel to x - c for every particle, to
  // round-off.
  ic::RegionSpec r = region(Vec3(-1, -1, -1), Vec3(1, 1, 1), 1.0, ic::Lattice::fcc);
  const Vec3 centre(0.1, -0.05, 0.2);
  r.velocity = ic::ConvergingVelocity{centre, 1.5};
  const Particles p = ic::fill_region(r, 8.0 / 4000, 57);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 offset = p.position[i] - centre;
    ASSERT_NEAR(p.velocity[i].norm(), 1.5, 1e-14);
    ASSERT_NEAR(p.velocity[i].dot(offset) / offset.norm(), -1.5, 1e-13);
  }
  EXPECT_EQ(ic::velocity_at(r.velocity, centre), Vec3::Zero());  // at rest at the centre itself
}

TEST(Region, SedovAndNohScenesBuildTheirBlastAndInflow) {
  // The shipped scenes at a small resolution: the blast's energy is in the gas (E = 1 above
  // the ambient P V / (gamma - 1) = 1.5e-5, to round-off), and every particle of the implosion
  // streams at v0 = 1 toward the origin.
  {
    const Scene scene = load_scene(sedov_scene, {"resolution.particles=4000"});
    const InitialState state = build_initial_state(scene, [](const std::string&) {});
    double thermal = 0;
    for (std::size_t i = 0; i < state.gas.size(); ++i)
      thermal += state.gas.mass[i] * state.gas.internal_energy[i];
    EXPECT_NEAR(thermal, 1.0 + 1.5e-5, 1e-12);
  }
  {
    const Scene scene = load_scene(noh_scene, {"resolution.particles=4000"});
    const InitialState state = build_initial_state(scene, [](const std::string&) {});
    ASSERT_EQ(state.gas.size(), 4000u);
    for (std::size_t i = 0; i < state.gas.size(); ++i)
      ASSERT_NEAR(state.gas.velocity[i].dot(state.gas.position[i]) / state.gas.position[i].norm(),
                  -1.0, 1e-12);
  }
}

TEST(Region, BlastAndConvergingKeysAreInTheSceneSchema) {
  using Type = SchemaKey::Type;
  const auto check = [](const fs::path& scene,
                        const std::vector<std::pair<std::string, Type>>& expected) {
    const std::vector<SchemaKey> schema = scene_schema(scene, {});
    for (const auto& [path, type] : expected) {
      // Captured by name: clang 14 (the ThreadSanitizer build) cannot capture a binding.
      const auto key = std::find_if(schema.begin(), schema.end(),
                                    [&name = path](const SchemaKey& k) { return k.path == name; });
      ASSERT_NE(key, schema.end()) << path;
      EXPECT_EQ(key->type, type) << path;
    }
  };
  check(sedov_scene, {{"bodies.gas.blast_energy", Type::number},
                      {"bodies.gas.blast_particles", Type::integer},
                      {"bodies.gas.blast_centre", Type::vector3}});
  check(noh_scene, {{"bodies.gas.velocity_field", Type::choice},
                    {"bodies.gas.converging_speed", Type::number},
                    {"bodies.gas.converging_centre", Type::vector3}});
}

}  // namespace
}  // namespace sphlab
