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
  const Particles& gas = first.gas();
  std::vector<double> values(gas.size());
  for (std::size_t i = 0; i < gas.size(); ++i) values[i] = colour_value(gas, i);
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

render::FrameView FrameViews::view(const Simulation& sim) {
  const Particles& gas = sim.gas();
  render::FrameView frame;
  frame.time = sim.time();
  const std::size_t n = gas.size();
  frame.position.resize(3 * n);
  frame.smoothing_length.resize(n);
  frame.scalar.resize(n);
  frame.mass.resize(n);
  frame.body.resize(n);
  frame.id.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) frame.position[3 * i + k] = static_cast<float>(gas.position[i][k]);
    frame.smoothing_length[i] = static_cast<float>(gas.smoothing_length[i]);
    frame.scalar[i] = static_cast<float>(colour_value(gas, i));
    frame.mass[i] = static_cast<float>(gas.mass[i]);
    frame.body[i] = gas.body[i];
    frame.id[i] = gas.id[i];
  }
  for (const BodySpec& b : scene_.bodies) frame.body_colours.push_back(b.colour);
  const PointMass* planet = nullptr;
  for (const PointMass& point : sim.points()) {
    // Sinks are the stars that formed: bright blue-white, which no colour map's dense end
    // (red to white, thesis Figure 19) shares.
    constexpr std::array<float, 3> star_colour{0.55f, 0.9f, 1.0f};
    const auto& colour = point.sink ? star_colour
                         : point.body < scene_.bodies.size() ? scene_.bodies[point.body].colour
                                                             : std::array<float, 3>{1, 1, 1};
    // A sink (radius 0, sim/sinks/formation.cpp) is drawn as a point of light with a halo.
    frame.markers.push_back({to_array(point.position), point.radius, colour, point.sink});
    if (point.name == scene_.render.roche_planet) planet = &point;
  }
  // The fluid Roche limit of the moon around the planet, about the planet's current centre.
  if (planet != nullptr) {
    const auto moon = body_index(scene_, scene_.render.roche_moon);
    if (moon) {
      const BodySpec& p = scene_.bodies[planet->body];
      const double d = analytic::roche_limit(analytic::RocheSatellite::fluid, p.radius,
                                             mean_density(p), mean_density(scene_.bodies[*moon]));
      frame.circles.push_back({to_array(planet->position), d, {0, 0, 1}, {0.8f, 0.8f, 0.8f}});
    }
  }
  std::optional<std::array<double, 3>> target;
  if (follow_ && follow_body_) {
    Vec3 moment = Vec3::Zero();
    double mass = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (gas.body[i] == *follow_body_) {
        moment += gas.mass[i] * gas.position[i];
        mass += gas.mass[i];
      }
    for (const PointMass& point : sim.points())
      if (point.body == *follow_body_) {
        moment += point.mass * point.position;
        mass += point.mass;
      }
    if (mass > 0) target = follow_->update(to_array(moment / mass), sim.time());
  }
  frame.camera = render::camera_at(sim.time(), path_, base_camera_, target);
  return frame;
}

}  // namespace sphlab::app
