#include "sim/io/snapshot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "common/partial_file.hpp"
#include "sim/kernels/kernel_choice.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab::io {

namespace {

using hdf5::Reader;
using hdf5::Writer;

// ---------------------------------------------------------------------------------------------
// What each dataset holds: its name as SWIFT's readers know it, its units as powers of mass,
// length and time (SI in the file; /Units converts them to cgs), and a description.

struct Dimensions {
  int mass = 0, length = 0, time = 0;
};
constexpr Dimensions dimensionless{};
constexpr Dimensions length{0, 1, 0};
constexpr Dimensions speed{0, 1, -1};
constexpr Dimensions mass{1, 0, 0};
constexpr Dimensions density{1, -3, 0};
constexpr Dimensions specific_energy{0, 2, -2};
constexpr Dimensions pressure{1, -1, -2};
constexpr Dimensions angular_momentum{1, 2, -1};

// The SI base units in cgs: what /Units records, so that yt and swiftsimio see kilograms and
// metres as 1000 g and 100 cm.
constexpr double kilogram_in_grams = 1000;
constexpr double metre_in_centimetres = 100;
constexpr double second_in_seconds = 1;

template <class Group, class Member>
struct Field {
  const char* name;
  Dimensions units;
  const char* description;
  Member Group::*member;
  bool optional = false;  // written only when it has values
};

template <class Group, class Member>
constexpr Field<Group, Member> field(const char* name, Dimensions units, const char* description,
                                     Member Group::*member, bool optional = false) {
  return {name, units, description, member, optional};
}

constexpr auto gas_fields = std::make_tuple(
    field("Coordinates", length,
          "Positions of the particles in the box [0, BoxSize]: the simulation's positions plus "
          "Header/Shift",
          &GasSnapshot::position),
    field("Velocities", speed, "Velocities of the particles", &GasSnapshot::velocity),
    field("Masses", mass, "Masses of the particles", &GasSnapshot::mass),
    field("SmoothingLength", length,
          "Smoothing lengths: the kernel's support radius h (thesis eq. 22), beyond which the "
          "kernel is zero; see /HydroScheme",
          &GasSnapshot::smoothing_length),
    field("Density", density, "SPH densities (thesis eq. 7)", &GasSnapshot::density),
    field("InternalEnergy", specific_energy, "Specific internal energies",
          &GasSnapshot::internal_energy),
    field("Pressure", pressure, "Pressures from the equation of state", &GasSnapshot::pressure),
    field("ParticleIDs", dimensionless,
          "Unique identifiers, kept by each particle through the whole run",
          &GasSnapshot::id),
    field("BodyIndex", dimensionless,
          "The body each particle was made with: the index of its [bodies.NAME] table in the "
          "scene (/Parameters)",
          &GasSnapshot::body),
    field("TimeBin", dimensionless,
          "Block time-step bin: the particle steps the block cycle divided by 2^TimeBin",
          &GasSnapshot::time_bin, true));

constexpr auto point_fields = std::make_tuple(
    field("Coordinates", length,
          "Positions of the point masses and sinks in the box, as the gas's",
          &PointSnapshot::position),
    field("Velocities", speed, "Velocities", &PointSnapshot::velocity),
    field("Masses", mass, "Masses, gas absorbed included", &PointSnapshot::mass),
    field("ParticleIDs", dimensionless,
          "Unique identifiers, after every gas particle's, in the order the points were made",
          &PointSnapshot::id),
    field("Radius", length, "Physical radius (a planet's surface; 0 for a sink)",
          &PointSnapshot::radius),
    field("AccretionRadius", length, "Gas inside this radius is absorbed; 0: none",
          &PointSnapshot::accretion_radius),
    field("Softening", length, "Plummer softening length of its gravity",
          &PointSnapshot::softening),
    field("Spin", angular_momentum, "Angular momentum absorbed about its own centre",
          &PointSnapshot::spin),
    field("BodyIndex", dimensionless, "The scene body it was made from (sinks: the gas body's)",
          &PointSnapshot::body),
    field("Sink", dimensionless, "1: a sink formed from collapsing gas (thesis section 7.3)",
          &PointSnapshot::sink),
    field("Fixed", dimensionless, "1: an external potential that does not move",
          &PointSnapshot::fixed));

template <class Fields, class Fn>
void for_each_field(const Fields& fields, Fn&& fn) {
  std::apply([&](const auto&... f) { (fn(f), ...); }, fields);
}

// Element type and columns of a field's array: Vec3 arrays are written as N x 3 doubles.
template <class T>
struct Layout {
  using element = T;
  static constexpr std::size_t columns = 1;
};
template <>
struct Layout<Vec3> {
  using element = double;
  static constexpr std::size_t columns = 3;
};
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as dense triples");

template <class T>
std::span<const typename Layout<T>::element> elements(const std::vector<T>& values) {
  using E = typename Layout<T>::element;
  return {reinterpret_cast<const E*>(values.data()), values.size() * Layout<T>::columns};
}
template <class T>
std::span<typename Layout<T>::element> elements(std::vector<T>& values) {
  using E = typename Layout<T>::element;
  return {reinterpret_cast<E*>(values.data()), values.size() * Layout<T>::columns};
}

// XDMF's name for an element type, with its size in bytes.
template <class T>
std::pair<const char*, int> xdmf_number_type() {
  if constexpr (std::is_floating_point_v<T>) return {"Float", sizeof(T)};
  else return {sizeof(T) == 1 ? "UChar" : "UInt", sizeof(T)};
}

// ---------------------------------------------------------------------------------------------
// Writing.

std::string cgs_expression(Dimensions units) {
  std::string symbols, cgs;
  const auto add = [&](int power, const char* symbol, const char* unit) {
    if (power == 0) return;
    const std::string exponent = power == 1 ? "" : fmt::format("^{}", power);
    symbols += fmt::format("{}{}{}", symbols.empty() ? "" : " ", symbol, exponent);
    cgs += fmt::format("{}{}{}", cgs.empty() ? "" : " ", unit, exponent);
  };
  add(units.mass, "U_M", "g");
  add(units.length, "U_L", "cm");
  add(units.time, "U_t", "s");
  if (symbols.empty()) return "[ - ]";
  return fmt::format("{} [ {} ]", symbols, cgs);
}

// The attributes swiftsimio reads to give each array its units.
void unit_attributes(Writer& out, hid_t dataset, Dimensions units, const char* description) {
  out.attribute<float>(dataset, "U_M exponent", static_cast<float>(units.mass));
  out.attribute<float>(dataset, "U_L exponent", static_cast<float>(units.length));
  out.attribute<float>(dataset, "U_t exponent", static_cast<float>(units.time));
  out.attribute<float>(dataset, "U_I exponent", 0.0f);
  out.attribute<float>(dataset, "U_T exponent", 0.0f);
  out.attribute<float>(dataset, "a-scale exponent", 0.0f);
  out.attribute<float>(dataset, "h-scale exponent", 0.0f);
  const double to_cgs = std::pow(kilogram_in_grams, units.mass) *
                        std::pow(metre_in_centimetres, units.length) *
                        std::pow(second_in_seconds, units.time);
  out.attribute<double>(dataset, "Conversion factor to CGS (not including cosmological corrections)",
                        to_cgs);
  out.attribute<double>(dataset, "Conversion factor to physical CGS (including cosmological corrections)",
                        to_cgs);
  out.string_attribute(dataset, "Expression for physical CGS units", cgs_expression(units));
  out.string_attribute(dataset, "Description", description);
}

template <class Group, class Fields>
void write_particles(Writer& out, const char* group_name, const Group& particles,
                     const Fields& fields) {
  const hid_t group = out.group(group_name);
  for_each_field(fields, [&](const auto& f) {
    const auto& values = particles.*f.member;
    if (f.optional && values.empty()) return;
    using T = typename std::decay_t<decltype(values)>::value_type;
    const hid_t dataset = out.dataset(group, f.name, elements(values), Layout<T>::columns);
    unit_attributes(out, dataset, f.units, f.description);
  });
}

void scheme_group(Writer& out, const char* name, const std::vector<SchemeEntry>& entries) {
  const hid_t group = out.group(name);
  for (const SchemeEntry& entry : entries) {
    if (const double* number = std::get_if<double>(&entry.value))
      out.attribute<double>(group, entry.name, *number);
    else
      out.string_attribute(group, entry.name, std::get<std::string>(entry.value));
  }
}

// GADGET's six particle types: 0 gas, 5 (SWIFT's black holes) our point masses and sinks.
std::array<std::uint64_t, 6> counts_by_type(const Snapshot& s) {
  return {s.gas.size(), 0, 0, 0, 0, s.points.size()};
}

void write_header(Writer& out, const Snapshot& s) {
  const hid_t header = out.group("/Header");
  out.attribute<double>(header, "BoxSize", std::span<const double>(s.box_size.data(), 3));
  out.attribute<double>(header, "Shift", std::span<const double>(s.shift.data(), 3));
  // yt chooses its SWIFT reader by this fixed-length string; the code that wrote the file is
  // named in RunName and /Code.
  out.string_attribute(header, "Code", "SWIFT");
  out.string_attribute(header, "RunName", fmt::format("{} ({})", s.run_name, s.code));
  out.attribute<double>(header, "Time", s.time);
  out.attribute<double>(header, "Redshift", 0.0);
  out.attribute<double>(header, "Scale-factor", 1.0);
  out.attribute<std::int32_t>(header, "Dimension", 3);
  const std::array<std::uint64_t, 6> counts = counts_by_type(s);
  std::array<std::int64_t, 6> this_file{};
  std::array<std::uint32_t, 6> low{}, high{};
  for (std::size_t t = 0; t < counts.size(); ++t) {
    this_file[t] = static_cast<std::int64_t>(counts[t]);
    low[t] = static_cast<std::uint32_t>(counts[t] & 0xffffffffu);
    high[t] = static_cast<std::uint32_t>(counts[t] >> 32);
  }
  out.attribute<std::int64_t>(header, "NumPart_ThisFile", this_file);
  out.attribute<std::uint32_t>(header, "NumPart_Total", low);
  out.attribute<std::uint32_t>(header, "NumPart_Total_HighWord", high);
  // Every particle carries its own mass (no per-type mass).
  out.attribute<double>(header, "MassTable", std::array<double, 6>{});
  // The thermal variable is the internal energy, not the entropy.
  out.attribute<std::uint32_t>(header, "Flag_Entropy_ICs", std::array<std::uint32_t, 6>{});
  out.attribute<std::int32_t>(header, "NumFilesPerSnapshot", 1);
}

void write_units(Writer& out, const char* name) {
  const hid_t units = out.group(name);
  out.attribute<double>(units, "Unit mass in cgs (U_M)", kilogram_in_grams);
  out.attribute<double>(units, "Unit length in cgs (U_L)", metre_in_centimetres);
  out.attribute<double>(units, "Unit time in cgs (U_t)", second_in_seconds);
  out.attribute<double>(units, "Unit current in cgs (U_I)", 1.0);
  out.attribute<double>(units, "Unit temperature in cgs (U_T)", 1.0);
}

void write_hdf5(const std::filesystem::path& file, const Snapshot& s) {
  Writer out(file);
  write_header(out, s);
  const hid_t code = out.group("/Code");
  out.string_attribute(code, "Code", "sphlab");
  out.string_attribute(code, "Version", s.code);
  write_units(out, "/Units");
  write_units(out, "/InternalCodeUnits");
  out.attribute<std::int32_t>(out.group("/Cosmology"), "Cosmological run", 0);
  out.attribute<std::int32_t>(out.group("/Policy"), "cosmological integration", 0);
  out.attribute<std::int32_t>(out.group("/RuntimePars"), "PeriodicBoundariesOn",
                              s.periodic ? 1 : 0);
  const hid_t parameters = out.group("/Parameters");
  out.string_attribute(parameters, "Scene title", s.run_name);
  out.string_attribute(parameters, "Scene file", s.scene_file);
  out.string_attribute(parameters, "Scene (TOML)", s.scene_toml);
  out.group("/SubgridScheme");  // yt reads it, empty or not
  scheme_group(out, "/HydroScheme", s.hydro_scheme);
  scheme_group(out, "/GravityScheme", s.gravity_scheme);
  write_particles(out, "/PartType0", s.gas, gas_fields);
  // Like SWIFT, a type without particles has no group.
  if (s.points.size() > 0) write_particles(out, "/PartType5", s.points, point_fields);
  out.close();
}

// ParaView's route in: one Polyvertex grid per particle type, pointing into the HDF5 file.
template <class Group, class Fields>
void xdmf_grid(std::ostringstream& xml, const std::string& hdf5_name, const char* type,
               const Group& particles, const Fields& fields) {
  const std::size_t n = particles.size();
  if (n == 0) return;
  xml << fmt::format("  <Grid Name=\"{}\" GridType=\"Uniform\">\n", type);
  xml << fmt::format("   <Topology TopologyType=\"Polyvertex\" Dimensions=\"{}\"/>\n", n);
  for_each_field(fields, [&](const auto& f) {
    const auto& values = particles.*f.member;
    if (f.optional && values.empty()) return;
    using T = typename std::decay_t<decltype(values)>::value_type;
    const auto [number_type, precision] = xdmf_number_type<typename Layout<T>::element>();
    const bool vector = Layout<T>::columns == 3;
    const std::string dims = vector ? fmt::format("{} 3", n) : fmt::format("{}", n);
    const std::string item = fmt::format(
        "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/{}/{}"
        "</DataItem>",
        dims, number_type, precision, hdf5_name, type, f.name);
    if (std::string_view(f.name) == "Coordinates")
      xml << "   <Geometry GeometryType=\"XYZ\">" << item << "</Geometry>\n";
    else
      xml << fmt::format("   <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">{}"
                         "</Attribute>\n",
                         f.name, vector ? "Vector" : "Scalar", item);
  });
  xml << "  </Grid>\n";
}

std::string xdmf_text(const std::string& hdf5_name, const Snapshot& s) {
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
         "<Xdmf xmlns:xi=\"http://www.w3.org/2003/XInclude\" Version=\"2.1\">\n<Domain>\n";
  xml << " <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
  xml << fmt::format("  <Time Type=\"Single\" Value=\"{}\"/>\n", s.time);
  xdmf_grid(xml, hdf5_name, "PartType0", s.gas, gas_fields);
  xdmf_grid(xml, hdf5_name, "PartType5", s.points, point_fields);
  xml << " </Grid>\n</Domain>\n</Xdmf>\n";
  return xml.str();
}

// ---------------------------------------------------------------------------------------------
// Reading.

template <class Group, class Fields>
void read_particles(const Reader& in, const std::string& group_name, std::size_t n, Group& particles,
                    const Fields& fields) {
  for_each_field(fields, [&](const auto& f) {
    auto& values = particles.*f.member;
    const std::string path = group_name + "/" + f.name;
    if (f.optional && !in.has(path)) return;
    using T = typename std::decay_t<decltype(values)>::value_type;
    using E = typename Layout<T>::element;
    const std::vector<E> read = in.dataset<E>(path, n, Layout<T>::columns);
    values.resize(n);
    std::copy(read.begin(), read.end(), elements(values).begin());
  });
}

std::vector<SchemeEntry> read_scheme(const Reader& in, const char* group) {
  std::vector<SchemeEntry> entries;
  for (auto& [name, value] : in.attributes(group)) entries.push_back({name, std::move(value)});
  return entries;
}

// ---------------------------------------------------------------------------------------------
// The physics, described for the scheme groups.

std::vector<SchemeEntry> describe_hydro(const PhysicsConfig& physics) {
  const HydroConfig& hydro = physics.hydro;
  std::vector<SchemeEntry> d{
      {"Scheme", std::string("SPH of Gronneflov (2010), Smoothed Particle Hydrodynamics for "
                             "astronomical model demonstration")},
      {"Enabled", hydro.enabled ? 1.0 : 0.0},
      {"Density kernel", std::string(kernels::kernel_name(hydro.kernels.density))},
      {"Gradient kernel", std::string(kernels::kernel_name(hydro.kernels.gradient))},
      {"Smoothing length convention",
       std::string("SmoothingLength is the kernel's support radius h (the thesis's h, eq. 22): "
                   "the kernel is zero beyond h and a pair interacts when r_ij <= max(h_i, h_j). "
                   "GADGET's h is the support radius too, and yt reads it so; SPLASH halves "
                   "GADGET's h to its own h (support 2h); swiftsimio multiplies the stored h by "
                   "the kernel's gamma (SWIFT stores H / gamma), so its images of these files "
                   "are smoothed more widely than the simulation was")},
      {"Kernel target N_ngb", hydro.smoothing.target_neighbours},
      {"Minimal smoothing length (m)", hydro.smoothing.h_min},
      {"Maximal smoothing length (m)", hydro.smoothing.h_max},
      {"Viscosity", std::string(hydro.viscosity_enabled
                                    ? "Monaghan artificial viscosity with alpha, beta and "
                                      "eta2 (thesis eq. 28-32)"
                                    : "none")},
      {"Viscosity alpha", hydro.viscosity.alpha},
      {"Viscosity beta", hydro.viscosity.beta},
      {"Viscosity eta2", hydro.viscosity.eta2},
      {"CFL parameter", physics.timestep.courant},
      {"Integrator", std::visit(
                         [](const auto& integrator) -> std::string {
                           using I = std::decay_t<decltype(integrator)>;
                           if constexpr (std::is_same_v<I, BeemanIntegrator>)
                             return "Beeman predictor-corrector, global steps (thesis eq. 60)";
                           else
                             return integrator.block ? "kick-drift-kick leapfrog, block steps"
                                                     : "kick-drift-kick leapfrog, global steps";
                         },
                         physics.integrator)}};
  const auto describe_eos = [&](std::string formula, std::vector<SchemeEntry> parameters) {
    d.push_back({"Equation of state", std::move(formula)});
    for (SchemeEntry& p : parameters) d.push_back(std::move(p));
  };
  std::visit(
      [&](const auto& e) {
        using E = std::decay_t<decltype(e)>;
        if constexpr (std::is_same_v<E, eos::Polytrope>)
          describe_eos("polytrope P = K rho^(1 + 1/n) (thesis eq. 35)",
              {{"Polytropic index n", e.n}, {"Polytropic constant K (SI)", e.K}});
        else if constexpr (std::is_same_v<E, eos::Isothermal>)
          describe_eos("isothermal P = c_s^2 rho (thesis eq. 36)", {{"Sound speed (m/s)", e.sound_speed}});
        else if constexpr (std::is_same_v<E, eos::Barotropic>)
          describe_eos("barotropic P = c_s^2 rho [1 + (rho / rho_crit)^(gamma - 1)] (Bate & Burkert 1997)",
              {{"Sound speed (m/s)", e.sound_speed},
               {"Critical density (kg/m^3)", e.critical_density},
               {"Adiabatic index", e.gamma}});
        else if constexpr (std::is_same_v<E, eos::IdealGas>)
          describe_eos("ideal gas P = (gamma - 1) rho u", {{"Adiabatic index", e.gamma}});
        else
          describe_eos("Wada & Kokubo P = (gamma - 1) rho u + C (n/3 + 1 - gamma) rho^(n/3 + 1) "
              "(thesis eq. 37)",
              {{"Adiabatic index", e.gamma}, {"C (SI)", e.C}, {"n", e.n}});
      },
      physics.eos);
  return d;
}

std::vector<SchemeEntry> describe_gravity(const PhysicsConfig& physics) {
  const GravityConfig& g = physics.gravity;
  return {{"Enabled", g.enabled ? 1.0 : 0.0},
          {"Method", std::string(gravity::method_name(g.method))},
          {"Softening", std::string("Plummer, one length for every pair (thesis section 6.1)")},
          {"Softening length (m)", g.softening},
          {"Gravitational constant (SI)", g.G}};
}

// Half the side of the box centred on the simulation's origin that holds every particle with
// its smoothing length (every point with its radii): a power of two in metres, so that a series
// of snapshots keeps one box until the particles spread twice as far.
double half_box(const Simulation& sim) {
  double extent = 0;
  const Particles& gas = sim.gas();
  for (std::size_t i = 0; i < gas.size(); ++i)
    extent = std::max(extent, gas.position[i].cwiseAbs().maxCoeff() + gas.smoothing_length[i]);
  for (const PointMass& p : sim.points())
    extent = std::max(extent, p.position.cwiseAbs().maxCoeff() + std::max(p.radius, p.accretion_radius));
  if (!(extent > 0) || !std::isfinite(extent)) return 1.0;
  return std::ldexp(1.0, std::ilogb(extent) + 1);  // strictly above the extent
}

}  // namespace

Snapshot take_snapshot(const Simulation& sim, const SnapshotRun& run) {
  Snapshot s;
  s.time = sim.time();
  if (const Domain& domain = sim.config().domain; domain.periodic) {
    s.periodic = true;
    s.shift = -domain.origin;
    s.box_size = domain.box;
  } else {
    const double half = half_box(sim);
    s.shift = Vec3::Constant(half);
    s.box_size = Vec3::Constant(2 * half);
  }
  s.run_name = run.run_name;
  s.scene_file = run.scene_file;
  s.scene_toml = run.scene_toml;
  s.code = "sphlab " SPHLAB_VERSION;
  s.hydro_scheme = describe_hydro(sim.config());
  s.gravity_scheme = describe_gravity(sim.config());

  const Particles& gas = sim.gas();
  const std::size_t n = gas.size();
  GasSnapshot& g = s.gas;
  g.position.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.position[i] = gas.position[i] + s.shift;
  g.velocity = gas.velocity;
  g.mass = gas.mass;
  g.smoothing_length = gas.smoothing_length;
  g.density = gas.density;
  g.internal_energy = gas.internal_energy;
  g.pressure = gas.pressure;
  g.id.assign(gas.id.begin(), gas.id.end());
  g.body = gas.body;
  const auto* leapfrog = std::get_if<LeapfrogIntegrator>(&sim.config().integrator);
  if (leapfrog != nullptr && leapfrog->block) g.time_bin = gas.time_bin;

  PointSnapshot& p = s.points;
  for (std::size_t k = 0; k < sim.points().size(); ++k) {
    const PointMass& point = sim.points()[k];
    p.position.push_back(point.position + s.shift);
    p.velocity.push_back(point.velocity);
    p.spin.push_back(point.spin);
    p.mass.push_back(point.mass);
    p.radius.push_back(point.radius);
    p.accretion_radius.push_back(point.accretion_radius);
    p.softening.push_back(point.softening);
    p.id.push_back(run.point_id_base + k);
    p.body.push_back(point.body);
    p.sink.push_back(point.sink ? 1 : 0);
    p.fixed.push_back(point.fixed ? 1 : 0);
  }
  return s;
}

std::filesystem::path xdmf_path_for(const std::filesystem::path& snapshot) {
  std::filesystem::path xdmf = snapshot;
  return xdmf.replace_extension(".xmf");
}

void write_snapshot(const std::filesystem::path& file, const Snapshot& snapshot) {
  PartialFile partial(file);
  write_hdf5(partial.path(), snapshot);
  partial.publish();
  try {
    write_file_atomically(xdmf_path_for(file), xdmf_text(file.filename().string(), snapshot));
  } catch (const std::runtime_error& error) {
    throw SnapshotError(error.what());
  }
}

Snapshot read_snapshot(const std::filesystem::path& file) {
  const Reader in(file);
  if (!in.has("/Header") || !in.has_attribute("/Code", "Code") ||
      in.string_attribute("/Code", "Code") != "sphlab")
    in.fail("not a sphlab snapshot (expected /Header and a /Code group naming sphlab)");
  Snapshot s;
  const std::vector<std::int64_t> counts = in.attribute<std::int64_t>("/Header", "NumPart_ThisFile", 6);
  for (std::size_t t = 0; t < counts.size(); ++t)
    if (counts[t] < 0 || (t != 0 && t != 5 && counts[t] != 0))
      in.fail(fmt::format("Header/NumPart_ThisFile[{}] is {}, expected gas (type 0) and point "
                          "masses (type 5) only",
                          t, counts[t]));
  s.time = in.scalar_attribute<double>("/Header", "Time");
  const std::vector<double> box = in.attribute<double>("/Header", "BoxSize", 3);
  const std::vector<double> shift = in.attribute<double>("/Header", "Shift", 3);
  s.box_size = Vec3(box[0], box[1], box[2]);
  s.shift = Vec3(shift[0], shift[1], shift[2]);
  s.code = in.string_attribute("/Code", "Version");
  s.run_name = in.string_attribute("/Parameters", "Scene title");
  s.scene_file = in.string_attribute("/Parameters", "Scene file");
  s.scene_toml = in.string_attribute("/Parameters", "Scene (TOML)");
  s.hydro_scheme = read_scheme(in, "/HydroScheme");
  s.gravity_scheme = read_scheme(in, "/GravityScheme");
  read_particles(in, "/PartType0", static_cast<std::size_t>(counts[0]), s.gas, gas_fields);
  if (counts[5] > 0)
    read_particles(in, "/PartType5", static_cast<std::size_t>(counts[5]), s.points, point_fields);
  return s;
}

}  // namespace sphlab::io
