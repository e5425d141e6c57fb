// What the program hands the renderer: the colour quantity in the SI units the scene's
// colour_min and colour_max are given in, and a colour bar labelled with that quantity and unit.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "render/colour_map.hpp"
#include "render/particle_colours.hpp"
#include "sim/app/frame_view.hpp"

namespace sphlab::app {
namespace {

using ColourBy = RenderSpec::ColourBy;

// One gas body; every render setting at its default but what colours the sprites.
Scene cloud_scene(ColourBy colour_by) {
  Scene scene;
  BodySpec cloud;
  cloud.name = "cloud";
  cloud.mass = 3;
  cloud.radius = 1;
  scene.bodies.push_back(cloud);
  scene.render.colour_by = colour_by;
  return scene;
}

// Speeds of exactly 0, 150 and 300 m/s (velocities along 3-4-5 triangles, so the norms are
// exact), densities 1000, 2000, 3000 kg/m^3 and internal energies 2e5, 4e5, 6e5 J/kg: all exact
// in the float a FrameView holds.
Simulation three_particles() {
  Particles gas;
  gas.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    const double k = static_cast<double>(i);
    gas.position[i] = Vec3(k, 0, 0);
    gas.velocity[i] = Vec3(90 * k, 120 * k, 0);
    gas.density[i] = 1000 * (k + 1);
    gas.internal_energy[i] = 2e5 * (k + 1);
    gas.mass[i] = 1;
    gas.smoothing_length[i] = 0.5;
    gas.body[i] = 0;
    gas.id[i] = static_cast<std::uint32_t>(i);
  }
  return Simulation(PhysicsConfig{}, std::move(gas), {});
}

TEST(FrameViews, ColourMaxInMetresPerSecondPutsThatSpeedAtTheTopOfTheScale) {
  Scene scene = cloud_scene(ColourBy::speed);
  scene.render.colour_max = 300;  // m/s, the fastest particle's speed
  const Simulation sim = three_particles();
  FrameViews views(scene);
  const render::RenderSettings settings = views.settings(sim);
  const render::FrameView frame = views.view(sim);

  ASSERT_EQ(frame.scalar.size(), 3u);
  EXPECT_EQ(frame.scalar[1], 150.0f);
  EXPECT_EQ(frame.scalar[2], 300.0f);
  EXPECT_FALSE(settings.colour.logarithmic);
  EXPECT_EQ(settings.colour.min, 0);  // not given: a speed scale starts at rest
  EXPECT_EQ(settings.colour.max, 300);
  EXPECT_EQ(render::scale_position(settings.colour, frame.scalar[2]), 1.0);
  EXPECT_EQ(render::scale_position(settings.colour, frame.scalar[1]), 0.5);
  EXPECT_EQ(render::scale_position(settings.colour, frame.scalar[0]), 0.0);

  // And the sprite is drawn in the map's top colour, the one at rest in its bottom one.
  const render::ParticleColours colours(frame, settings);
  EXPECT_EQ(colours(frame, 2), render::pack_rgba8(render::colour_at(settings.colour.map, 1.0)));
  EXPECT_EQ(colours(frame, 0), render::pack_rgba8(render::colour_at(settings.colour.map, 0.0)));
  EXPECT_NE(colours(frame, 1), colours(frame, 2));
  EXPECT_EQ(settings.overlay.colour_units, "m/s");
}

TEST(FrameViews, AutomaticSpeedRangeIsInMetresPerSecond) {
  // Twice the fastest speed at the start, so gas that speeds up stays on the scale.
  const Simulation sim = three_particles();
  const Scene scene = cloud_scene(ColourBy::speed);
  FrameViews views(scene);
  const render::RenderSettings settings = views.settings(sim);
  EXPECT_EQ(settings.colour.min, 0);
  EXPECT_EQ(settings.colour.max, 600);
}

TEST(FrameViews, ColourBarNamesTheQuantityTheSpritesShow) {
  const Simulation sim = three_particles();
  struct Case {
    ColourBy by;
    std::string quantity, units;
    std::vector<float> scalar;
  };
  const std::vector<Case> cases{
      {ColourBy::density, "density", "kg/m³", {1000, 2000, 3000}},
      {ColourBy::internal_energy, "specific internal energy", "J/kg", {2e5, 4e5, 6e5}},
      {ColourBy::speed, "speed", "m/s", {0, 150, 300}},
  };
  for (const Case& c : cases) {
    const Scene scene = cloud_scene(c.by);
    FrameViews views(scene);
    const render::RenderSettings settings = views.settings(sim);
    SCOPED_TRACE(c.quantity);
    EXPECT_EQ(settings.colour_by, render::ColourBy::scalar);
    EXPECT_TRUE(settings.overlay.colour_bar);
    EXPECT_EQ(settings.overlay.colour_quantity, c.quantity);
    EXPECT_EQ(settings.overlay.colour_units, c.units);
    EXPECT_EQ(views.view(sim).scalar, c.scalar);
  }

  // Sprites in their bodies' colours have no scale to show.
  const Scene by_body = cloud_scene(ColourBy::body);
  const render::RenderSettings body = FrameViews(by_body).settings(sim);
  EXPECT_EQ(body.colour_by, render::ColourBy::body);
  EXPECT_FALSE(body.overlay.colour_bar);

  // A column-density map is labelled as one whatever colours the sprites would.
  for (const ColourBy by : {ColourBy::density, ColourBy::speed, ColourBy::body}) {
    Scene scene = cloud_scene(by);
    scene.render.mode = RenderSpec::Mode::column_density;
    const render::RenderSettings column = FrameViews(scene).settings(sim);
    EXPECT_EQ(column.mode, render::ColourMode::column_density);
    EXPECT_TRUE(column.overlay.colour_bar);
    EXPECT_EQ(column.overlay.colour_quantity, "column density");
    EXPECT_EQ(column.overlay.colour_units, "kg/m²");
  }
}

}  // namespace
}  // namespace sphlab::app
