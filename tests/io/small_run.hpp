// A small simulation with everything a snapshot holds (two gas bodies, a planet, motion), for
// the snapshot tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/ic/sphere.hpp"
#include "sim/run/simulation.hpp"
#include "tests/support/scratch_folder.hpp"

namespace sphlab::io::testing {

// A moon-like sphere (body 0) and a smaller one beside it (body 1) moving past a planet. With
// `planet_inside`, the planet sits at the moon's centre with an accretion radius of a third of
// its radius, so that the first step absorbs the moon's core.
inline Simulation small_simulation(std::size_t particles, bool block_steps,
                                   bool planet_inside = false) {
  ic::SphereSpec moon;
  moon.particles = particles;
  moon.mass = 7e22;
  moon.radius = 1.7e6;
  moon.seed = 3;
  Particles gas = ic::lattice_sphere(moon);
  ic::SphereSpec fragment = moon;
  fragment.particles = particles / 4;
  fragment.mass = moon.mass / 4;
  fragment.radius = 1.0e6;
  fragment.seed = 4;
  fragment.body = 1;
  Particles second = ic::lattice_sphere(fragment);
  for (std::size_t i = 0; i < second.size(); ++i) {
    second.position[i] += Vec3(3.5e6, 0, 0);
    second.velocity[i] = Vec3(-200, 300, 0);
  }
  for (std::size_t i = 0; i < gas.size(); ++i)
    gas.velocity[i] = Vec3(-gas.position[i].y(), gas.position[i].x(), 0) * 1e-4;
  gas.append(second);

  PhysicsConfig physics;
  physics.eos = eos::Polytrope{.K = 2.0e3, .n = 1.0};
  physics.gravity.softening = 1e5;
  if (block_steps) physics.integrator = LeapfrogIntegrator{.block = true};
  PointMass planet;
  planet.name = "planet";
  planet.mass = 6e24;
  planet.radius = 6.4e6;
  planet.softening = 1e5;
  planet.position = planet_inside ? Vec3::Zero() : Vec3(-2.0e7, 1.0e6, 0);
  planet.velocity = Vec3(0, -100, 0);
  if (planet_inside) planet.accretion_radius = moon.radius / 3;
  planet.body = 2;
  Simulation sim(physics, std::move(gas), {planet});
  sim.initialise(true);
  return sim;
}

// A scratch folder named for these tests.
class ScratchFolder : public sphlab::testing::ScratchFolder {
 public:
  ScratchFolder() : sphlab::testing::ScratchFolder("sphlab-io-test") {}
};

inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace sphlab::io::testing
