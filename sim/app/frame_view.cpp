#include "sim/app/frame_view.hpp"

#include <algorithm>
#include <cmath>

#include "render/presets.hpp"
#include "sim/analytic/roche.hpp"

namespace sphlab::app {

namespace {

std::array<double, 3> to_array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

std::optional<std::uint16_t> body_index(const Scene& scene, const std::string& name) {
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    if (scene.bodies[b].name == name) return static_cast<std::uint16_t>(b);
  return std::nullopt;
}

double mean_density(const BodySpec& b) {
  return b.mass / (4.0 / 3.0 * constants::pi * b.radius * b.radius * b.radius);
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(fraction * (values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

render::ColourMap to_render(RenderSpec::ColourMap map) {
  switch (map) {
    case RenderSpec::ColourMap::viridis:
      return render::ColourMap::viridis;
    case RenderSpec::ColourMap::inferno:
      return render::ColourMap::inferno;
    case RenderSpec::ColourMap::hot:
      break;
  }
  return render::ColourMap::hot;
}

std::optional<render::FramePreset> to_render(RenderSpec::Preset preset) {
  if (preset == RenderSpec::Preset::none) return std::nullopt;
  return preset == RenderSpec::Preset::hd1080 ? render::FramePreset::hd1080
                                              : render::FramePreset::hd720;
}

// The stored quantity a scene's colour_by colours by, and its name in frame data (body: the
// density, which the scalar holds then though the sprites do not use it).
const char* quantity_name(RenderSpec::ColourBy colour_by) {
  switch (colour_by) {
    case RenderSpec::ColourBy::internal_energy:
      return "internal_energy";
    case RenderSpec::ColourBy::speed:
      return "speed";
    case RenderSpec::ColourBy::density:
    case RenderSpec::ColourBy::body:
      break;
  }
  return "density";
}

const std::vector<float>& stored_quantity(const io::FrameRecord& r, RenderSpec::ColourBy colour_by) {
  switch (colour_by) {
    case RenderSpec::ColourBy::internal_energy:
      return r.internal_energy;
    case RenderSpec::ColourBy::speed:
      return r.speed;
    case RenderSpec::ColourBy::density:
    case RenderSpec::ColourBy::body:
      break;
  }
  return r.density;
}

}  // namespace

std::optional<render::FollowSmoother::State> FrameViews::follow_state() const {
  if (!follow_) return std::nullopt;
  return follow_->state();
}

void FrameViews::restore_follow_state(const render::FollowSmoother::State& state) {
  if (follow_) follow_->restore(state);
}

render::Camera to_render_camera(const CameraSpec& camera) {
  return {to_array(camera.position), to_array(camera.target), to_array(camera.up), camera.fov_deg};
}

FrameViews::FrameViews(const Scene& scene) : scene_(scene), base_camera_(to_render_camera(scene.camera)) {
  const CameraSpec& c = scene.camera;
  if (c.mode == CameraSpec::Mode::orbit) path_.orbit_period = c.orbit_period;
  if (c.mode == CameraSpec::Mode::follow) {
    follow_.emplace(c.follow_smoothing);
    follow_body_ = body_index(scene, c.follow);
  }
  for (std::size_t k = 0; k < c.zoom_times.size(); ++k)
    path_.distance_keys.push_back({c.zoom_times[k], c.zoom_distances[k]});
}

// In SI units, as the scene's colour_min and colour_max are given and the colour bar is labelled.
double FrameViews::colour_value(const Particles& gas, std::size_t i) const {
  switch (scene_.render.colour_by) {
    case RenderSpec::ColourBy::internal_energy:
      return gas.internal_energy[i];
    case RenderSpec::ColourBy::speed:
      return gas.velocity[i].norm();
    case RenderSpec::ColourBy::density:
    case RenderSpec::ColourBy::body:  // drawn in the body's colour; the scalar goes unused
      break;
  }
  return gas.density[i];
}

render::RenderSettings FrameViews::settings(const Simulation& first) const {
  const Particles& gas = first.gas();
  std::vector<double> values(gas.size());
  for (std::size_t i = 0; i < gas.size(); ++i) values[i] = colour_value(gas, i);
  return settings_from(std::move(values));
}

render::RenderSettings FrameViews::settings(const io::FrameRecord& first) const {
  const std::vector<float>& stored = stored_quantity(first, scene_.render.colour_by);
  return settings_from(std::vector<double>(stored.begin(), stored.end()));
}

render::RenderSettings FrameViews::settings_from(std::vector<double> values) const {
  const RenderSpec& spec = scene_.render;
  render::RenderSettings s;
  s.width = scene_.width;
  s.height = scene_.height;
  if (const auto preset = to_render(spec.preset)) {
    const render::FrameSize size = render::frame_size(*preset);
    s.width = size.width;
    s.height = size.height;
  }
  s.mode = spec.mode == RenderSpec::Mode::column_density ? render::ColourMode::column_density
                                                         : render::ColourMode::sprites;
  s.colour_by = spec.colour_by == RenderSpec::ColourBy::body ? render::ColourBy::body
                                                             : render::ColourBy::scalar;
  s.colour.map = to_render(spec.colour_map);
  s.column.map = s.colour.map;
  s.sprite_scale = spec.sprite_scale;
  s.exposure = spec.exposure;
  s.trail_frames = spec.trail_frames;

  // Colour range from the first state where the scene does not give one.
  const double top = values.empty() ? 1.0 : *std::max_element(values.begin(), values.end());
  switch (spec.colour_by) {
    case RenderSpec::ColourBy::density:
      s.colour.min = top / 1000;  // three decades below the densest particle at the start
      s.colour.max = 1.1 * top;
      break;
    case RenderSpec::ColourBy::internal_energy:
      s.colour.min = std::max(percentile(values, 0.01), top * 1e-6) / 3;
      s.colour.max = top * 30;  // heating raises it
      break;
    case RenderSpec::ColourBy::speed:
      s.colour.logarithmic = false;
      s.colour.min = 0;
      s.colour.max = std::max(2 * top, 1.0);  // m/s; gas starting at rest still gets a scale
      break;
    case RenderSpec::ColourBy::body:  // each body in its own colour: no scale is used
      break;
  }
  if (spec.colour_min) s.colour.min = *spec.colour_min;
  if (spec.colour_max) s.colour.max = *spec.colour_max;
  if (s.mode == render::ColourMode::column_density && spec.colour_min && spec.colour_max) {
    s.column.automatic = false;
    s.column.min = *spec.colour_min;
    s.column.max = *spec.colour_max;
  }

  render::OverlaySettings& o = s.overlay;
  o.time_label = spec.time_label;
  o.scale_bar = spec.scale_bar;
  o.colour_bar = spec.colour_bar && (s.colour_by == render::ColourBy::scalar ||
                                     s.mode == render::ColourMode::column_density);
  o.title = spec.title;
  if (s.mode == render::ColourMode::column_density) {
    o.colour_quantity = "column density";
    o.colour_units = "kg/m²";
  } else {
    switch (spec.colour_by) {
      case RenderSpec::ColourBy::density:
        o.colour_quantity = "density";
        o.colour_units = "kg/m³";
        break;
      case RenderSpec::ColourBy::internal_energy:
        o.colour_quantity = "specific internal energy";
        o.colour_units = "J/kg";
        break;
      case RenderSpec::ColourBy::speed:
        o.colour_quantity = "speed";
        o.colour_units = "m/s";
        break;
      case RenderSpec::ColourBy::body:  // no colour bar: each body has its own colour
        break;
    }
  }
  return s;
}

io::FrameRecord FrameViews::record(const Simulation& sim) {
  const Particles& gas = sim.gas();
  io::FrameRecord r;
  render::FrameView& frame = r.view;
  frame.time = sim.time();
  const std::size_t n = gas.size();
  frame.position.resize(3 * n);
  frame.smoothing_length.resize(n);
  frame.mass.resize(n);
  frame.body.resize(n);
  frame.id.resize(n);
  r.density.resize(n);
  r.internal_energy.resize(n);
  r.speed.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) frame.position[3 * i + k] = static_cast<float>(gas.position[i][k]);
    frame.smoothing_length[i] = static_cast<float>(gas.smoothing_length[i]);
    frame.mass[i] = static_cast<float>(gas.mass[i]);
    frame.body[i] = gas.body[i];
    frame.id[i] = gas.id[i];
    r.density[i] = static_cast<float>(gas.density[i]);
    r.internal_energy[i] = static_cast<float>(gas.internal_energy[i]);
    r.speed[i] = static_cast<float>(gas.velocity[i].norm());
  }
  r.scalar_quantity = quantity_name(scene_.render.colour_by);
  frame.scalar = stored_quantity(r, scene_.render.colour_by);
  for (const BodySpec& b : scene_.bodies) frame.body_colours.push_back(b.colour);
  for (const PointMass& point : sim.points()) {
    // Sinks are the stars that formed: bright blue-white, which no colour map's dense end
    // (red to white, thesis Figure 19) shares.
    constexpr std::array<float, 3> star_colour{0.55f, 0.9f, 1.0f};
    const auto& colour = point.sink ? star_colour
                         : point.body < scene_.bodies.size() ? scene_.bodies[point.body].colour
                                                             : std::array<float, 3>{1, 1, 1};
    // A sink (radius 0, sim/sinks/formation.cpp) is drawn as a point of light with a halo.
    frame.markers.push_back({to_array(point.position), point.radius, colour, point.sink});
    r.marker_body.push_back(point.body);
  }
  frame.circles = roche_circles(frame.markers, r.marker_body);

  // Each body's centre of mass, for a camera that follows one (now or in a re-render).
  const std::size_t bodies = scene_.bodies.size();
  std::vector<Vec3> moment(bodies, Vec3::Zero());
  r.body_mass.assign(bodies, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (gas.body[i] < bodies) {
      moment[gas.body[i]] += gas.mass[i] * gas.position[i];
      r.body_mass[gas.body[i]] += gas.mass[i];
    }
  for (const PointMass& point : sim.points())
    if (point.body < bodies) {
      moment[point.body] += point.mass * point.position;
      r.body_mass[point.body] += point.mass;
    }
  r.body_centre.assign(bodies, {0, 0, 0});
  for (std::size_t b = 0; b < bodies; ++b)
    if (r.body_mass[b] > 0) r.body_centre[b] = to_array(moment[b] / r.body_mass[b]);
  frame.camera = camera(frame.time, r.body_centre, r.body_mass);
  return r;
}

// The fluid Roche limit of the moon around the planet, about the planet's current centre. The
// planet is the marker of the scene body so named (a sink, glowing, never is).
std::vector<render::DashedCircle> FrameViews::roche_circles(
    const std::vector<render::Marker>& markers, const std::vector<std::uint16_t>& marker_body) const {
  const render::Marker* planet = nullptr;
  std::uint16_t planet_body = 0;
  for (std::size_t k = 0; k < markers.size() && k < marker_body.size(); ++k)
    if (!markers[k].glow && marker_body[k] < scene_.bodies.size() &&
        scene_.bodies[marker_body[k]].name == scene_.render.roche_planet) {
      planet = &markers[k];
      planet_body = marker_body[k];
    }
  const auto moon = body_index(scene_, scene_.render.roche_moon);
  if (planet == nullptr || !moon) return {};
  const BodySpec& p = scene_.bodies[planet_body];
  const double d = analytic::roche_limit(analytic::RocheSatellite::fluid, p.radius,
                                         mean_density(p), mean_density(scene_.bodies[*moon]));
  return {{planet->position, d, {0, 0, 1}, {0.8f, 0.8f, 0.8f}}};
}

render::Camera FrameViews::camera(double time, const std::vector<std::array<double, 3>>& body_centre,
                                  const std::vector<double>& body_mass) {
  std::optional<std::array<double, 3>> target;
  if (follow_ && follow_body_ && *follow_body_ < body_mass.size() && body_mass[*follow_body_] > 0)
    target = follow_->update(body_centre[*follow_body_], time);
  return render::camera_at(time, path_, base_camera_, target);
}

render::FrameView FrameViews::refilm(io::FrameRecord stored, bool new_camera) {
  render::FrameView frame = std::move(stored.view);
  frame.scalar = stored_quantity(stored, scene_.render.colour_by);
  frame.circles = roche_circles(frame.markers, stored.marker_body);
  if (new_camera) frame.camera = camera(frame.time, stored.body_centre, stored.body_mass);
  return frame;
}

void FrameViews::follow_to(const io::FrameBodies& bodies) {
  camera(bodies.time, bodies.body_centre, bodies.body_mass);
}

}  // namespace sphlab::app
