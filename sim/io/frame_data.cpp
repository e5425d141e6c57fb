#include "sim/io/frame_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <span>

#include "common/partial_file.hpp"
#include "sim/io/hdf5.hpp"

namespace sphlab::io {

namespace {

using hdf5::Reader;
using hdf5::Writer;

// Written into every file, so that a reader tells frame data from any other HDF5 file and from
// a later layout it does not know.
constexpr const char* format_name = "sphlab frame data";
constexpr const char* run_format_name = "sphlab frame data run";
constexpr std::int32_t format_version = 1;
constexpr const char* expected_frame = "a frame-data file written by sphlab run";
constexpr const char* expected_run = "a frame-data run record written by sphlab run";

template <class T, std::size_t N>
std::span<const T> flat(const std::vector<std::array<T, N>>& values) {
  return {values.empty() ? nullptr : values.front().data(), values.size() * N};
}

template <class T, std::size_t N>
std::vector<std::array<T, N>> unflat(const std::vector<T>& values) {
  std::vector<std::array<T, N>> out(values.size() / N);
  for (std::size_t i = 0; i < out.size(); ++i)
    std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(N * i), N, out[i].begin());
  return out;
}

template <class T>
std::span<const T> one(const T& value) {
  return {&value, 1};
}

// ---------------------------------------------------------------------------------------------
// Writing one frame.

void write_camera(Writer& out, const render::Camera& camera) {
  const hid_t group = out.group("/Camera");
  out.attribute<double>(group, "Position", camera.position);
  out.attribute<double>(group, "Target", camera.target);
  out.attribute<double>(group, "Up", camera.up);
  out.attribute<double>(group, "VerticalFieldOfViewDegrees", camera.vertical_fov_deg);
}

const std::vector<float>& quantity(const FrameRecord& r, const std::string& name) {
  if (name == "internal_energy") return r.internal_energy;
  if (name == "speed") return r.speed;
  return r.density;
}

std::string dataset_name(const std::string& quantity_name) {
  if (quantity_name == "internal_energy") return "InternalEnergy";
  if (quantity_name == "speed") return "Speed";
  return "Density";
}

void write_particles(Writer& out, const FrameRecord& r) {
  const render::FrameView& v = r.view;
  const hid_t group = out.group("/Particles");
  out.dataset<float>(group, "Position", v.position, 3);
  out.dataset<float>(group, "SmoothingLength", v.smoothing_length);
  out.dataset<float>(group, "Mass", v.mass);
  out.dataset<std::uint16_t>(group, "Body", v.body);
  out.dataset<std::uint32_t>(group, "ParticleID", v.id);
  out.dataset<float>(group, "Density", r.density);
  out.dataset<float>(group, "InternalEnergy", r.internal_energy);
  out.dataset<float>(group, "Speed", r.speed);
  // The colour the movie used is one of the quantities: a second name for it costs nothing.
  // (A view whose scalar is none of them gets a dataset of its own.)
  const std::vector<float>& chosen = quantity(r, r.scalar_quantity);
  if (std::equal(v.scalar.begin(), v.scalar.end(), chosen.begin(), chosen.end(),
                 [](float a, float b) { return std::bit_cast<std::uint32_t>(a) ==
                                               std::bit_cast<std::uint32_t>(b); }))
    out.link(group, dataset_name(r.scalar_quantity), "Scalar");
  else
    out.dataset<float>(group, "Scalar", v.scalar);
}

void write_markers(Writer& out, const FrameRecord& r) {
  std::vector<std::array<double, 3>> position;
  std::vector<double> radius;
  std::vector<std::array<float, 3>> colour;
  std::vector<std::uint8_t> glow;
  for (const render::Marker& m : r.view.markers) {
    position.push_back(m.position);
    radius.push_back(m.radius);
    colour.push_back(m.colour);
    glow.push_back(m.glow ? 1 : 0);
  }
  const hid_t group = out.group("/Markers");
  out.dataset<double>(group, "Position", flat(position), 3);
  out.dataset<double>(group, "Radius", radius);
  out.dataset<float>(group, "Colour", flat(colour), 3);
  out.dataset<std::uint8_t>(group, "Glow", glow);
  out.dataset<std::uint16_t>(group, "Body", r.marker_body);
}

void write_circles(Writer& out, const render::FrameView& v) {
  std::vector<std::array<double, 3>> centre, normal;
  std::vector<double> radius;
  std::vector<std::array<float, 3>> colour;
  for (const render::DashedCircle& c : v.circles) {
    centre.push_back(c.centre);
    normal.push_back(c.normal);
    radius.push_back(c.radius);
    colour.push_back(c.colour);
  }
  const hid_t group = out.group("/Circles");
  out.dataset<double>(group, "Centre", flat(centre), 3);
  out.dataset<double>(group, "Radius", radius);
  out.dataset<double>(group, "Normal", flat(normal), 3);
  out.dataset<float>(group, "Colour", flat(colour), 3);
}

void write_bodies(Writer& out, const FrameRecord& r) {
  const hid_t group = out.group("/Bodies");
  out.dataset<float>(group, "Colour", flat(r.view.body_colours), 3);
  out.dataset<double>(group, "CentreOfMass", flat(r.body_centre), 3);
  out.dataset<double>(group, "Mass", r.body_mass);
}

// The arrays must agree before anything is written: a reader refuses what does not.
void check_record(const std::filesystem::path& file, const FrameRecord& r) {
  const std::size_t n = r.view.size();
  const bool particles_agree = r.view.position.size() == 3 * n && r.view.scalar.size() == n &&
                               r.view.mass.size() == n && r.view.body.size() == n &&
                               r.view.id.size() == n && r.density.size() == n &&
                               r.internal_energy.size() == n && r.speed.size() == n;
  const std::size_t bodies = r.view.body_colours.size();
  if (!particles_agree || r.marker_body.size() != r.view.markers.size() ||
      r.body_centre.size() != bodies || r.body_mass.size() != bodies)
    throw FrameDataError(fmt::format("{}: cannot write a frame whose arrays differ in length",
                                     file.string()));
}

void write_hdf5(const std::filesystem::path& file, const FrameRecord& r) {
  Writer out(file);
  const hid_t header = out.group("/Header");
  out.string_attribute(header, "Format", format_name);
  out.attribute<std::int32_t>(header, "FormatVersion", format_version);
  out.string_attribute(header, "Code", "sphlab " SPHLAB_VERSION);
  out.attribute<double>(header, "Time", r.view.time);
  out.attribute<std::uint64_t>(header, "Particles", r.view.size());
  out.attribute<std::uint64_t>(header, "Markers", r.view.markers.size());
  out.attribute<std::uint64_t>(header, "Circles", r.view.circles.size());
  out.attribute<std::uint64_t>(header, "Bodies", r.view.body_colours.size());
  out.string_attribute(header, "ScalarQuantity", r.scalar_quantity);
  write_camera(out, r.view.camera);
  write_particles(out, r);
  write_markers(out, r);
  write_circles(out, r.view);
  write_bodies(out, r);
  out.close();
}

// ---------------------------------------------------------------------------------------------
// Reading one frame.

void check_format(const Reader& in, const char* name) {
  if (!in.has_attribute("/Header", "Format") || in.string_attribute("/Header", "Format") != name)
    in.fail(fmt::format("not {} (expected /Header with Format = \"{}\")",
                        name == format_name ? expected_frame : expected_run, name));
  const auto version = in.scalar_attribute<std::int32_t>("/Header", "FormatVersion");
  if (version != format_version)
    in.fail(fmt::format("format version {}, expected {} (written by another sphlab version)",
                        version, format_version));
}

std::size_t count(const Reader& in, const char* name) {
  const auto value = in.scalar_attribute<std::uint64_t>("/Header", name);
  // A count no file of this size could hold is damage, not a request for that much memory.
  if (value > (std::uint64_t{1} << 40)) in.fail(fmt::format("Header/{} = {} is not a count", name, value));
  return static_cast<std::size_t>(value);
}

template <class T>
void require_finite(const Reader& in, const std::string& what, std::span<const T> values) {
  const auto bad = std::find_if(values.begin(), values.end(), [](T x) { return !std::isfinite(x); });
  if (bad != values.end())
    in.fail(fmt::format("{} holds a non-finite value at index {}", what, bad - values.begin()));
}

template <class T>
std::vector<T> finite_dataset(const Reader& in, const std::string& path, std::size_t rows,
                              std::size_t columns = 1) {
  std::vector<T> values = in.dataset<T>(path, rows, columns);
  require_finite<T>(in, path, values);
  return values;
}

render::Camera read_camera(const Reader& in) {
  render::Camera c;
  const auto vector = [&](const char* name) {
    const std::vector<double> v = in.attribute<double>("/Camera", name, 3);
    require_finite<double>(in, fmt::format("Camera/{}", name), v);
    return std::array<double, 3>{v[0], v[1], v[2]};
  };
  c.position = vector("Position");
  c.target = vector("Target");
  c.up = vector("Up");
  c.vertical_fov_deg = in.scalar_attribute<double>("/Camera", "VerticalFieldOfViewDegrees");
  if (!(c.vertical_fov_deg > 0 && c.vertical_fov_deg < 180))
    in.fail(fmt::format("Camera/VerticalFieldOfViewDegrees = {}, expected (0, 180)", c.vertical_fov_deg));
  return c;
}

void read_particles(const Reader& in, std::size_t n, FrameRecord& r) {
  render::FrameView& v = r.view;
  v.position = finite_dataset<float>(in, "/Particles/Position", n, 3);
  v.smoothing_length = finite_dataset<float>(in, "/Particles/SmoothingLength", n);
  v.mass = finite_dataset<float>(in, "/Particles/Mass", n);
  v.body = in.dataset<std::uint16_t>("/Particles/Body", n);
  v.id = in.dataset<std::uint32_t>("/Particles/ParticleID", n);
  r.density = finite_dataset<float>(in, "/Particles/Density", n);
  r.internal_energy = finite_dataset<float>(in, "/Particles/InternalEnergy", n);
  r.speed = finite_dataset<float>(in, "/Particles/Speed", n);
  v.scalar = finite_dataset<float>(in, "/Particles/Scalar", n);
}

void read_markers(const Reader& in, std::size_t m, FrameRecord& r) {
  const auto position = unflat<double, 3>(finite_dataset<double>(in, "/Markers/Position", m, 3));
  const auto radius = finite_dataset<double>(in, "/Markers/Radius", m);
  const auto colour = unflat<float, 3>(finite_dataset<float>(in, "/Markers/Colour", m, 3));
  const auto glow = in.dataset<std::uint8_t>("/Markers/Glow", m);
  r.marker_body = in.dataset<std::uint16_t>("/Markers/Body", m);
  for (std::size_t k = 0; k < m; ++k)
    r.view.markers.push_back({position[k], radius[k], colour[k], glow[k] != 0});
}

void read_circles(const Reader& in, std::size_t c, render::FrameView& v) {
  const auto centre = unflat<double, 3>(finite_dataset<double>(in, "/Circles/Centre", c, 3));
  const auto radius = finite_dataset<double>(in, "/Circles/Radius", c);
  const auto normal = unflat<double, 3>(finite_dataset<double>(in, "/Circles/Normal", c, 3));
  const auto colour = unflat<float, 3>(finite_dataset<float>(in, "/Circles/Colour", c, 3));
  for (std::size_t k = 0; k < c; ++k) v.circles.push_back({centre[k], radius[k], normal[k], colour[k]});
}

void read_bodies(const Reader& in, std::size_t b, std::vector<std::array<double, 3>>& centre,
                 std::vector<double>& mass) {
  centre = unflat<double, 3>(finite_dataset<double>(in, "/Bodies/CentreOfMass", b, 3));
  mass = finite_dataset<double>(in, "/Bodies/Mass", b);
}

// Indices the renderer would follow out of its arrays.
void check_indices(const Reader& in, const FrameRecord& r) {
  const std::size_t bodies = r.view.body_colours.size();
  const auto body = std::find_if(r.view.body.begin(), r.view.body.end(),
                                 [&](std::uint16_t b) { return b >= bodies; });
  if (body != r.view.body.end())
    in.fail(fmt::format("Particles/Body[{}] = {}, but there are {} bodies", body - r.view.body.begin(),
                        *body, bodies));
  const std::string& q = r.scalar_quantity;
  if (q != "density" && q != "internal_energy" && q != "speed")
    in.fail(fmt::format("Header/ScalarQuantity is \"{}\", expected density, internal_energy or speed", q));
}

// Runs `fn` on the opened file, turning the HDF5 layer's errors (which name the file) into
// FrameDataError.
template <class Fn>
auto reading(const std::filesystem::path& file, const char* expected, Fn&& fn) {
  try {
    const Reader in(file, expected);
    return fn(in);
  } catch (const SnapshotError& error) {  // hdf5::Reader's, naming the file
    throw FrameDataError(error.what());
  }
}

}  // namespace

void write_frame(const std::filesystem::path& file, const FrameRecord& record) {
  check_record(file, record);
  try {
    PartialFile partial(file);
    write_hdf5(partial.path(), record);
    partial.publish();
  } catch (const FrameDataError&) {
    throw;
  } catch (const std::runtime_error& error) {
    throw FrameDataError(fmt::format("{} ({})", error.what(), file.string()));
  }
}

FrameRecord read_frame(const std::filesystem::path& file) {
  return reading(file, expected_frame, [](const Reader& in) {
    check_format(in, format_name);
    FrameRecord r;
    r.view.time = in.scalar_attribute<double>("/Header", "Time");
    if (!std::isfinite(r.view.time)) in.fail("Header/Time is not finite");
    r.scalar_quantity = in.string_attribute("/Header", "ScalarQuantity");
    const std::size_t bodies = count(in, "Bodies");
    r.view.camera = read_camera(in);
    read_particles(in, count(in, "Particles"), r);
    read_markers(in, count(in, "Markers"), r);
    read_circles(in, count(in, "Circles"), r.view);
    r.view.body_colours = unflat<float, 3>(finite_dataset<float>(in, "/Bodies/Colour", bodies, 3));
    read_bodies(in, bodies, r.body_centre, r.body_mass);
    check_indices(in, r);
    return r;
  });
}

FrameBodies read_frame_bodies(const std::filesystem::path& file) {
  return reading(file, expected_frame, [](const Reader& in) {
    check_format(in, format_name);
    FrameBodies b;
    b.time = in.scalar_attribute<double>("/Header", "Time");
    if (!std::isfinite(b.time)) in.fail("Header/Time is not finite");
    read_bodies(in, count(in, "Bodies"), b.body_centre, b.body_mass);
    return b;
  });
}

std::filesystem::path frame_data_folder(const std::filesystem::path& run_folder) {
  return run_folder / "frame_data";
}

std::filesystem::path frame_path(const std::filesystem::path& run_folder, std::size_t index) {
  return frame_data_folder(run_folder) / fmt::format("frame_{:05d}.hdf5", index);
}

std::vector<std::filesystem::path> list_frames(const std::filesystem::path& run_folder) {
  std::vector<std::filesystem::path> frames;
  std::error_code error;
  for (std::filesystem::path next = frame_path(run_folder, 0);
       std::filesystem::is_regular_file(next, error); next = frame_path(run_folder, frames.size()))
    frames.push_back(next);
  return frames;
}

std::filesystem::path run_record_path(const std::filesystem::path& run_folder) {
  return frame_data_folder(run_folder) / "run.hdf5";
}

// ---------------------------------------------------------------------------------------------
// The run record: the scene and the movie's settings, as attributes of /Header and
// /RenderSettings (enumerations by their names).

namespace {

template <class Enum>
struct Names {
  Enum value;
  const char* name;
};
constexpr Names<render::ColourMode> mode_names[] = {
    {render::ColourMode::sprites, "sprites"}, {render::ColourMode::column_density, "column_density"}};
constexpr Names<render::ColourBy> colour_by_names[] = {{render::ColourBy::scalar, "scalar"},
                                                       {render::ColourBy::body, "body"}};
constexpr Names<render::ColourMap> map_names[] = {{render::ColourMap::hot, "hot"},
                                                  {render::ColourMap::viridis, "viridis"},
                                                  {render::ColourMap::inferno, "inferno"}};

template <class Enum, std::size_t N>
const char* name_of(const Names<Enum> (&names)[N], Enum value) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return names[0].name;
}

template <class Enum, std::size_t N>
Enum value_of(const Reader& in, const Names<Enum> (&names)[N], const char* attribute) {
  const std::string text = in.string_attribute("/RenderSettings", attribute);
  for (const auto& n : names)
    if (text == n.name) return n.value;
  in.fail(fmt::format("RenderSettings/{} is \"{}\", not a known value", attribute, text));
}

void write_settings(Writer& out, const render::RenderSettings& s) {
  const hid_t g = out.group("/RenderSettings");
  out.attribute<std::int32_t>(g, "width", s.width);
  out.attribute<std::int32_t>(g, "height", s.height);
  out.string_attribute(g, "mode", name_of(mode_names, s.mode));
  out.string_attribute(g, "colour_by", name_of(colour_by_names, s.colour_by));
  out.string_attribute(g, "colour.map", name_of(map_names, s.colour.map));
  out.attribute<double>(g, "colour.min", s.colour.min);
  out.attribute<double>(g, "colour.max", s.colour.max);
  out.attribute<std::int32_t>(g, "colour.logarithmic", s.colour.logarithmic);
  out.string_attribute(g, "column.map", name_of(map_names, s.column.map));
  out.attribute<std::int32_t>(g, "column.automatic", s.column.automatic);
  out.attribute<double>(g, "column.low_percentile", s.column.low_percentile);
  out.attribute<double>(g, "column.high_percentile", s.column.high_percentile);
  out.attribute<double>(g, "column.min", s.column.min);
  out.attribute<double>(g, "column.max", s.column.max);
  out.attribute<double>(g, "sprite_scale", s.sprite_scale);
  out.attribute<double>(g, "min_sprite_px", s.min_sprite_px);
  out.attribute<double>(g, "max_sprite_px", s.max_sprite_px);
  out.attribute<float>(g, "background", s.background);
  out.attribute<double>(g, "exposure", s.exposure);
  out.attribute<std::int32_t>(g, "overlay.time_label", s.overlay.time_label);
  out.attribute<std::int32_t>(g, "overlay.scale_bar", s.overlay.scale_bar);
  out.attribute<std::int32_t>(g, "overlay.colour_bar", s.overlay.colour_bar);
  out.string_attribute(g, "overlay.title", s.overlay.title);
  out.string_attribute(g, "overlay.colour_quantity", s.overlay.colour_quantity);
  out.string_attribute(g, "overlay.colour_units", s.overlay.colour_units);
  out.string_attribute(g, "overlay.font_path", s.overlay.font_path);
  out.attribute<std::int32_t>(g, "trail_frames", s.trail_frames);
  out.attribute<double>(g, "trail_opacity", s.trail_opacity);
  out.attribute<std::uint64_t>(g, "trail_max_particles", s.trail_max_particles);
}

render::RenderSettings read_settings(const Reader& in) {
  const char* g = "/RenderSettings";
  const auto number = [&](const char* name) {
    const double x = in.scalar_attribute<double>(g, name);
    if (!std::isfinite(x)) in.fail(fmt::format("RenderSettings/{} is not finite", name));
    return x;
  };
  const auto flag = [&](const char* name) { return in.scalar_attribute<std::int32_t>(g, name) != 0; };
  render::RenderSettings s;
  s.width = in.scalar_attribute<std::int32_t>(g, "width");
  s.height = in.scalar_attribute<std::int32_t>(g, "height");
  if (s.width <= 0 || s.height <= 0)
    in.fail(fmt::format("RenderSettings has a {}x{} frame", s.width, s.height));
  s.mode = value_of(in, mode_names, "mode");
  s.colour_by = value_of(in, colour_by_names, "colour_by");
  s.colour.map = value_of(in, map_names, "colour.map");
  s.colour.min = number("colour.min");
  s.colour.max = number("colour.max");
  s.colour.logarithmic = flag("colour.logarithmic");
  s.column.map = value_of(in, map_names, "column.map");
  s.column.automatic = flag("column.automatic");
  s.column.low_percentile = number("column.low_percentile");
  s.column.high_percentile = number("column.high_percentile");
  s.column.min = number("column.min");
  s.column.max = number("column.max");
  s.sprite_scale = number("sprite_scale");
  s.min_sprite_px = number("min_sprite_px");
  s.max_sprite_px = number("max_sprite_px");
  const std::vector<float> background = in.attribute<float>(g, "background", 3);
  std::copy(background.begin(), background.end(), s.background.begin());
  s.exposure = number("exposure");
  s.overlay.time_label = flag("overlay.time_label");
  s.overlay.scale_bar = flag("overlay.scale_bar");
  s.overlay.colour_bar = flag("overlay.colour_bar");
  s.overlay.title = in.string_attribute(g, "overlay.title");
  s.overlay.colour_quantity = in.string_attribute(g, "overlay.colour_quantity");
  s.overlay.colour_units = in.string_attribute(g, "overlay.colour_units");
  s.overlay.font_path = in.string_attribute(g, "overlay.font_path");
  s.trail_frames = in.scalar_attribute<std::int32_t>(g, "trail_frames");
  s.trail_opacity = number("trail_opacity");
  s.trail_max_particles = in.scalar_attribute<std::uint64_t>(g, "trail_max_particles");
  return s;
}

}  // namespace

void write_run_record(const std::filesystem::path& run_folder, const FrameDataRun& run) {
  const std::filesystem::path file = run_record_path(run_folder);
  try {
    std::filesystem::create_directories(file.parent_path());
    PartialFile partial(file);
    Writer out(partial.path());
    const hid_t header = out.group("/Header");
    out.string_attribute(header, "Format", run_format_name);
    out.attribute<std::int32_t>(header, "FormatVersion", format_version);
    out.string_attribute(header, "Code", "sphlab " SPHLAB_VERSION);
    out.string_attribute(header, "Scene file", run.scene_file);
    out.string_attribute(header, "Scene (TOML)", run.scene_toml);
    out.attribute<std::int32_t>(header, "fps", run.fps);
    write_settings(out, run.settings);
    out.close();
    partial.publish();
  } catch (const std::exception& error) {
    throw FrameDataError(fmt::format("{}: cannot write the run record: {}", file.string(), error.what()));
  }
}

FrameDataRun read_run_record(const std::filesystem::path& run_folder) {
  return reading(run_record_path(run_folder), expected_run, [](const Reader& in) {
    check_format(in, run_format_name);
    FrameDataRun run;
    run.scene_file = in.string_attribute("/Header", "Scene file");
    run.scene_toml = in.string_attribute("/Header", "Scene (TOML)");
    run.fps = in.scalar_attribute<std::int32_t>("/Header", "fps");
    if (run.fps <= 0) in.fail(fmt::format("Header/fps = {}, expected a positive rate", run.fps));
    run.settings = read_settings(in);
    return run;
  });
}

void remove_frame_data(const std::filesystem::path& run_folder) {
  std::error_code error;
  std::filesystem::remove(run_record_path(run_folder), error);
  for (std::size_t k = 0; std::filesystem::remove(frame_path(run_folder, k), error); ++k) {
  }
  std::filesystem::remove(frame_data_folder(run_folder), error);  // only if now empty
}

}  // namespace sphlab::io
