// Frame data holds a frame exactly as the movie drew it: read back bit for bit, drawn again to
// the same pixels (with the stored camera or one recomputed from the stored centres of mass),
// and refused with the file named when it is damaged, foreign or inconsistent.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "render/particle_renderer.hpp"
#include "sim/app/frame_view.hpp"
#include "sim/io/frame_data.hpp"
#include "sim/io/frame_data_series.hpp"
#include "sim/io/snapshot.hpp"
#include "small_run.hpp"

namespace sphlab::io {
namespace {

namespace fs = std::filesystem;
using namespace testing;

// The bodies of small_simulation (moon, fragment, planet) with a camera that follows the moon
// and the moon's Roche circle about the planet, so that every part of a record is exercised.
Scene small_scene() {
  Scene scene;
  const auto body = [](const char* name, double mass, double radius, std::array<float, 3> colour,
                       BodySpec::Kind kind) {
    BodySpec b;
    b.name = name;
    b.mass = mass;
    b.radius = radius;
    b.colour = colour;
    b.kind = kind;
    return b;
  };
  scene.bodies = {body("moon", 7e22, 1.7e6, {0.3f, 0.5f, 1}, BodySpec::Kind::gas),
                  body("fragment", 7e22 / 4, 1.0e6, {1, 0.4f, 0.2f}, BodySpec::Kind::gas),
                  body("planet", 6e24, 6.4e6, {0.2f, 0.6f, 0.3f}, BodySpec::Kind::point_mass)};
  scene.width = 160;
  scene.height = 90;
  scene.camera.position = Vec3(0, -1e7, 3e7);
  scene.camera.mode = CameraSpec::Mode::follow;
  scene.camera.follow = "moon";
  scene.camera.follow_smoothing = 50;
  scene.render.roche_planet = "planet";
  scene.render.roche_moon = "moon";
  return scene;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

TEST(FrameData, ReadsBackBitForBitWhatWasWritten) {
  ScratchFolder folder;
  const Scene scene = small_scene();
  Simulation sim = small_simulation(300, false);
  sim.step(1e9);
  app::FrameViews views(scene);
  const FrameRecord written = views.record(sim);
  ASSERT_EQ(written.view.markers.size(), 1u);
  ASSERT_EQ(written.view.circles.size(), 1u);
  const fs::path file = folder / "frame_00000.hdf5";
  write_frame(file, written);
  const FrameRecord read = read_frame(file);

  const render::FrameView &a = read.view, &b = written.view;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.time), std::bit_cast<std::uint64_t>(b.time));
  EXPECT_TRUE(same_bits(a.position, b.position));
  EXPECT_TRUE(same_bits(a.smoothing_length, b.smoothing_length));
  EXPECT_TRUE(same_bits(a.scalar, b.scalar));
  EXPECT_TRUE(same_bits(a.mass, b.mass));
  EXPECT_TRUE(same_bits(a.body, b.body));
  EXPECT_TRUE(same_bits(a.id, b.id));
  EXPECT_TRUE(same_bits(a.body_colours, b.body_colours));
  EXPECT_TRUE(same_bits(read.density, written.density));
  EXPECT_TRUE(same_bits(read.internal_energy, written.internal_energy));
  EXPECT_TRUE(same_bits(read.speed, written.speed));
  EXPECT_TRUE(same_bits(read.marker_body, written.marker_body));
  EXPECT_TRUE(same_bits(read.body_centre, written.body_centre));
  EXPECT_TRUE(same_bits(read.body_mass, written.body_mass));
  EXPECT_EQ(read.scalar_quantity, written.scalar_quantity);
  ASSERT_EQ(a.markers.size(), b.markers.size());
  EXPECT_EQ(a.markers[0].position, b.markers[0].position);
  EXPECT_EQ(a.markers[0].radius, b.markers[0].radius);
  EXPECT_EQ(a.markers[0].colour, b.markers[0].colour);
  EXPECT_EQ(a.markers[0].glow, b.markers[0].glow);
  ASSERT_EQ(a.circles.size(), b.circles.size());
  EXPECT_EQ(a.circles[0].centre, b.circles[0].centre);
  EXPECT_EQ(a.circles[0].radius, b.circles[0].radius);
  EXPECT_EQ(a.circles[0].normal, b.circles[0].normal);
  EXPECT_EQ(a.circles[0].colour, b.circles[0].colour);
  EXPECT_EQ(a.camera.position, b.camera.position);
  EXPECT_EQ(a.camera.target, b.camera.target);
  EXPECT_EQ(a.camera.up, b.camera.up);
  EXPECT_EQ(a.camera.vertical_fov_deg, b.camera.vertical_fov_deg);
}

// A movie's frames drawn live and drawn again from their files, by a fresh set of views (the
// follow camera's smoothing replayed from the stored centres) and with the stored cameras.
TEST(FrameData, StoredFramesDrawTheLiveFramesPixels) {
  ScratchFolder folder;
  const Scene scene = small_scene();
  Simulation sim = small_simulation(300, false);
  for (const auto mode : {render::ColourMode::sprites, render::ColourMode::column_density}) {
    app::FrameViews live(scene);
    render::RenderSettings settings = live.settings(sim);
    settings.mode = mode;
    render::ParticleRenderer renderer(settings.width, settings.height);
    std::vector<render::Image> live_frames;
    for (int k = 0; k < 3; ++k) {
      const FrameRecord record = live.record(sim);
      live_frames.push_back(renderer.draw(record.view, settings));
      write_frame(folder / fmt::format("frame_{}.hdf5", k), record);
      sim.step(1e9);
    }
    for (const bool new_camera : {false, true}) {
      app::FrameViews again(scene);
      render::ParticleRenderer redraw(settings.width, settings.height);
      for (int k = 0; k < 3; ++k) {
        const render::FrameView frame =
            again.refilm(read_frame(folder / fmt::format("frame_{}.hdf5", k)), new_camera);
        EXPECT_TRUE(redraw.draw(frame, settings).rgba == live_frames[k].rgba)
            << "frame " << k << (new_camera ? ", camera recomputed" : ", stored camera");
      }
    }
  }
}

TEST(FrameData, RunRecordKeepsTheMoviesSettings) {
  ScratchFolder folder;
  FrameDataRun run{.scene_file = "scenes/x.toml", .scene_toml = "title = \"x\"\n", .fps = 24,
                   .settings = {}};
  run.settings.width = 640;
  run.settings.mode = render::ColourMode::column_density;
  run.settings.colour.min = 1.0 / 3.0;  // not exact in decimal: kept to the bit
  run.settings.colour.map = render::ColourMap::viridis;
  run.settings.overlay.title = "A title";
  run.settings.trail_frames = 7;
  write_run_record(folder.path(), run);
  const FrameDataRun read = read_run_record(folder.path());
  EXPECT_EQ(read.scene_file, run.scene_file);
  EXPECT_EQ(read.scene_toml, run.scene_toml);
  EXPECT_EQ(read.fps, 24);
  EXPECT_EQ(read.settings.width, 640);
  EXPECT_EQ(read.settings.mode, render::ColourMode::column_density);
  EXPECT_EQ(read.settings.colour.min, 1.0 / 3.0);
  EXPECT_EQ(read.settings.colour.map, render::ColourMap::viridis);
  EXPECT_EQ(read.settings.overlay.title, "A title");
  EXPECT_EQ(read.settings.trail_frames, 7);
}

// The series writes the record and one file per frame on its own thread, in order, and a new
// run removes an earlier one's frames first.
TEST(FrameData, SeriesWritesEveryFrameAndReplacesAnEarlierRun) {
  ScratchFolder folder;
  const Scene scene = small_scene();
  Simulation sim = small_simulation(100, false);
  app::FrameViews views(scene);
  const FrameDataRun run{.scene_file = "x.toml", .scene_toml = "", .fps = 30, .settings = {}};
  {
    FrameDataSeries series(folder.path(), true, run);
    for (int k = 0; k < 5; ++k) series.submit(views.record(sim));
    series.finish();
    EXPECT_EQ(series.written(), 5u);
    EXPECT_GT(series.bytes(), 0u);
  }
  EXPECT_EQ(list_frames(folder.path()).size(), 5u);
  {
    FrameDataSeries series(folder.path(), true, run);
    series.submit(views.record(sim));
    series.finish();
  }
  EXPECT_EQ(list_frames(folder.path()).size(), 1u);
  { FrameDataSeries off(folder.path(), false, run); }
  EXPECT_TRUE(list_frames(folder.path()).empty());
  EXPECT_FALSE(fs::exists(run_record_path(folder.path())));
}

TEST(FrameData, ListStopsAtTheFirstMissingFrame) {
  ScratchFolder folder;
  fs::create_directories(frame_data_folder(folder.path()));
  for (std::size_t k : {0, 1, 3}) std::ofstream(frame_path(folder.path(), k)) << "x";
  EXPECT_EQ(list_frames(folder.path()).size(), 2u);
}

// ---------------------------------------------------------------------------------------------
// Every kind of damage is refused with the file named.

class RefusedFrame : public ::testing::Test {
 protected:
  void expect_refused(const fs::path& file, const std::string& what) {
    try {
      read_frame(file);
      ADD_FAILURE() << file << " was read";
    } catch (const FrameDataError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
  }
  fs::path written() {
    const fs::path file = folder_ / "frame_00000.hdf5";
    Simulation sim = small_simulation(100, false);
    app::FrameViews views(scene_);
    write_frame(file, views.record(sim));
    return file;
  }
  // Replaces (or with no values, removes) one dataset of a written file.
  template <class T>
  void replace(const fs::path& file, const char* path, const std::vector<T>& values,
               bool remove_only = false) {
    const hdf5::Handle f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(H5Ldelete(f.get(), path, H5P_DEFAULT), 0);
    if (remove_only) return;
    const hsize_t dims[1] = {values.size()};
    const hdf5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
    const hdf5::Types types = hdf5::types_of<T>();
    const hdf5::Handle d(H5Dcreate2(f.get(), path, types.file, space.get(), H5P_DEFAULT,
                                    H5P_DEFAULT, H5P_DEFAULT),
                         H5Dclose);
    ASSERT_GE(H5Dwrite(d.get(), types.memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  }
  std::size_t particles(const fs::path& file) { return read_frame(file).view.size(); }

  const Scene scene_ = small_scene();
  ScratchFolder folder_;
};

TEST_F(RefusedFrame, MissingFile) { expect_refused(folder_ / "none.hdf5", "no such file"); }

TEST_F(RefusedFrame, NotHdf5) {
  const fs::path file = folder_ / "frame_00000.hdf5";
  std::ofstream(file) << std::string(3000, 'x');
  expect_refused(file, "not an HDF5 file");
}

TEST_F(RefusedFrame, Truncated) {
  const fs::path file = written();
  fs::resize_file(file, fs::file_size(file) / 2);
  expect_refused(file, "truncated or damaged");
}

TEST_F(RefusedFrame, ForeignHdf5) {
  const fs::path file = folder_ / "snapshot.hdf5";
  write_snapshot(file, take_snapshot(small_simulation(100, false), {}));
  expect_refused(file, "not a frame-data file");
}

TEST_F(RefusedFrame, MissingDataset) {
  const fs::path file = written();
  replace<float>(file, "/Particles/Speed", {}, true);
  expect_refused(file, "no dataset /Particles/Speed");
}

TEST_F(RefusedFrame, WrongLength) {
  const fs::path file = written();
  replace(file, "/Particles/Mass", std::vector<float>(particles(file) - 1, 1.0f));
  expect_refused(file, "/Particles/Mass has shape");
}

// A damaged count is compared with the dataset's shape before the reader allocates anything for
// it: 2^38 particles would be terabytes (it escaped as std::bad_alloc).
TEST_F(RefusedFrame, CountBeyondMemory) {
  const fs::path file = written();
  {
    // Written anew: HDF5 1.10 cannot find an opened attribute of this header to rewrite it.
    const hdf5::Handle f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    const hdf5::Handle header(H5Gopen2(f.get(), "/Header", H5P_DEFAULT), H5Gclose);
    ASSERT_GE(H5Adelete(header.get(), "Particles"), 0);
    const hsize_t one[1] = {1};
    const hdf5::Handle space(H5Screate_simple(1, one, nullptr), H5Sclose);
    const hdf5::Handle a(H5Acreate2(header.get(), "Particles", H5T_STD_U64LE, space.get(),
                                    H5P_DEFAULT, H5P_DEFAULT),
                         H5Aclose);
    const std::uint64_t count = std::uint64_t{1} << 38;
    ASSERT_GE(H5Awrite(a.get(), H5T_NATIVE_UINT64, &count), 0);
  }
  expect_refused(file, "has shape");
}

TEST_F(RefusedFrame, NonFiniteValue) {
  const fs::path file = written();
  std::vector<float> density(particles(file), 1.0f);
  density[5] = std::numeric_limits<float>::quiet_NaN();
  replace(file, "/Particles/Density", density);
  expect_refused(file, "/Particles/Density holds a non-finite value at index 5");
}

TEST_F(RefusedFrame, BodyIndexOutOfRange) {
  const fs::path file = written();
  replace(file, "/Particles/Body", std::vector<std::uint16_t>(particles(file), 7));
  expect_refused(file, "Particles/Body[0] = 7, but there are 3 bodies");
}

}  // namespace
}  // namespace sphlab::io
