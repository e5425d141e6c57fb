#include "sim/scene/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/text.hpp"
#include "sim/analytic/lane_emden.hpp"
#include "sim/scene/physical_limits.hpp"
#include "sim/scene/toml_reader.hpp"

namespace sphlab {

std::size_t Scene::frame_count() const {
  return static_cast<std::size_t>(std::floor((end_time - start_time) / output_interval + 1e-9)) + 1;
}

namespace {

Units read_units(TableReader units) {
  Units u;
  auto pick = [&](std::string_view key, std::string fallback, auto lookup, double& value,
                  std::string& name) {
    name = units.text(key, std::move(fallback));
    const auto si = lookup(name);
    if (!si) units.fail(key, fmt::format("unknown unit \"{}\"", elide(name, 100)));
    value = *si;
  };
  pick("length", "m", length_unit, u.length, u.length_name);
  pick("mass", "kg", mass_unit, u.mass, u.mass_name);
  pick("time", "s", time_unit, u.time, u.time_name);
  u.velocity = u.length / u.time;
  u.velocity_name = u.length_name + "/" + u.time_name;
  if (units.has("velocity")) pick("velocity", "", velocity_unit, u.velocity, u.velocity_name);
  units.finish();
  return u;
}

eos::EquationOfState read_eos(TableReader eos_table, const std::vector<BodySpec>& bodies,
                              double G) {
  const std::string type =
      eos_table.choice("type", "polytrope", {"polytrope", "isothermal", "barotropic", "ideal_gas", "wada_kokubo"});
  eos::EquationOfState law;
  if (type == "polytrope") {
    const double n = eos_table.number("n", 1.0, Range::positive());
    double K = 0;
    if (eos_table.has("K") && eos_table.has("temperature"))
      eos_table.fail("temperature", "expected either K or temperature, not both");
    if (eos_table.has("K")) {
      K = eos_table.number("K", 0, Range::positive());
    } else if (eos_table.has("temperature")) {
      // K from a gas temperature at the first gas body's mean density: there P = rho k_B T /
      // (mu m_H), the isothermal pressure (thesis eq. 36), so K = c_s^2 rho^(-1/n).
      const double temperature = eos_table.number("temperature", 0, Range::positive());
      const double mu = eos_table.number("mean_molecular_weight", 2.33, Range::positive());
      const auto gas = std::find_if(bodies.begin(), bodies.end(),
                                    [](const BodySpec& b) { return b.kind == BodySpec::Kind::gas; });
      if (gas == bodies.end()) eos_table.fail("temperature", "no gas body to take the density from");
      const double rho = gas->mass / (4.0 / 3.0 * constants::pi * std::pow(gas->radius, 3));
      const double c2 = constants::k_B * temperature / (mu * constants::m_H);
      K = c2 * std::pow(rho, -1.0 / n);
    } else {
      // K from the first gas body: the isolated polytrope of its mass has its radius.
      const auto gas = std::find_if(bodies.begin(), bodies.end(),
                                    [](const BodySpec& b) { return b.kind == BodySpec::Kind::gas; });
      if (gas == bodies.end()) return eos::Polytrope{0, n};  // no gas: no pressure to set K by
      if (n >= 5) eos_table.fail("n", "expected n < 5 to derive K from a body's radius");
      K = analytic::polytrope_from_radius(n, gas->mass, gas->radius, G).K;
    }
    law = eos::Polytrope{K, n};
  } else if (type == "isothermal" || type == "barotropic") {
    double sound_speed = 0;
    if (eos_table.has("sound_speed")) {
      sound_speed = eos_table.number("sound_speed", 0, Range::positive());
    } else {
      const double temperature = eos_table.required_number("temperature", Range::positive());
      const double mu = eos_table.number("mean_molecular_weight", 2.33, Range::positive());
      sound_speed = eos::Isothermal::from_temperature(temperature, mu).sound_speed;
    }
    if (type == "isothermal") {
      law = eos::Isothermal{sound_speed};
    } else {
      const double critical = eos_table.required_number("critical_density", Range::positive());
      const double gamma = eos_table.number("gamma", 5.0 / 3.0, {1, 10, true, false});
      law = eos::Barotropic{sound_speed, critical, gamma};
    }
  } else if (type == "ideal_gas") {
    law = eos::IdealGas{eos_table.number("gamma", 5.0 / 3.0, {1, 10, true, false})};
  } else {
    const double gamma = eos_table.number("gamma", 1.01, {1, 10, true, false});
    const double C = eos_table.required_number("C", Range::positive());
    const double n = eos_table.required_number("n", Range::positive());
    law = eos::WadaKokubo{gamma, C, n};
  }
  eos_table.finish();
  return law;
}

// A region of the periodic box (kind = "region"): its corners, lattice, density, thermal state
// and velocity field. The pressure is kept aside in `pressure` until the EOS is read
// (resolve_region_energies); all are in the scene's units: density mass / length^3, specific
// internal energy velocity^2, pressure density x velocity^2.
void read_region(TableReader& body, BodySpec& b, const Units& u) {
  ic::RegionSpec& r = b.region;
  for (const char* corner : {"min", "max"})
    if (!body.has(corner)) {
      body.vector3(corner, Vec3::Zero());  // noted in the schema before the refusal
      body.fail(corner, fmt::format("missing; expected the region's {} corner, three numbers ({})",
                                    std::string_view(corner) == "min" ? "lowest" : "highest",
                                    u.length_name));
    }
  r.lower = body.vector3("min", Vec3::Zero()) * u.length;
  r.upper = body.vector3("max", Vec3::Zero()) * u.length;
  if (!(r.upper.array() > r.lower.array()).all())
    body.fail("max", "expected a corner above min on every axis");
  if (!r.lower.allFinite() || !r.upper.allFinite())
    body.fail("max", "expected corners that are finite in metres");
  using ic::Lattice;
  r.lattice = body.choice<Lattice>("lattice", Lattice::cubic,
                                   {{"cubic", Lattice::cubic}, {"fcc", Lattice::fcc}});
  const double density_unit = u.mass / std::pow(u.length, 3);
  r.density = body.required_number("density", Range::positive()) * density_unit;
  if (body.has("pressure") && body.has("internal_energy"))
    body.fail("internal_energy", "expected either pressure or internal_energy, not both");
  if (body.has("pressure"))
    b.pressure =
        body.number("pressure", 0, Range::positive()) * density_unit * u.velocity * u.velocity;
  if (body.has("internal_energy"))
    r.internal_energy =
        body.number("internal_energy", 0, Range::positive()) * u.velocity * u.velocity;
  const Vec3 centre = 0.5 * (r.lower + r.upper);
  // A point of the region (a field's or a blast's centre), in the scene's length unit.
  const auto point_inside = [&](std::string_view key) {
    const Vec3 x = body.vector3(key, centre / u.length) * u.length;
    if (!x.allFinite() || ((x - r.lower).array() < 0).any() || ((x - r.upper).array() > 0).any())
      body.fail(key, fmt::format("expected a point inside the region (three numbers, {})",
                                 u.length_name));
    return x;
  };
  enum class Field { uniform, converging, gresho, seeded_shear };
  switch (body.choice<Field>("velocity_field", Field::uniform,
                             {{"uniform", Field::uniform},
                              {"converging", Field::converging},
                              {"gresho", Field::gresho},
                              {"seeded_shear", Field::seeded_shear}})) {
    case Field::uniform:
      r.velocity = ic::UniformVelocity{body.vector3("velocity", Vec3::Zero()) * u.velocity};
      break;
    case Field::converging:
      // Noh's flow: converging_speed toward converging_centre (the region's centre by default).
      r.velocity = ic::ConvergingVelocity{
          point_inside("converging_centre"),
          body.required_number("converging_speed", Range::positive()) * u.velocity};
      break;
    case Field::gresho:  // v_phi(r) about the z axis through centre; P(r) once the EOS is read
      r.velocity = ic::GreshoVortex{body.vector3("centre", centre / u.length) * u.length};
      break;
    case Field::seeded_shear: {
      ic::SeededShear shear;
      shear.velocity = body.vector3("velocity", Vec3::Zero()) * u.velocity;
      shear.amplitude = body.number("perturbation_amplitude", 0, Range::non_negative()) * u.velocity;
      shear.wavelength =
          body.required_number("perturbation_wavelength", Range::positive()) * u.length;
      r.velocity = shear;
      break;
    }
  }
  // Sedov's blast: blast_energy (mass x velocity^2) into the blast_particles nearest
  // blast_centre (the region's centre by default), ic/blast.hpp.
  if (body.has("blast_energy") || body.has("blast_particles") || body.has("blast_centre")) {
    ic::BlastDeposit blast;
    blast.energy =
        body.required_number("blast_energy", Range::positive()) * u.mass * u.velocity * u.velocity;
    blast.particles = static_cast<std::size_t>(body.integer("blast_particles", 57, 1, 1 << 30));
    blast.centre = point_inside("blast_centre");
    if (!std::isfinite(blast.energy))
      body.fail("blast_energy", "expected an energy that is finite in joules");
    r.blast = blast;
  }
  b.velocity = ic::velocity_at(r.velocity, centre);
  b.position = centre;
  b.mass = r.density * (r.upper - r.lower).prod();
  if (!(b.mass > 0) || !std::isfinite(b.mass))
    body.fail("density", "expected a region whose mass (density times volume) is finite and > 0");
  b.relax = false;  // a lattice is already in equilibrium
}

BodySpec read_body(TableReader body, const std::string& name, const Units& u) {
  BodySpec b;
  b.name = name;
  using Kind = BodySpec::Kind;
  b.kind = body.choice<Kind>(
      "kind", Kind::gas,
      {{"gas", Kind::gas}, {"point_mass", Kind::point_mass}, {"region", Kind::region}});
  if (b.kind == Kind::region) {
    read_region(body, b, u);
  } else {
    b.mass = body.required_number("mass", Range::positive()) * u.mass;
    b.radius = body.required_number("radius", Range::positive()) * u.length;
    b.position = body.vector3("position", Vec3::Zero()) * u.length;
    b.velocity = body.vector3("velocity", Vec3::Zero()) * u.velocity;
    if (body.has("circular_orbit_around"))
      b.circular_orbit_around = body.text("circular_orbit_around", "");
  }
  const Vec3 colour = body.vector3("colour", Vec3::Ones());
  if ((colour.array() < 0).any() || (colour.array() > 1).any())
    body.fail("colour", "expected three numbers in [0, 1]");
  b.colour = {float(colour.x()), float(colour.y()), float(colour.z())};
  if (b.kind == BodySpec::Kind::gas) {
    enum class Profile { uniform, polytrope, inverse_r };
    const Profile profile = body.choice<Profile>("profile", Profile::uniform,
                                                 {{"uniform", Profile::uniform},
                                                  {"polytrope", Profile::polytrope},
                                                  {"inverse_r", Profile::inverse_r}});
    if (profile == Profile::polytrope)
      b.polytrope_profile = body.number("profile_index", 1.0, {0, 5, true, true});
    // Evrard's (1988) sphere, rho = M / (2 pi R^2 r), starts far from equilibrium (its thermal
    // energy is a tenth of what would hold it up): relaxing it would settle it into another
    // star, so it is never relaxed.
    if (profile == Profile::inverse_r) b.power_law_profile = 1.0;
    b.relax = body.boolean("relax", profile != Profile::inverse_r);
    if (b.relax && b.power_law_profile)
      body.fail("relax",
                "expected false with profile = \"inverse_r\": Evrard's sphere starts out of "
                "equilibrium, and relaxing it would settle it into another star");
    if (body.has("internal_energy")) {
      b.internal_energy =
          body.number("internal_energy", 0, Range::positive()) * u.velocity * u.velocity;
      if (!std::isfinite(*b.internal_energy))
        body.fail("internal_energy", "expected a specific internal energy finite in J/kg");
      if (b.relax)
        body.fail("internal_energy",
                  "a body given its internal energy starts with it as given: set relax = false "
                  "(relaxation would change it)");
    }
    b.relax_settings.max_dynamical_times =
        body.number("relax_max_dynamical_times", b.relax_settings.max_dynamical_times, Range::positive());
    b.relax_settings.kinetic_ratio =
        body.number("relax_kinetic_ratio", b.relax_settings.kinetic_ratio, Range::positive());
    b.turbulence = body.number("turbulence", 0, Range::non_negative());
    b.rotation = body.number("rotation", 0, {0, 0.5, false, true});
  } else if (b.kind == BodySpec::Kind::point_mass) {
    b.fixed = body.boolean("fixed", false);
    b.absorbs = body.boolean("absorbs", true);
    b.softening = body.number("softening", 0, Range::non_negative()) * u.length;
  }
  body.finish();
  return b;
}

bool holds_gas(const BodySpec& b) {
  return b.kind == BodySpec::Kind::gas || b.kind == BodySpec::Kind::region;
}

// Shares the total particle count among the gas bodies and regions by mass, so all particles
// weigh the same, m = gas mass / total: a sphere gets its share (the rounding going to the
// largest sphere), a region what its lattice holds at m (ic::fit_lattice), so that the scene's
// total becomes the realised one.
void share_particles(Scene& s, TableReader& resolution) {
  std::vector<BodySpec>& bodies = s.bodies;
  const std::size_t total = s.particles;
  double gas_mass = 0, sphere_mass = 0;
  std::size_t gas_bodies = 0;
  for (const auto& b : bodies)
    if (holds_gas(b)) {
      gas_mass += b.mass;
      if (b.kind == BodySpec::Kind::gas) sphere_mass += b.mass;
      ++gas_bodies;
    }
  if (gas_bodies == 0) {  // point masses only: nothing to resolve
    s.particles = 0;
    s.particle_mass = 0;
    return;
  }
  if (gas_bodies > total)
    resolution.fail("particles", fmt::format("expected at least one particle per gas body ({})", gas_bodies));
  s.particle_mass = gas_mass / static_cast<double>(total);
  const auto sphere_total =
      static_cast<std::size_t>(std::llround(static_cast<double>(total) * sphere_mass / gas_mass));
  std::size_t given = 0, realised = 0;
  BodySpec* largest = nullptr;
  for (auto& b : bodies) {
    if (b.kind == BodySpec::Kind::region) {
      const double side = ic::ideal_cell_side(b.region.lattice, s.particle_mass, b.region.density);
      const Vec3 extent = b.region.upper - b.region.lower;
      for (int k = 0; k < 3; ++k)
        if (extent[k] < 0.5 * side)
          resolution.fail(
              "particles",
              fmt::format("region '{}' (bodies.{}) is {:.3g} {} across on {}, under half its "
                          "lattice cell ({:.3g} {}) at this particle mass: no lattice plane fits; "
                          "raise resolution.particles or widen the region",
                          b.name, b.name, extent[k] / s.units.length, s.units.length_name, "xyz"[k],
                          side / s.units.length, s.units.length_name));
      b.particles = ic::fit_lattice(b.region, s.particle_mass).count();
      realised += b.particles;
      continue;
    }
    if (b.kind != BodySpec::Kind::gas) continue;
    b.particles = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(total * b.mass / gas_mass)));
    given += b.particles;
    if (!largest || b.particles > largest->particles) largest = &b;
  }
  if (largest) largest->particles += sphere_total - given;  // rounding goes to the largest sphere
  s.particles = realised + (largest ? sphere_total : 0);
}

// A region's thermal state once the EOS is known: with an ideal gas its pressure or specific
// internal energy (one of them) sets u, u = P / ((gamma - 1) rho); any other EOS sets the
// pressure from the density alone (and the run starts u from it), so neither may be given.
void resolve_region_energies(Scene& s, TableReader& bodies_table) {
  const auto* ideal = std::get_if<eos::IdealGas>(&s.physics.eos);
  for (BodySpec& b : s.bodies) {
    if (b.kind != BodySpec::Kind::region) continue;
    const bool given = b.pressure || b.region.internal_energy > 0;
    if (!ideal) {
      if (given)
        bodies_table.fail(b.name + (b.pressure ? ".pressure" : ".internal_energy"),
                          "only an ideal gas takes a region's pressure or internal energy "
                          "(physics.eos.type = \"ideal_gas\"); this EOS sets the pressure from "
                          "the density");
      continue;
    }
    if (!given)
      bodies_table.fail(b.name + ".pressure",
                        "missing; expected the region's pressure or internal_energy for the ideal "
                        "gas");
    if (b.pressure)
      b.region.internal_energy = *b.pressure / ((ideal->gamma - 1) * b.region.density);
    // Gresho's field: the pressure given is the vortex's centre's, P(0) (5 in Gresho & Chan).
    if (auto* vortex = std::get_if<ic::GreshoVortex>(&b.region.velocity))
      vortex->energy_per_pressure = 1 / ((ideal->gamma - 1) * b.region.density);
    if (!std::isfinite(b.region.internal_energy))
      bodies_table.fail(b.name + ".pressure",
                        "expected a pressure whose specific internal energy P / ((gamma - 1) rho) "
                        "is finite");
  }
}

// A gas sphere's own internal energy feeds the pressure only of an ideal gas; any other EOS
// sets the pressure from the density alone.
void check_gas_energies(const Scene& s, TableReader& bodies_table) {
  if (std::holds_alternative<eos::IdealGas>(s.physics.eos)) return;
  for (const BodySpec& b : s.bodies)
    if (b.kind == BodySpec::Kind::gas && b.internal_energy)
      bodies_table.fail(b.name + ".internal_energy",
                        "only an ideal gas takes a body's internal energy (physics.eos.type = "
                        "\"ideal_gas\"); this EOS sets the pressure from the density");
}

// Regions fill a periodic box: each must lie inside it, and no two may overlap (a shared face is
// allowed), nor a region and a gas sphere (by the sphere's bounding cube); round-off of the
// scene's unit conversion (a part in 1e12 of the box) is forgiven at the faces.
void check_regions(const Scene& s, TableReader& bodies_table) {
  const Domain& d = s.physics.domain;
  const Units& u = s.units;
  const auto corner = [&](const Vec3& x) {
    return fmt::format("[{:g}, {:g}, {:g}]", x.x() / u.length, x.y() / u.length, x.z() / u.length);
  };
  const double slack = 1e-12 * d.box.maxCoeff();
  const auto overlap = [&](const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b) {
    for (int k = 0; k < 3; ++k)
      if (std::min(hi_a[k], hi_b[k]) - std::max(lo_a[k], lo_b[k]) <= slack) return false;
    return true;
  };
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const BodySpec& a = s.bodies[i];
    if (a.kind != BodySpec::Kind::region) continue;
    const ic::RegionSpec& r = a.region;
    if (!d.periodic)
      bodies_table.fail(a.name + ".kind",
                        "a region fills part of a periodic box: set domain.periodic = true and "
                        "domain.box");
    const Vec3 box_high = d.origin + d.box;
    const bool below = ((r.lower - d.origin).array() < -slack).any();
    if (below || ((r.upper - box_high).array() > slack).any())
      bodies_table.fail(a.name + (below ? ".min" : ".max"),
                        fmt::format("region '{}' ({} to {} {}) is not inside the box ({} to {})",
                                    a.name, corner(r.lower), corner(r.upper), u.length_name,
                                    corner(d.origin), corner(box_high)));
    for (std::size_t j = 0; j < s.bodies.size(); ++j) {
      const BodySpec& b = s.bodies[j];
      if (j == i || (b.kind == BodySpec::Kind::region && j < i)) continue;
      if (b.kind == BodySpec::Kind::region &&
          overlap(r.lower, r.upper, b.region.lower, b.region.upper))
        bodies_table.fail(b.name + ".min",
                          fmt::format("region '{}' ({} to {}) overlaps region '{}' ({} to {})",
                                      b.name, corner(b.region.lower), corner(b.region.upper),
                                      a.name, corner(r.lower), corner(r.upper)));
      if (b.kind == BodySpec::Kind::gas &&
          overlap(r.lower, r.upper, b.position.array() - b.radius, b.position.array() + b.radius))
        bodies_table.fail(b.name + ".position",
                          fmt::format("gas body '{}' (centre {}, radius {:g} {}) overlaps region "
                                      "'{}' ({} to {})",
                                      b.name, corner(b.position), b.radius / u.length,
                                      u.length_name, a.name, corner(r.lower), corner(r.upper)));
    }
  }
}

void add_circular_orbits(std::vector<BodySpec>& bodies, TableReader& bodies_table, double G) {
  for (auto& b : bodies) {
    if (!b.circular_orbit_around) continue;
    const auto centre = std::find_if(bodies.begin(), bodies.end(), [&](const BodySpec& c) {
      return c.name == *b.circular_orbit_around && c.kind == BodySpec::Kind::point_mass;
    });
    const std::string key = b.name + ".circular_orbit_around";
    if (centre == bodies.end())
      bodies_table.fail(key, fmt::format("expected the name of a point_mass body, got \"{}\"",
                                         elide(*b.circular_orbit_around, 100)));
    const Vec3 offset = b.position - centre->position;
    const double distance = offset.norm();
    if (distance <= 0) bodies_table.fail(key, "the body sits on its centre");
    // Counter-clockwise seen from +z: direction z x r, or y x r for a body on the z axis.
    Vec3 along = Vec3::UnitZ().cross(offset);
    if (along.norm() < 1e-12 * distance) along = Vec3::UnitY().cross(offset);
    const double speed = std::sqrt(G * (centre->mass + b.mass) / distance);
    b.velocity += centre->velocity + speed * along.normalized();
  }
}

bool has_body(const std::vector<BodySpec>& bodies, const std::string& name) {
  return std::any_of(bodies.begin(), bodies.end(),
                     [&](const BodySpec& b) { return b.name == name; });
}

void read_time(TableReader time, Scene& s) {
  const Units& u = s.units;
  s.start_time = time.number("start", 0, Range::non_negative()) * u.time;
  // Refused here, naming this key: beyond it, time.end's range would start at infinity and its
  // refusal would read "expected a number".
  if (!(s.start_time <= limits::max_duration))
    time.fail("start", fmt::format("expected at most {:.3g} {} (~300 Gyr)",
                                   limits::max_duration / u.time, u.time_name));
  s.end_time = time.required_number("end", {s.start_time / u.time, INFINITY, true, false}) * u.time;
  time.finish();
}

void read_output(TableReader output, Scene& s) {
  const Units& u = s.units;
  s.output_interval = output.required_number(
      "interval", {0, (s.end_time - s.start_time) / u.time, true, false}) * u.time;
  s.fps = static_cast<int>(output.integer("fps", 30, 1, 240));
  s.render.write_frames = output.boolean("frames", false);
  s.snapshots = output.boolean("snapshots", true);
  // Snapshots are taken at output times, so they cannot come more often than the frames.
  const double frame_interval = s.output_interval / u.time;
  s.snapshot_interval =
      output.number("snapshot_interval", 10 * frame_interval, {frame_interval, INFINITY}) * u.time;
  // A year of wall time: beyond it a checkpoint interval is a mistake, not a wish.
  s.checkpoint_minutes = output.number("checkpoint_minutes", 5, {0, 525'600});
  s.frame_data = output.boolean("frame_data", true);
  output.finish();
}

// Left unfinished: the particle count is shared among the bodies, which come later, and a
// problem with the sharing is reported against this table.
void read_resolution(TableReader& resolution, Scene& s) {
  s.particles = static_cast<std::size_t>(resolution.integer("particles", 1000, 1, 100'000'000));
  s.width = static_cast<int>(resolution.integer("width", 1280, 2, 8192));
  s.height = static_cast<int>(resolution.integer("height", 720, 2, 8192));
  if (s.width % 2) resolution.fail("width", fmt::format("expected an even number (H.264 4:2:0), got {}", s.width));
  if (s.height % 2) resolution.fail("height", fmt::format("expected an even number (H.264 4:2:0), got {}", s.height));
}

std::vector<BodySpec> read_bodies(TableReader& bodies_table, const Units& u) {
  std::vector<BodySpec> bodies;
  for (const auto& name : bodies_table.table_names())
    bodies.push_back(read_body(bodies_table.table(name), name, u));
  bodies_table.finish();
  if (bodies.empty()) bodies_table.fail("", "expected at least one [bodies.NAME] table");
  return bodies;
}

void read_sph(TableReader sph, const Units& u, HydroConfig& hydro) {
  hydro.enabled = sph.boolean("enabled", true);
  hydro.smoothing.target_neighbours = sph.number("neighbours", 57, {2, 1000});
  hydro.smoothing.h_min = sph.number("h_min", 0, Range::positive()) * u.length;
  hydro.smoothing.h_max = sph.number("h_max", 0, Range::positive()) * u.length;
  if (hydro.smoothing.h_max > 0 && hydro.smoothing.h_min > hydro.smoothing.h_max)
    sph.fail("h_min", "expected h_min <= h_max");
  // The thesis's eq. (49) and symmetric h_ij, or h from the density with the grad-h terms
  // (Springel & Hernquist 2002; Price 2012): hydro/grad_h.hpp.
  hydro.formulation = sph.choice<hydro::Formulation>(
      "formulation", hydro::Formulation::thesis,
      {{"thesis", hydro::Formulation::thesis}, {"grad_h", hydro::Formulation::grad_h}});
  sph.finish();
}

// The density kernel and the kernel whose gradient gives the pressure and viscous forces;
// the thesis's pair (poly6 for density, §3.5.1; spiky for pressure, §3.5.2) by default.
void read_kernels(TableReader kernels_table, HydroConfig& hydro) {
  using kernels::KernelName;
  const auto named = [&](std::string_view key, KernelName fallback) {
    return kernels_table.choice<KernelName>(
        key, fallback,
        {{kernels::kernel_name(KernelName::poly6), KernelName::poly6},
         {kernels::kernel_name(KernelName::spiky), KernelName::spiky},
         {kernels::kernel_name(KernelName::cubic_spline), KernelName::cubic_spline},
         {kernels::kernel_name(KernelName::wendland_c2), KernelName::wendland_c2},
         {kernels::kernel_name(KernelName::wendland_c4), KernelName::wendland_c4}});
  };
  hydro.kernels.density = named("density", hydro.kernels.density);
  hydro.kernels.gradient = named("gradient", hydro.kernels.gradient);
  kernels_table.finish();
}

void read_viscosity(TableReader viscosity, HydroConfig& hydro) {
  hydro.viscosity_enabled = viscosity.boolean("enabled", true);
  hydro.viscosity.alpha = viscosity.number("alpha", 1.0, Range::non_negative());
  hydro.viscosity.beta = viscosity.number("beta", 2.0, Range::non_negative());
  hydro.viscosity.eta2 = viscosity.number("eta2", 0.01, Range::positive());
  // The switch (hydro/viscosity_switch.hpp: Morris & Monaghan 1997, or Cullen & Dehnen 2010):
  // none, the thesis's constant alpha, by default; alpha_max defaults to alpha.
  hydro::ViscositySwitch& s = hydro.viscosity_switch;
  s.kind = viscosity.choice<hydro::SwitchKind>(
      "switch", hydro::SwitchKind::none,
      {{"none", hydro::SwitchKind::none},
       {"morris_monaghan", hydro::SwitchKind::morris_monaghan},
       {"cullen_dehnen", hydro::SwitchKind::cullen_dehnen}});
  s.alpha_min = viscosity.number("alpha_min", s.alpha_min, Range::non_negative());
  s.alpha_max = viscosity.number("alpha_max", hydro.viscosity.alpha, Range::non_negative());
  s.decay = viscosity.number("decay", s.decay, Range::positive());
  // mu_ij from velocities reconstructed to each pair's midpoint (hydro/forces.hpp's
  // reconstructed_approach): "none", the thesis's eq. (31), by default.
  hydro.viscosity.reconstruct_velocity =
      viscosity.choice<bool>("reconstruction", false, {{"none", false}, {"linear", true}});
  if (s.alpha_min > s.alpha_max)
    viscosity.fail("alpha_min", fmt::format("expected alpha_min <= alpha_max ({:g}), got {:g}",
                                            s.alpha_max, s.alpha_min));
  viscosity.finish();
}

// Artificial conductivity (Price 2008, eq. 28): alpha_u, 0 (none, the thesis) by default.
void read_conductivity(TableReader conductivity, HydroConfig& hydro) {
  // At most 1: v_sig^u = sqrt(|dP| / rho) stays below the sound speed, so for alpha_u <= 1 the
  // diffusion is as fast as the Courant step (eq. 56) already resolves; no step limit of its own.
  hydro.conductivity = conductivity.number("alpha_u", 0, Range::between(0, 1));
  conductivity.finish();
}

void read_gravity(TableReader gravity, Scene& s) {
  GravityConfig& g = s.physics.gravity;
  g.enabled = gravity.boolean("enabled", true);
  const std::string method = gravity.choice("method", "fmm", {"direct", "barnes-hut", "fmm"});
  // theta and quadrupole are read for every method so that --set physics.gravity.method=...
  // sweeps work on any scene; methods ignore what they do not use.
  const Range theta_range{0, 2, true, false};
  if (method == "direct") {
    gravity.number("theta", 0, theta_range);
    gravity.boolean("quadrupole", true);
    g.method = gravity::DirectSettings{};
  } else if (method == "barnes-hut") {
    gravity::BarnesHutSettings bh;
    bh.theta = gravity.number("theta", bh.theta, theta_range);
    bh.quadrupole = gravity.boolean("quadrupole", bh.quadrupole);
    g.method = bh;
  } else {
    gravity::FmmSettings fmm;
    fmm.theta = gravity.number("theta", fmm.theta, theta_range);
    gravity.boolean("quadrupole", true);
    g.method = fmm;
  }
  s.softening_factor = gravity.number("softening", 1.0, Range::positive());
  gravity.finish();
}

void read_physics(TableReader physics, Scene& s) {
  PhysicsConfig& p = s.physics;
  read_sph(physics.table("sph"), s.units, p.hydro);
  read_kernels(physics.table("kernels"), p.hydro);
  read_viscosity(physics.table("viscosity"), p.hydro);
  read_conductivity(physics.table("conductivity"), p.hydro);
  read_gravity(physics.table("gravity"), s);
  p.eos = read_eos(physics.table("eos"), s.bodies, p.gravity.G);
  physics.finish();
}

void read_integrator(TableReader integrator, Scene& s) {
  PhysicsConfig& p = s.physics;
  const std::string type = integrator.choice("type", "beeman", {"beeman", "leapfrog"});
  const bool block = integrator.boolean("block", false);
  if (type == "leapfrog") {
    p.integrator = LeapfrogIntegrator{block};
  } else {
    // Beeman's weights need a(t - dt) of the same particle at the previous step of the same
    // length; on a block time-line particles step at different times, so it runs global only.
    if (block) integrator.fail("block", "block time steps need type = \"leapfrog\" (Beeman runs global steps only)");
    p.integrator = BeemanIntegrator{};
  }
  p.timestep.courant = integrator.number("courant", 0.3, {0, 1, true, false});
  p.timestep.max_dt = integrator.number("max_dt", 0, Range::positive()) * s.units.time;
  p.timestep.velocity_limiter = integrator.boolean("velocity_limiter", true);
  p.timestep.timestep_limiter = integrator.boolean("timestep_limiter", true);
  s.max_energy_error = integrator.number("max_energy_error", 0.1, Range::positive());
  s.max_steps = integrator.number("max_steps", limits::max_steps, {1, limits::max_steps});
  integrator.finish();
}

void read_sinks(TableReader sinks, Scene& s) {
  PhysicsConfig& p = s.physics;
  p.sinks.enabled = sinks.boolean("enabled", false);
  if (p.sinks.enabled && !(p.gravity.enabled && p.hydro.enabled))
    sinks.fail("enabled", "sinks need physics.gravity.enabled and physics.sph.enabled");
  const auto sink_number = [&](std::string_view key) {
    return p.sinks.enabled ? sinks.required_number(key, Range::positive())
                           : sinks.number(key, 0, Range::positive());
  };
  p.sinks.density_threshold = sink_number("density_threshold");  // kg/m^3, SI like the EOS's
  p.sinks.accretion_radius = sink_number("accretion_radius") * s.units.length;
  p.sinks.angular_momentum_check = sinks.boolean("angular_momentum_check", true);
  p.sinks.softening = sinks.number("softening", 0, Range::non_negative()) * s.units.length;
  sinks.finish();
}

CollisionSpec read_collision(TableReader collision, const Scene& s) {
  CollisionSpec c;
  c.target = collision.text("target", "");
  c.impactor = collision.text("impactor", "");
  auto body_named = [&](const std::string& name, std::string_view key) -> const BodySpec& {
    const auto found = std::find_if(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& b) {
      return b.name == name && b.kind == BodySpec::Kind::gas;
    });
    if (found == s.bodies.end())
      collision.fail(key, fmt::format("expected the name of a gas body, got \"{}\"", elide(name, 100)));
    return *found;
  };
  const BodySpec& target = body_named(c.target, "target");
  const BodySpec& impactor = body_named(c.impactor, "impactor");
  if (c.target == c.impactor) collision.fail("impactor", "expected a body other than the target");
  c.speed = collision.required_number("speed", Range::positive()) * s.units.velocity;
  c.angle = collision.number("angle", 45, {0, 90, false, true}) * constants::pi / 180;
  c.start_separation = collision.number("start_separation", 3, {1, 1000, true, false}) *
                       (target.radius + impactor.radius);
  collision.finish();
  return c;
}

CameraSpec read_camera(TableReader camera, const Scene& s) {
  const Units& u = s.units;
  CameraSpec c;
  c.target = camera.vector3("target", Vec3::Zero()) * u.length;
  c.up = camera.vector3("up", Vec3::UnitY());
  c.fov_deg = camera.number("fov", 40, {0, 180, true, true});
  if (camera.has("position")) {
    c.position = camera.vector3("position", Vec3::Zero()) * u.length;
  } else {
    // Far enough along +z to see every body whole.
    double extent = 0;
    for (const auto& b : s.bodies) {
      const double reach = b.kind == BodySpec::Kind::region
                               ? 0.5 * (b.region.upper - b.region.lower).norm()
                               : 2 * b.radius;
      extent = std::max(extent, (b.position - c.target).norm() + reach);
    }
    const double half_fov = 0.5 * c.fov_deg * constants::pi / 180;
    c.position = c.target + Vec3(0, 0, 1.2 * extent / std::tan(half_fov));
  }
  if ((c.position - c.target).norm() <= 0) camera.fail("position", "equals the target");
  if (c.up.norm() <= 0 || c.up.cross(c.position - c.target).norm() <= 0)
    camera.fail("up", "expected a direction not along the line of sight");
  using Mode = CameraSpec::Mode;
  c.mode = camera.choice<Mode>(
      "mode", Mode::fixed,
      {{"fixed", Mode::fixed}, {"orbit", Mode::orbit}, {"follow", Mode::follow}});
  c.orbit_period = camera.number("orbit_period", 0, Range::positive()) * u.time;
  if (c.mode == Mode::orbit && c.orbit_period <= 0)
    camera.fail("orbit_period", "missing; expected a number > 0 for mode = \"orbit\"");
  c.follow = camera.text("follow", "");
  if (c.mode == Mode::follow && !has_body(s.bodies, c.follow))
    camera.fail("follow", fmt::format("expected the name of a body, got \"{}\"", elide(c.follow, 100)));
  c.follow_smoothing = camera.number("follow_smoothing", 0, Range::non_negative()) * u.time;
  c.zoom_times = camera.numbers("zoom_times", Range::non_negative());
  c.zoom_distances = camera.numbers("zoom_distances", Range::positive());
  if (c.zoom_times.size() != c.zoom_distances.size())
    camera.fail("zoom_distances",
                fmt::format("expected as many values as camera.zoom_times, got {} for its {}",
                            c.zoom_distances.size(), c.zoom_times.size()));
  for (std::size_t k = 1; k < c.zoom_times.size(); ++k)
    if (c.zoom_times[k] <= c.zoom_times[k - 1])
      camera.fail("zoom_times", "expected increasing times");
  for (auto& t : c.zoom_times) t *= u.time;
  for (auto& d : c.zoom_distances) d *= u.length;
  camera.finish();
  return c;
}

// Fills in all of s.render but write_frames, which [output] holds.
void read_render(TableReader render, Scene& s) {
  RenderSpec& r = s.render;
  using Spec = RenderSpec;
  r.mode = render.choice<Spec::Mode>(
      "mode", Spec::Mode::sprites,
      {{"sprites", Spec::Mode::sprites}, {"column_density", Spec::Mode::column_density}});
  r.colour_by = render.choice<Spec::ColourBy>(
      "colour_by", Spec::ColourBy::density,
      {{"density", Spec::ColourBy::density},
       {"internal_energy", Spec::ColourBy::internal_energy},
       {"speed", Spec::ColourBy::speed},
       {"body", Spec::ColourBy::body}});
  r.colour_map = render.choice<Spec::ColourMap>(
      "colour_map", Spec::ColourMap::hot,
      {{"hot", Spec::ColourMap::hot},
       {"viridis", Spec::ColourMap::viridis},
       {"inferno", Spec::ColourMap::inferno}});
  if (render.has("colour_min")) r.colour_min = render.number("colour_min", 0, Range::positive());
  if (render.has("colour_max")) r.colour_max = render.number("colour_max", 0, Range::positive());
  if (r.colour_min && r.colour_max && *r.colour_min >= *r.colour_max)
    render.fail("colour_max", "expected colour_max > colour_min");
  r.sprite_scale = render.number("sprite_scale", 1.0, Range::positive());
  r.exposure = render.number("exposure", 3.0, Range::positive());
  r.time_label = render.boolean("time_label", true);
  r.scale_bar = render.boolean("scale_bar", true);
  r.colour_bar = render.boolean("colour_bar", true);
  r.title = render.text("title", s.title);
  r.trail_frames = static_cast<int>(render.integer("trail_frames", 0, 0, 1000));
  r.preset = render.choice<Spec::Preset>(
      "preset", Spec::Preset::none,
      {{"", Spec::Preset::none}, {"720p", Spec::Preset::hd720}, {"1080p", Spec::Preset::hd1080}});
  r.roche_planet = render.text("roche_planet", "");
  r.roche_moon = render.text("roche_moon", "");
  if (!r.roche_planet.empty() && !has_body(s.bodies, r.roche_planet))
    render.fail("roche_planet", fmt::format("expected the name of a body, got \"{}\"", elide(r.roche_planet, 100)));
  if (!r.roche_moon.empty() && !has_body(s.bodies, r.roche_moon))
    render.fail("roche_moon", fmt::format("expected the name of a body, got \"{}\"", elide(r.roche_moon, 100)));
  render.finish();
}

OutcomeSpec read_outcomes(TableReader outcomes, const Scene& s) {
  OutcomeSpec o;
  o.bound_body = outcomes.text("bound_mass", "");
  if (!o.bound_body.empty() &&
      std::none_of(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& b) {
        return b.name == o.bound_body && b.kind == BodySpec::Kind::gas;
      }))
    outcomes.fail("bound_mass", fmt::format("expected the name of a gas body, got \"{}\"", elide(o.bound_body, 100)));
  o.orbited_body = outcomes.text("orbiting_mass", "");
  if (!o.orbited_body.empty() &&
      std::none_of(s.bodies.begin(), s.bodies.end(), [&](const BodySpec& b) {
        return b.name == o.orbited_body && b.kind == BodySpec::Kind::gas;
      }))
    outcomes.fail("orbiting_mass",
                  fmt::format("expected the name of the gas body that is the planet, got \"{}\"",
                              elide(o.orbited_body, 100)));
  o.escaping_mass = outcomes.boolean("escaping_mass", false);
  o.sink_mass = outcomes.boolean("sink_mass", false);
  o.central_density = outcomes.boolean("central_density", false);
  outcomes.finish();
  return o;
}

// [domain]: open space, or a periodic box of sides `box` whose lowest corner is `origin`
// (default: the box centred on the scene's origin), in the scene's length unit. box and origin
// are read whether or not the box is periodic, so that --set domain.periodic=true works on any
// scene that names them. Refused with it: gravity (no Ewald summation), point masses (they act
// by gravity), a collision course (set by a two-body orbit under gravity), and a gas body that
// does not fit inside the box (its particles would overlap their own images).
void read_domain(TableReader domain, Scene& s) {
  const Units& u = s.units;
  Domain& d = s.physics.domain;
  d.periodic = domain.boolean("periodic", false);
  const Vec3 box = domain.vector3("box", Vec3::Zero());
  if (domain.has("box") && !(box.array() > 0).all())
    domain.fail("box", "expected three side lengths > 0");
  const Vec3 origin = domain.vector3("origin", -0.5 * box);
  if (!d.periodic) {  // open space: box and origin mean nothing, and stay Domain's defaults
    domain.finish();
    return;
  }
  d.box = box * u.length;
  d.origin = origin * u.length;
  if (!domain.has("box"))
    domain.fail("box",
                fmt::format("missing; expected three side lengths > 0 ({}) for periodic = true",
                            u.length_name));
  if (!d.box.allFinite()) domain.fail("box", "expected sides that are finite in metres");
  if (!d.origin.allFinite()) domain.fail("origin", "expected a corner that is finite in metres");
  if (s.physics.gravity.enabled)
    domain.fail("periodic",
                "gravity in a periodic box needs Ewald summation, which sphlab does not have: "
                "set physics.gravity.enabled = false");
  for (const BodySpec& b : s.bodies) {
    if (b.kind == BodySpec::Kind::point_mass)
      domain.fail("periodic", fmt::format("a periodic box cannot hold the point mass '{}' "
                                          "(bodies.{}): point masses act by gravity, which a "
                                          "periodic box cannot have",
                                          b.name, b.name));
    if (b.kind == BodySpec::Kind::region) continue;  // check_regions: by its corners
    const Vec3 low = b.position.array() - b.radius, high = b.position.array() + b.radius;
    if ((low.array() < d.origin.array()).any() || (high.array() > (d.origin + d.box).array()).any())
      domain.fail("box",
                  fmt::format("body '{}' (centre [{:g}, {:g}, {:g}], radius {:g} {}) "
                              "does not fit inside the box [{:g}, {:g}, {:g}] + "
                              "[{:g}, {:g}, {:g}]",
                              b.name, b.position.x() / u.length, b.position.y() / u.length,
                              b.position.z() / u.length, b.radius / u.length, u.length_name,
                              origin.x(), origin.y(), origin.z(), box.x(), box.y(), box.z()));
  }
  if (s.collision)
    domain.fail("periodic",
                "a collision course is set by a two-body orbit under gravity, which "
                "a periodic box cannot have: remove [collision]");
  domain.finish();
}

}  // namespace

// A reader that needs another table's values comes after it; of several problems in a file, the
// first one met is reported.
namespace {

Scene scene_from(toml::table root, const std::filesystem::path& file,
                 const std::vector<std::string>& overrides, std::vector<SchemaKey>* schema) {
  for (const auto& assignment : overrides) apply_override(root, assignment, file);
  std::ostringstream resolved;
  resolved << root;

  auto source = std::make_shared<TableReader::Source>(TableReader::Source{file, overrides, schema});
  TableReader top(&root, "", source);
  Scene s;
  s.file = file;
  s.resolved_toml = resolved.str();
  s.title = top.text("title", file.stem().string());
  top.text("description", "");
  s.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0, std::numeric_limits<std::int64_t>::max()));
  s.centre_of_mass_frame = top.boolean("centre_of_mass_frame", true);
  s.units = read_units(top.table("units"));
  read_time(top.table("time"), s);
  read_output(top.table("output"), s);

  TableReader resolution = top.table("resolution");
  read_resolution(resolution, s);
  TableReader bodies_table = top.table("bodies");
  s.bodies = read_bodies(bodies_table, s.units);
  share_particles(s, resolution);
  resolution.finish();

  read_physics(top.table("physics"), s);
  resolve_region_energies(s, bodies_table);
  check_gas_energies(s, bodies_table);
  read_integrator(top.table("integrator"), s);
  read_sinks(top.table("sinks"), s);
  add_circular_orbits(s.bodies, bodies_table, s.physics.gravity.G);
  if (top.has("collision")) s.collision = read_collision(top.table("collision"), s);
  read_domain(top.table("domain"), s);
  check_regions(s, bodies_table);
  s.cache_relaxed_bodies = top.boolean("cache_relaxed_bodies", true);
  s.camera = read_camera(top.table("camera"), s);
  read_render(top.table("render"), s);
  s.outcomes = read_outcomes(top.table("outcomes"), s);

  top.finish();
  check_physical_limits(s);
  return s;
}

}  // namespace

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return scene_from(parse_scene_file(file), file, overrides, nullptr);
}

Scene load_scene_text(const std::filesystem::path& file, std::string_view text,
                      const std::vector<std::string>& overrides) {
  return scene_from(parse_scene_text(file, text), file, overrides, nullptr);
}

std::vector<SchemaKey> scene_schema(const std::filesystem::path& file,
                                    const std::vector<std::string>& overrides) {
  std::vector<SchemaKey> schema;
  scene_from(parse_scene_file(file), file, overrides, &schema);
  return schema;
}

}  // namespace sphlab
