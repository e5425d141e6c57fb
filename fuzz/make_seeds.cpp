// Writes the binary and generated seeds of the fuzz corpus with the program's own writers, so
// that they follow the formats as these change and no generated files are kept in git:
//   DIR/relax_cache/entry.bin  a valid relax-cache entry under fuzz::relax_seed_key
//   DIR/report_json/report.json  a small validation report
//   DIR/snapshot/snapshot.hdf5   a snapshot of three gas particles and a point mass
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "sim/ic/relax_cache.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/frame_data.hpp"
#include "sim/io/snapshot.hpp"
#include "validate/report/json_io.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sphlab;

void relax_seed(const fs::path& folder) {
  Particles body;
  body.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    body.position[i] = Vec3(double(i), 0.5 * double(i), -1.0);
    body.mass[i] = 1.0 + double(i);
    body.smoothing_length[i] = 0.25;
    body.internal_energy[i] = 10.0 * double(i);
  }
  const ic::RelaxCache cache(folder);
  if (!cache.store(fuzz::relax_seed_key, body)) fuzz::finding("cannot write the relax seed");
  fs::rename(cache.path_for(fuzz::relax_seed_key), folder / "entry.bin");
}

void report_seed(const fs::path& folder) {
  report::Report r;
  r.run.date = "2026-12-14T00:00:00Z";
  r.run.git_commit = "0000000";
  r.run.hostname = "fuzz";
  r.run.logical_cores = 2;
  r.run.quick = true;
  report::Check drift;
  drift.name = "energy_drift";
  drift.metric = "relative drift";
  drift.value = 1e-3;
  drift.tolerance = 1e-2;
  drift.reason_for_tolerance = "resolution";
  report::Series energy;
  energy.label = "E";
  energy.x = {0, 1};
  energy.y = {1, 1.001};
  drift.plot_data.push_back(energy);
  report::Check within;
  within.name = "radius";
  within.metric = "radius";
  within.unit = "m";
  within.value = 1.02;
  within.tolerance = 0.05;
  within.comparison = report::Comparison::within;
  within.expected = 1.0;
  for (report::Check* c : {&drift, &within}) report::judge(*c);
  report::Chart chart;
  chart.title = "energy";
  chart.log_y = true;
  chart.series = {energy};
  report::Case one;
  one.name = "polytrope";
  one.description = "a seed";
  one.checks = {drift, within, report::not_run("sinks", "sink count", "no sinks in this build")};
  one.charts = {chart};
  r.cases.push_back(one);
  fuzz::write_bytes(folder / "report.json", report::report_json(r));
}

void snapshot_seed(const fs::path& folder) {
  io::Snapshot s;
  s.time = 3600;
  s.box_size = Vec3::Constant(16);
  s.shift = Vec3::Constant(8);
  s.run_name = "fuzz seed";
  s.scene_file = "scenes/seed.toml";
  s.scene_toml = "[time]\nend = 1\n";
  s.code = "sphlab";
  s.hydro_scheme = {{"Kernel", std::string("cubic spline")}, {"Viscosity alpha", 1.0}};
  s.gravity_scheme = {{"Method", std::string("fmm")}};
  for (std::size_t i = 0; i < 3; ++i) {
    s.gas.position.push_back(Vec3(8.0 + double(i), 8, 8));
    s.gas.velocity.push_back(Vec3(0, double(i), 0));
    s.gas.mass.push_back(1);
    s.gas.smoothing_length.push_back(0.5);
    s.gas.density.push_back(2);
    s.gas.internal_energy.push_back(3);
    s.gas.pressure.push_back(4);
    s.gas.id.push_back(i);
    s.gas.body.push_back(0);
  }
  s.points.position = {Vec3(9, 9, 9)};
  s.points.velocity = {Vec3::Zero()};
  s.points.spin = {Vec3::Zero()};
  s.points.mass = {10};
  s.points.radius = {0.1};
  s.points.accretion_radius = {0};
  s.points.softening = {0.05};
  s.points.id = {3};
  s.points.body = {1};
  s.points.sink = {0};
  s.points.fixed = {1};
  const fs::path file = folder / "snapshot.hdf5";
  io::write_snapshot(file, s);
  fs::remove(io::xdmf_path_for(file));  // the XDMF beside it is not what the reader reads
}

// A checkpoint's payload (its named fields; the target seals them), of a state of three gas
// particles and a point mass.
void checkpoint_seed(const fs::path& folder) {
  io::Checkpoint c;
  c.scene_toml = "[time]\nend = 1\n";
  c.scene_file = "scenes/seed.toml";
  c.threads = 1;
  c.gas.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    c.gas.position[i] = Vec3(double(i), 0, 0);
    c.gas.mass[i] = 1;
    c.gas.smoothing_length[i] = 0.5;
    c.gas.id[i] = static_cast<std::uint32_t>(i);
  }
  PointMass planet;
  planet.name = "planet";
  planet.mass = 10;
  c.points = {planet};
  c.diagnostics_csv = "t,dt\n0,1\n";
  c.steps_log = "step time\n1 1\n";
  c.camera_follows = true;
  c.camera_smoothed = std::array<double, 3>{1, 2, 3};
  const fs::path file = folder / "checkpoint.sphlab";
  io::write_checkpoint(file, c);
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(file);
  const std::size_t header = io::sealed_checkpoint("").size() - sizeof(std::uint64_t);
  fuzz::write_bytes(folder / "payload.bin",
                    std::string_view(bytes).substr(header, bytes.size() - header - sizeof(std::uint64_t)));
}

// A frame of three particles from two bodies, one marker and a Roche circle.
void frame_seed(const fs::path& folder) {
  io::FrameRecord r;
  render::FrameView& v = r.view;
  v.time = 60;
  v.position = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  v.smoothing_length = {0.5, 0.5, 0.5};
  v.scalar = {1, 2, 3};
  v.mass = {1, 1, 1};
  v.body = {0, 0, 1};
  v.id = {0, 1, 2};
  v.body_colours = {{1, 0, 0}, {0, 0, 1}};
  v.markers = {render::Marker{{5, 0, 0}, 1, {1, 1, 1}, false}};
  v.circles = {render::DashedCircle{{5, 0, 0}, 3, {0, 0, 1}, {1, 1, 1}}};
  r.density = {1, 2, 3};
  r.internal_energy = {4, 5, 6};
  r.speed = {0, 1, 2};
  r.marker_body = {1};
  r.body_centre = {{0.5, 0, 0}, {0, 1, 0}};
  r.body_mass = {2, 1};
  io::write_frame(folder / "frame_00000.hdf5", r);
  io::read_frame(folder / "frame_00000.hdf5");  // the seed must be one the reader takes
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sphlab_fuzz_make_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* target : {"relax_cache", "report_json", "snapshot", "checkpoint", "frame_data"})
    fs::create_directories(dir / target);
  relax_seed(dir / "relax_cache");
  report_seed(dir / "report_json");
  snapshot_seed(dir / "snapshot");
  checkpoint_seed(dir / "checkpoint");
  frame_seed(dir / "frame_data");
  return 0;
}
