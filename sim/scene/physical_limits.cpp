#include "sim/scene/physical_limits.hpp"

#include <fmt/format.h>

#include <cmath>

#include "sim/scene/scene_error.hpp"

namespace sphlab {

namespace {

class Checker {
 public:
  explicit Checker(const Scene& scene) : scene_(scene) {}

  void at_most(const std::string& key, double si_value, double bound, double unit,
               const std::string& unit_name, const char* why) const {
    if (std::isfinite(si_value) && std::abs(si_value) <= bound) return;
    const std::string space_unit = unit_name.empty() ? "" : " " + unit_name;
    throw SceneError(fmt::format(
        "{}: {} = {:.6g}{} is beyond what a scene may hold: {} (at most {:.3g}{})",
        scene_.file.string(), key, si_value / unit, space_unit, why, bound / unit, space_unit));
  }
  void length(const std::string& key, double value) const {
    at_most(key, value, limits::max_length, scene_.units.length, scene_.units.length_name,
            "larger than any system this code models");
  }
  void speed(const std::string& key, double value) const {
    at_most(key, value, limits::max_speed, scene_.units.velocity, scene_.units.velocity_name,
            "faster than light, and the code is Newtonian");
  }

 private:
  const Scene& scene_;
};

}  // namespace

void check_physical_limits(const Scene& s) {
  const Checker check(s);
  const Units& u = s.units;
  check.at_most("time.end", s.end_time - s.start_time, limits::max_duration, u.time, u.time_name,
                "a run longer than the age of the universe many times over would never end");
  check.at_most("output.interval", static_cast<double>(s.frame_count()), limits::max_frames, 1,
                "frames", "too many frames for one movie");
  const auto& viscosity = s.physics.hydro.viscosity;
  check.at_most("physics.viscosity.alpha", viscosity.alpha, limits::max_viscosity, 1, "",
                "the viscous step limit would stall the run");
  check.at_most("physics.viscosity.beta", viscosity.beta, limits::max_viscosity, 1, "",
                "the viscous step limit would stall the run");
  const auto& smoothing = s.physics.hydro.smoothing;
  for (const BodySpec& b : s.bodies) {
    const std::string key = "bodies." + b.name;
    check.at_most(key + ".mass", b.mass, limits::max_mass, u.mass, u.mass_name,
                  "more massive than any system this code models");
    check.length(key + ".radius", b.radius);
    check.length(key + ".position", b.position.norm());
    check.speed(key + ".velocity", b.velocity.norm());
    if (b.kind != BodySpec::Kind::gas || !s.physics.hydro.enabled || b.particles == 0) continue;
    // The lattice's smoothing length at the target neighbour number (ic::lattice_sphere):
    // outside [h_min, h_max] no particle of the body finds its neighbours.
    const double h0 = b.radius * std::cbrt(smoothing.target_neighbours /
                                           static_cast<double>(b.particles));
    if (smoothing.h_max > 0 && h0 > smoothing.h_max)
      throw SceneError(fmt::format(
          "{}: physics.sph.h_max = {:.6g} {} is below the smoothing length {} needs at its "
          "resolution ({:.3g} {} for {} particles in radius {:.6g} {}): its particles would "
          "find no neighbours; raise h_max or check {}.radius",
          s.file.string(), smoothing.h_max / u.length, u.length_name, key, h0 / u.length,
          u.length_name, b.particles, b.radius / u.length, u.length_name, key));
    if (smoothing.h_min > 0 && h0 < smoothing.h_min / 10)
      throw SceneError(fmt::format(
          "{}: physics.sph.h_min = {:.6g} {} is over ten times the smoothing length {} needs at "
          "its resolution ({:.3g} {}): every particle would see hundreds of neighbours; lower "
          "h_min or check {}.radius",
          s.file.string(), smoothing.h_min / u.length, u.length_name, key, h0 / u.length,
          u.length_name, key));
  }
  if (s.collision) check.speed("collision.speed", s.collision->speed);
  check.length("camera.position", s.camera.position.norm());
}

}  // namespace sphlab
