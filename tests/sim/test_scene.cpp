// Scene files are checked before anything runs: every bad input gives exit status 2, one clear
// message naming the file and the key, and nothing under the output folder.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/constants.hpp"
#include "sim/run/driver.hpp"
#include "sim/run/simulation.hpp"
#include "sim/scene/build.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab {
namespace {

namespace fs = std::filesystem;

const fs::path roche_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";
const fs::path giant_impact_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "giant_impact.toml";
const fs::path sod_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "sod_shock_tube.toml";
const fs::path evrard_scene =
    fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "evrard_collapse.toml";

// A gas sphere of radius 1 (km) in a periodic box, without gravity, as a periodic scene must be.
const std::string periodic_scene = R"(title = "a sphere in a periodic box"
centre_of_mass_frame = false
[units]
length = "km"
mass = "kg"
time = "s"
velocity = "km/s"
[time]
end = 0.05
[output]
interval = 0.01
snapshots = false
frame_data = false
[resolution]
particles = 600
width = 64
height = 64
[physics.gravity]
enabled = false
[physics.eos]
type = "isothermal"
sound_speed = 300.0
[integrator]
type = "leapfrog"
[domain]
periodic = true
box = [4, 3, 5]
[bodies.gas]
kind = "gas"
mass = 1e9
radius = 1.0
relax = false
velocity = [0.5, 0, 0]
)";

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class BadScene : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("sphlab_scene_test_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  // Writes the Roche scene with `edit` applied (a regex replacement) to a new file.
  fs::path scene_with(const std::string& pattern, const std::string& replacement,
                      const std::string& name = "edited.toml") {
    const fs::path file = folder_ / name;
    std::ofstream(file) << std::regex_replace(read(roche_scene), std::regex(pattern), replacement,
                                              std::regex_constants::format_first_only);
    return file;
  }

  // Runs `sphlab run SCENE --out DIR ARGS`; returns the exit status and keeps the output.
  int run(const fs::path& scene, const std::string& args = "") {
    const fs::path log = folder_ / "log.txt";
    const std::string command = std::string(SPHLAB_BINARY) + " run '" + scene.string() +
                                "' --out '" + out().string() + "' " + args + " > '" +
                                log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    message_ = read(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void expect_refused(const fs::path& scene, const std::string& args,
                      std::initializer_list<std::string> mentions) {
    EXPECT_EQ(run(scene, args), 2) << message_;
    for (const auto& text : mentions) EXPECT_NE(message_.find(text), std::string::npos)
        << "message lacks '" << text << "': " << message_;
    EXPECT_FALSE(fs::exists(out()) && !fs::is_empty(out())) << "wrote into the output folder";
    EXPECT_EQ(std::count(message_.begin(), message_.end(), '\n'), 1) << "one line: " << message_;
  }

  fs::path out() const { return folder_ / "out"; }

  fs::path folder_;
  std::string message_;
};

TEST_F(BadScene, MissingFileIsRefused) {
  expect_refused(folder_ / "nope.toml", "", {"nope.toml", "no such scene file"});
}

TEST_F(BadScene, SyntaxErrorIsRefusedWithItsLine) {
  const fs::path file = folder_ / "syntax.toml";
  const std::string text = read(roche_scene);
  std::ofstream(file) << text << "\n[this is not toml\n";
  const auto lines = std::count(text.begin(), text.end(), '\n');  // the bad line follows a blank
  expect_refused(file, "", {"syntax.toml:" + std::to_string(lines + 2) + ":", "syntax error"});
}

TEST_F(BadScene, UnknownTopLevelKeyIsRefused) {
  const fs::path file = folder_ / "unknown.toml";
  std::ofstream(file) << "accept_unknown_key = 1\n" << read(roche_scene);
  expect_refused(file, "", {"unknown.toml:1", "unknown key 'accept_unknown_key'"});
}

TEST_F(BadScene, UnknownNestedKeyIsRefused) {
  expect_refused(scene_with(R"(neighbours = 57)", "neighbours = 57\nneighbors = 50"), "",
                 {"unknown key 'physics.sph.neighbors'", "neighbours"});
}

TEST_F(BadScene, UnknownKeyThroughSetIsRefused) {
  expect_refused(roche_scene, "--set no.such.key=1", {"--set no.such.key=1", "unknown key 'no.such.key'"});
  expect_refused(roche_scene, "--set physics.gravity.theta_typo=0.5",
                 {"unknown key 'physics.gravity.theta_typo'"});
}

TEST_F(BadScene, WrongTypeIsRefused) {
  expect_refused(scene_with(R"(mass = 7.342e22)", R"(mass = "heavy")"), "",
                 {"bodies.moon.mass", "expected a number > 0", "'heavy'"});
  expect_refused(roche_scene, "--set resolution.particles=many",
                 {"resolution.particles", "expected an integer"});
}

TEST_F(BadScene, OutOfRangeValuesAreRefused) {
  expect_refused(scene_with(R"(mass = 7.342e22)", "mass = -1.0"), "",
                 {"bodies.moon.mass", "expected a number > 0, got -1"});
  expect_refused(roche_scene, "--set bodies.earth.mass=0", {"bodies.earth.mass", "> 0"});
  expect_refused(roche_scene, "--set physics.sph.h_max=0", {"physics.sph.h_max", "> 0"});
  expect_refused(roche_scene, "--set physics.sph.h_min=-5", {"physics.sph.h_min", "> 0"});
  expect_refused(roche_scene, "--set resolution.particles=0", {"resolution.particles", "[1,"});
  expect_refused(roche_scene, "--set time.start=-1", {"time.start", ">= 0"});
  expect_refused(roche_scene, "--set time.start=20", {"time.end", "> 20"});  // reversed
  expect_refused(roche_scene, "--set output.interval=-0.1", {"output.interval"});
  expect_refused(roche_scene, "--set resolution.width=0", {"resolution.width", "[2,"});
  expect_refused(roche_scene, "--set resolution.height=721", {"resolution.height", "even"});
}

TEST_F(BadScene, UnknownChoiceIsRefused) {
  expect_refused(roche_scene, "--set physics.eos.type=tillotson",
                 {"physics.eos.type", "\"polytrope\"", "tillotson"});
}

TEST_F(BadScene, UnknownRenderAndCameraChoicesAreRefusedNamingTheAllowedOnes) {
  expect_refused(roche_scene, "--set render.colour_by=temperature",
                 {"roche.toml", "render.colour_by",
                  R"(expected one of "density", "internal_energy", "speed", "body", got "temperature")"});
  expect_refused(scene_with(R"(\[render\])", "[render]\nmode = \"volume\""), "",
                 {"edited.toml", "render.mode", R"("sprites", "column_density")", "volume"});
  expect_refused(roche_scene, "--set render.colour_map=jet",
                 {"render.colour_map", R"("hot", "viridis", "inferno")", "jet"});
  expect_refused(roche_scene, "--set render.preset=4k",
                 {"render.preset", R"("", "720p", "1080p")", "4k"});
  expect_refused(roche_scene, "--set camera.mode=spin",
                 {"camera.mode", R"("fixed", "orbit", "follow")", "spin"});
}

TEST_F(BadScene, UnknownKernelsAreRefusedNamingTheAllowedOnes) {
  const std::string allowed =
      R"(expected one of "poly6", "spiky", "cubic_spline", "wendland_c2", "wendland_c4")";
  expect_refused(roche_scene, "--set physics.kernels.density=gaussian",
                 {"roche.toml", "physics.kernels.density", allowed, "got \"gaussian\""});
  expect_refused(scene_with(R"(\[physics.viscosity\])",
                            "[physics.kernels]\ngradient = \"wendland_c6\"\n\n[physics.viscosity]"),
                 "", {"edited.toml", "physics.kernels.gradient", allowed, "wendland_c6"});
  expect_refused(roche_scene, "--set physics.kernels.gradient=3",
                 {"physics.kernels.gradient", "expected a string"});
  expect_refused(roche_scene, "--set physics.kernels.pressure=spiky",
                 {"unknown key 'physics.kernels.pressure'"});
}

TEST_F(BadScene, UnknownFormulationsAreRefusedNamingTheAllowedOnes) {
  expect_refused(roche_scene, "--set physics.sph.formulation=gradh",
                 {"roche.toml", "physics.sph.formulation", R"(expected one of "thesis", "grad_h")",
                  "got \"gradh\""});
  expect_refused(roche_scene, "--set physics.sph.formulation=1",
                 {"physics.sph.formulation", "expected a string"});
}

TEST_F(BadScene, PeriodicDomainsWithGravityOrPointMassesAreRefused) {
  // No Ewald summation: gravity in a periodic box is refused before anything runs.
  expect_refused(roche_scene, "--set domain.periodic=true --set domain.box=[1e5,1e5,1e5]",
                 {"roche.toml", "domain.periodic", "Ewald", "physics.gravity.enabled = false"});
  expect_refused(roche_scene,
                 "--set domain.periodic=true --set domain.box=[1e5,1e5,1e5] "
                 "--set physics.gravity.enabled=false",
                 {"domain.periodic", "point mass 'earth'", "bodies.earth"});
  expect_refused(giant_impact_scene,
                 "--set domain.periodic=true --set domain.box=[1e6,1e6,1e6] "
                 "--set physics.gravity.enabled=false",
                 {"giant_impact.toml", "domain.periodic", "collision"});
}

TEST_F(BadScene, PeriodicBoxesMustBeGivenAndHoldTheirBodies) {
  const fs::path file = folder_ / "periodic.toml";
  std::ofstream(file) << periodic_scene;
  expect_refused(file, "--set domain.box=[4,0,5]",
                 {"periodic.toml", "domain.box", "expected three side lengths > 0"});
  expect_refused(file, "--set domain.box=[4,-3,5]", {"domain.box", "> 0"});
  expect_refused(file, "--set domain.box=[4,3]",
                 {"domain.box", "expected an array of three numbers"});
  expect_refused(file, "--set domain.box=[1.5,3,5]",
                 {"domain.box", "body 'gas'", "does not fit inside the box"});
  expect_refused(file, "--set domain.origin=[0,0,0]", {"domain.box", "does not fit"});
  expect_refused(file, "--set domain.periodic=yes", {"domain.periodic", "expected true or false"});
  expect_refused(file, "--set domain.shape=cube", {"unknown key 'domain.shape'"});
  const fs::path no_box = folder_ / "no_box.toml";
  std::ofstream(no_box) << std::regex_replace(periodic_scene, std::regex("box = \\[4, 3, 5\\]\n"),
                                              "");
  expect_refused(no_box, "", {"no_box.toml", "domain.box", "missing", "periodic = true"});
}

TEST_F(BadScene, RegionsMustLieInsideAPeriodicBoxWithoutOverlapping) {
  // The shipped tube: dense gas in |x| < 0.5, thin gas out to the box's faces at +-1.5; y and z
  // span +-0.1.
  expect_refused(sod_scene, "--set bodies.dense.max=[0.5,0.1,0.2]",
                 {"sod_shock_tube.toml", "bodies.dense.max", "is not inside the box"});
  expect_refused(sod_scene, "--set bodies.thin_left.min=[-1.6,-0.1,-0.1]",
                 {"bodies.thin_left.min", "region 'thin_left'", "not inside the box"});
  expect_refused(sod_scene, "--set bodies.dense.max=[0.6,0.1,0.1]",
                 {"bodies.thin_right.min", "overlaps region 'dense'"});
  expect_refused(sod_scene, "--set domain.periodic=false",
                 {"bodies.dense.kind", "periodic box", "domain.periodic = true"});
  expect_refused(sod_scene, "--set bodies.dense.max=[-0.5,0.1,0.1]",
                 {"bodies.dense.max", "above min on every axis"});
  // A gas sphere in the box may not sit on a region either.
  const fs::path with_ball = folder_ / "ball.toml";
  std::ofstream(with_ball) << read(sod_scene)
                           << "\n[bodies.ball]\nkind = \"gas\"\nmass = 0.001\nradius = 0.05\n"
                              "relax = false\nposition = [0.4, 0, 0]\n";
  expect_refused(with_ball, "", {"ball.toml", "bodies.ball.position", "overlaps region 'dense'"});
}

TEST_F(BadScene, ViscositySwitchAndConductivityKeysAreChecked) {
  expect_refused(sod_scene, "--set physics.viscosity.switch=balsara",
                 {"physics.viscosity.switch", R"("none")", R"("morris_monaghan")",
                  R"("cullen_dehnen")"});
  expect_refused(sod_scene,
                 "--set physics.viscosity.switch=morris_monaghan "
                 "--set physics.viscosity.alpha_min=0.5 --set physics.viscosity.alpha_max=0.2",
                 {"physics.viscosity.alpha_min", "alpha_min <= alpha_max"});
  expect_refused(sod_scene, "--set physics.viscosity.decay=0",
                 {"physics.viscosity.decay", "expected a number > 0"});
  expect_refused(sod_scene, "--set physics.viscosity.reconstruction=quadratic",
                 {"physics.viscosity.reconstruction", R"("none")", R"("linear")"});
  expect_refused(sod_scene, "--set physics.conductivity.alpha_u=2",
                 {"physics.conductivity.alpha_u"});
  expect_refused(sod_scene, "--set physics.conductivity.beta=1",
                 {"unknown key 'physics.conductivity.beta'"});
}

TEST_F(BadScene, EvrardSphereIsNeverRelaxedAndItsEnergyFitsTheEos) {
  expect_refused(evrard_scene, "--set bodies.gas.relax=true",
                 {"evrard_collapse.toml", "bodies.gas.relax", "out of equilibrium"});
  expect_refused(evrard_scene, "--set bodies.gas.internal_energy=0",
                 {"bodies.gas.internal_energy", "expected a number > 0"});
  expect_refused(evrard_scene, "--set bodies.gas.profile=inverse_square",
                 {"bodies.gas.profile", R"("inverse_r")"});
  expect_refused(evrard_scene,
                 "--set physics.eos.type=barotropic --set physics.eos.sound_speed=1 "
                 "--set physics.eos.critical_density=10",
                 {"bodies.gas.internal_energy", "only an ideal gas"});
  expect_refused(evrard_scene, "--set bodies.gas.profile=uniform",
                 {"bodies.gas.internal_energy", "relax = false"});
}

TEST_F(BadScene, RegionStatesMustBePositiveAndFitTheEos) {
  expect_refused(sod_scene, "--set bodies.dense.density=0",
                 {"sod_shock_tube.toml", "bodies.dense.density", "expected a number > 0"});
  expect_refused(sod_scene, "--set bodies.thin_right.pressure=-0.1",
                 {"bodies.thin_right.pressure", "expected a number > 0"});
  expect_refused(sod_scene, "--set bodies.dense.internal_energy=1.5",
                 {"bodies.dense.internal_energy", "either pressure or internal_energy"});
  expect_refused(sod_scene,
                 "--set physics.eos.type=barotropic --set physics.eos.sound_speed=1 "
                 "--set physics.eos.critical_density=10",
                 {"bodies.dense.pressure", "only an ideal gas"});
  expect_refused(sod_scene, "--set bodies.dense.lattice=hcp",
                 {"bodies.dense.lattice", R"(expected one of "cubic", "fcc")"});
  expect_refused(sod_scene, "--set bodies.dense.velocity_field=spiral",
                 {"bodies.dense.velocity_field", R"("uniform")", R"("gresho")"});
  expect_refused(sod_scene, "--set bodies.dense.velocity_field=seeded_shear",
                 {"bodies.dense.perturbation_wavelength", "missing"});
  expect_refused(sod_scene, "--set bodies.dense.mass=1", {"unknown key 'bodies.dense.mass'"});
  expect_refused(sod_scene, "--set bodies.dense.relax=true", {"unknown key 'bodies.dense.relax'"});
  const std::string text = read(sod_scene);
  const auto without = [&](const std::string& line, const std::string& name) {
    const fs::path file = folder_ / name;
    std::string edited = text;
    edited.erase(edited.find(line), line.size());
    std::ofstream(file) << edited;
    return file;
  };
  expect_refused(without("pressure = 1.0\n", "no_pressure.toml"), "",
                 {"no_pressure.toml", "bodies.dense.pressure", "missing", "internal_energy"});
  expect_refused(without("min = [-0.5, -0.1, -0.1]\n", "no_min.toml"), "",
                 {"no_min.toml", "bodies.dense.min", "missing", "lowest corner"});
  // Too few particles for a lattice plane across the thin gas's 0.2 (its fcc cell would be 0.43).
  expect_refused(sod_scene, "--set resolution.particles=20",
                 {"resolution.particles", "region 'thin_right'", "no lattice plane fits"});
}

TEST_F(BadScene, LongValuesAreCutShortInTheMessage) {
  // A value of any length is repeated only as far as it helps to recognise it: the line still
  // names the file, the key and what was expected.
  const std::string huge(1'000'000, 'x');
  expect_refused(scene_with(R"(mass = 7.342e22)", "mass = \"" + huge + "\""), "",
                 {"edited.toml", "bodies.moon.mass", "expected a number > 0", "xxx... (1000002 bytes)"});
  EXPECT_LT(message_.size(), 400u) << message_.substr(0, 400);
  expect_refused(roche_scene, "--set render.colour_map=" + std::string(100'000, 'j'),
                 {"--set render.colour_map=jjj", "render.colour_map", "\"hot\", \"viridis\""});
  EXPECT_LT(message_.size(), 600u) << message_.substr(0, 600);
}

TEST_F(BadScene, BeemanOnBlockStepsIsRefused) {
  // Beeman's corrector (eq. 60) needs every particle's previous step; on a block time-line the
  // particles step at different times, so the combination would be wrong, and is refused.
  expect_refused(roche_scene, "--set integrator.block=true",
                 {"roche.toml", "integrator.block", "leapfrog"});
  expect_refused(scene_with(R"(\[integrator\])", "[integrator]\nblock = true"), "",
                 {"edited.toml", "integrator.block", "leapfrog"});
}

TEST_F(BadScene, SinksNeedGravityAndHydro) {
  expect_refused(roche_scene,
                 "--set sinks.enabled=true --set sinks.density_threshold=1 "
                 "--set sinks.accretion_radius=1 --set physics.gravity.enabled=false",
                 {"sinks.enabled", "physics.gravity.enabled"});
}

// A scene of point masses alone (no gas: no particles, no EOS to derive, no softening): the
// Earth about the Sun for one sidereal year, leapfrog at steps of a tenth of a day. It comes back
// to where it started to within what the two-body model leaves out (the year it keeps is the
// measured one to 2e-5, MeasuredNature): 2 pi 2e-5 AU, with room for the leapfrog's phase error
// at 3650 steps (~1e-7 of an orbit). A G wrong by 1 % would leave it 0.03 AU away.
TEST(Scene, PointMassesAloneAreAScene) {
  const fs::path file = fs::temp_directory_path() /
                        ("sphlab_point_masses_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(file) << R"(title = "Sun and Earth"
[units]
length = "AU"
mass = "M_sun"
time = "day"
[time]
end = 365.256363
[output]
interval = 365.256363
[integrator]
type = "leapfrog"
max_dt = 0.1
[bodies.sun]
kind = "point_mass"
mass = 1.0
radius = 0.00465
[bodies.earth]
kind = "point_mass"
mass = 3.00348959632e-6
radius = 4.26e-5
position = [1, 0, 0]
circular_orbit_around = "sun"
)";
  const Scene scene = load_scene(file, {});
  fs::remove(file);
  EXPECT_EQ(scene.particles, 0u);
  InitialState initial = build_initial_state(scene, [](const std::string&) {});
  ASSERT_EQ(initial.points.size(), 2u);
  EXPECT_EQ(initial.gas.size(), 0u);
  Simulation sim(initial.physics, std::move(initial.gas), std::move(initial.points));
  sim.set_time(scene.start_time);
  sim.initialise();
  const Vec3 start = sim.points()[1].position - sim.points()[0].position;
  const DriveOutcome outcome =
      drive(sim, {.start = scene.start_time, .interval = 0, .end = scene.end_time,
                  .landing = Schedule::Landing::outputs_and_end},
            {}, Observer{});
  const Vec3 end = sim.points()[1].position - sim.points()[0].position;
  EXPECT_NEAR(sim.time(), scene.end_time, 1e-6 * scene.end_time);
  EXPECT_LT((end - start).norm() / constants::AU, 2 * constants::pi * 2e-5 + 1e-5)
      << "the Earth is " << (end - start).norm() / constants::AU << " AU from its start";
  (void)outcome;
}

TEST(Scene, OverridesReplaceValuesByDottedPath) {
  const Scene scene = load_scene(roche_scene, {"resolution.particles=1500",
                                               "bodies.moon.position=[25000, 0, 0]",
                                               "render.colour_map=viridis"});
  EXPECT_EQ(scene.particles, 1500u);
  EXPECT_EQ(scene.render.colour_map, RenderSpec::ColourMap::viridis);
  const auto moon = std::find_if(scene.bodies.begin(), scene.bodies.end(),
                                 [](const BodySpec& b) { return b.name == "moon"; });
  ASSERT_NE(moon, scene.bodies.end());
  EXPECT_DOUBLE_EQ(moon->position.x(), 25000e3);  // km in the file, metres inside
  EXPECT_EQ(moon->particles, 1500u);              // the only gas body takes every particle
  // The circular velocity is added around the planet: v = sqrt(G (M + m) / d).
  EXPECT_NEAR(moon->velocity.norm(), std::sqrt(constants::G * (5.972e24 + 7.342e22) / 25000e3), 1e-6);
}

TEST(Scene, TheVelocityReconstructionIsOffUnlessNamed) {
  EXPECT_FALSE(load_scene(sod_scene, {}).physics.hydro.viscosity.reconstruct_velocity);
  EXPECT_TRUE(load_scene(sod_scene, {"physics.viscosity.reconstruction=linear"})
                  .physics.hydro.viscosity.reconstruct_velocity);
}

TEST(Scene, RenderAndCameraChoicesAreReadAsTheirNamedValues) {
  const Scene defaults = load_scene(roche_scene, {});  // names neither mode nor preset
  EXPECT_EQ(defaults.camera.mode, CameraSpec::Mode::fixed);
  EXPECT_EQ(defaults.render.mode, RenderSpec::Mode::sprites);
  EXPECT_EQ(defaults.render.preset, RenderSpec::Preset::none);

  const Scene chosen = load_scene(
      roche_scene, {"camera.mode=orbit", "camera.orbit_period=2", "render.mode=column_density",
                    "render.colour_by=speed", "render.colour_map=inferno", "render.preset=1080p"});
  EXPECT_EQ(chosen.camera.mode, CameraSpec::Mode::orbit);
  EXPECT_DOUBLE_EQ(chosen.camera.orbit_period, 2 * 3600.0);  // hours in the file
  EXPECT_EQ(chosen.render.mode, RenderSpec::Mode::column_density);
  EXPECT_EQ(chosen.render.colour_by, RenderSpec::ColourBy::speed);
  EXPECT_EQ(chosen.render.colour_map, RenderSpec::ColourMap::inferno);
  EXPECT_EQ(chosen.render.preset, RenderSpec::Preset::hd1080);

  const Scene follow = load_scene(roche_scene, {"camera.mode=follow", "camera.follow=moon",
                                                "render.colour_by=body"});
  EXPECT_EQ(follow.camera.mode, CameraSpec::Mode::follow);
  EXPECT_EQ(follow.render.colour_by, RenderSpec::ColourBy::body);
}

TEST(Scene, FormulationIsTheScenesChoiceAndTheThesisByDefault) {
  EXPECT_EQ(load_scene(roche_scene, {}).physics.hydro.formulation, hydro::Formulation::thesis);
  EXPECT_EQ(load_scene(roche_scene, {"physics.sph.formulation=grad_h"}).physics.hydro.formulation,
            hydro::Formulation::grad_h);
  EXPECT_EQ(load_scene(roche_scene, {"physics.sph.formulation=thesis"}).physics.hydro.formulation,
            hydro::Formulation::thesis);
}

TEST(Scene, KernelsAreTheScenesChoiceAndThesisPairByDefault) {
  using kernels::KernelName;
  const Scene defaults = load_scene(roche_scene, {});  // names no kernels
  EXPECT_EQ(defaults.physics.hydro.kernels.density, KernelName::poly6);
  EXPECT_EQ(defaults.physics.hydro.kernels.gradient, KernelName::spiky);
  const std::pair<const char*, KernelName> every[] = {{"poly6", KernelName::poly6},
                                                      {"spiky", KernelName::spiky},
                                                      {"cubic_spline", KernelName::cubic_spline},
                                                      {"wendland_c2", KernelName::wendland_c2},
                                                      {"wendland_c4", KernelName::wendland_c4}};
  for (const auto& [name, kernel] : every) {
    const Scene chosen = load_scene(roche_scene, {std::string("physics.kernels.density=") + name,
                                                  std::string("physics.kernels.gradient=") + name});
    EXPECT_EQ(chosen.physics.hydro.kernels.density, kernel) << name;
    EXPECT_EQ(chosen.physics.hydro.kernels.gradient, kernel) << name;
    EXPECT_EQ(kernels::kernel_name(kernel), name);
  }
  // One may be given without the other, which keeps its default.
  const Scene one = load_scene(roche_scene, {"physics.kernels.gradient=wendland_c2"});
  EXPECT_EQ(one.physics.hydro.kernels.density, KernelName::poly6);
  EXPECT_EQ(one.physics.hydro.kernels.gradient, KernelName::wendland_c2);
}

TEST(Scene, DomainIsOpenSpaceUnlessTheSceneMakesItPeriodic) {
  EXPECT_FALSE(load_scene(roche_scene, {}).physics.domain.periodic);
  const Scene centred = load_scene_text("periodic.toml", periodic_scene, {});
  const Domain& d = centred.physics.domain;
  EXPECT_TRUE(d.periodic);
  EXPECT_EQ(d.box, Vec3(4e3, 3e3, 5e3));            // km in the file, metres inside
  EXPECT_EQ(d.origin, Vec3(-2e3, -1.5e3, -2.5e3));  // centred on the scene's origin by default
  const Scene cornered =
      load_scene_text("periodic.toml", periodic_scene,
                      {"domain.origin=[-1.5, -1.25, 0]", "bodies.gas.position=[0.5, 0.25, 3]"});
  EXPECT_EQ(cornered.physics.domain.origin, Vec3(-1.5e3, -1.25e3, 0));
  // Without periodic = true the box is read (and checked) but nothing is periodic.
  const Scene off = load_scene_text("periodic.toml", periodic_scene, {"domain.periodic=false"});
  EXPECT_FALSE(off.physics.domain.periodic);
}

TEST(Scene, APeriodicSceneRunsInsideItsBox) {
  // The sphere (radius 1 km, centred) drifts at 0.5 km/s towards the +x face at 2 km and
  // expands at its 0.3 km/s sound speed; in 3 s its front crosses the face and comes back in
  // at -2 km. Every particle stays in the box, with each integrator (block steps too, where a
  // woken particle's shortened step moves it after its drift). With global steps, no gravity
  // and pair terms antisymmetric across the faces, the momentum stays the drift's, M v, to
  // round-off (block steps kick neighbours at different times, so theirs is not exact).
  for (const std::string integrator : {"leapfrog", "beeman", "block"}) {
    std::vector<std::string> sets = {"integrator.type=" + integrator};
    if (integrator == "block") sets = {"integrator.type=leapfrog", "integrator.block=true"};
    const Scene scene = load_scene_text("periodic.toml", periodic_scene, sets);
    InitialState state = build_initial_state(scene, [](const std::string&) {});
    EXPECT_EQ(state.physics.domain.box, scene.physics.domain.box);
    Simulation sim(state.physics, std::move(state.gas), std::move(state.points));
    sim.initialise(false);
    const Diagnostics start = sim.diagnostics();
    const double drift = 500.0 * 1e9;  // M v, kg m/s
    EXPECT_NEAR(start.momentum.x(), drift, 1e-12 * drift);
    while (sim.time() < 3.0) sim.step(3.0 - sim.time());
    EXPECT_GT(sim.steps(), 2) << integrator;
    const Domain& d = sim.config().domain;
    for (const Vec3& x : sim.gas().position)
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(x[k], d.origin[k]) << integrator;
        ASSERT_LE(x[k], d.origin[k] + d.box[k]) << integrator;
      }
    std::size_t crossed = 0;
    for (const Vec3& x : sim.gas().position) crossed += x.x() < -1.5e3;
    EXPECT_GT(crossed, 10u) << integrator;
    const Diagnostics end = sim.diagnostics();
    if (integrator != "block") {
      EXPECT_LE((end.momentum - start.momentum).norm(), 1e-12 * drift) << integrator;
    }
    for (double h : sim.gas().smoothing_length) ASSERT_LE(h, d.max_support()) << integrator;
  }
}

TEST(Scene, UnitsAreConvertedToSI) {
  const Scene scene = load_scene(roche_scene, {});
  EXPECT_DOUBLE_EQ(scene.end_time, 9.6 * 3600);
  EXPECT_DOUBLE_EQ(scene.output_interval, 0.03 * 3600);
  EXPECT_DOUBLE_EQ(scene.physics.hydro.smoothing.h_max, 2000e3);
  EXPECT_EQ(scene.frame_count(), 321u);
}

}  // namespace
}  // namespace sphlab

namespace sphlab {
namespace {

// A scene turns modules on; the engine runs only those: with hydro off no neighbour search or
// density is done (densities stay zero), with gravity off no potential exists.
TEST(Scene, PhysicsModulesAreOnlyThoseTheSceneNames) {
  const auto run_one_step = [](std::vector<std::string> sets) {
    sets.push_back("resolution.particles=400");
    sets.push_back("bodies.moon.relax=false");
    const Scene scene = load_scene(roche_scene, sets);
    InitialState state = build_initial_state(scene, [](const std::string&) {});
    Simulation sim(state.physics, std::move(state.gas), std::move(state.points));
    sim.initialise(true);
    sim.step(60.0);
    return sim;
  };
  const Simulation no_hydro = run_one_step({"physics.sph.enabled=false"});
  EXPECT_FALSE(no_hydro.config().hydro.enabled);
  for (double rho : no_hydro.gas().density) ASSERT_EQ(rho, 0.0);
  for (double du : no_hydro.gas().internal_energy_rate) ASSERT_EQ(du, 0.0);
  EXPECT_LT(no_hydro.diagnostics().potential_energy, 0.0);  // gravity still acts

  const Simulation no_gravity = run_one_step({"physics.gravity.enabled=false"});
  EXPECT_EQ(no_gravity.diagnostics().potential_energy, 0.0);
  for (double phi : no_gravity.gas().potential) ASSERT_EQ(phi, 0.0);
  EXPECT_GT(no_gravity.gas().density.front(), 0.0);  // hydro still acts
}

}  // namespace
}  // namespace sphlab

namespace sphlab {
namespace {

const fs::path sedov_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "sedov_taylor.toml";
const fs::path noh_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "tests" / "noh.toml";

TEST_F(BadScene, BlastsAndConvergingFieldsMustBeWellFormed) {
  expect_refused(sedov_scene, "--set bodies.gas.blast_energy=-1",
                 {"sedov_taylor.toml", "bodies.gas.blast_energy", "expected a number > 0"});
  expect_refused(sedov_scene, "--set bodies.gas.blast_particles=0",
                 {"bodies.gas.blast_particles", "an integer in [1,"});
  expect_refused(sedov_scene, "--set bodies.gas.blast_particles=2.5",
                 {"bodies.gas.blast_particles", "an integer"});
  expect_refused(sedov_scene, "--set bodies.gas.blast_centre=[0.6,0,0]",
                 {"bodies.gas.blast_centre", "a point inside the region"});
  expect_refused(sedov_scene, "--set bodies.gas.blast_energy=1e30",
                 {"bodies.gas.blast_energy", "faster than light"});
  const std::string text = read(sedov_scene);
  const fs::path no_energy = folder_ / "no_energy.toml";
  std::string edited = text;
  const std::string line = "blast_energy = 1.0";
  edited.erase(edited.find(line), edited.find('\n', edited.find(line)) - edited.find(line));
  std::ofstream(no_energy) << edited;
  expect_refused(no_energy, "", {"no_energy.toml", "bodies.gas.blast_energy", "missing"});

  expect_refused(noh_scene, "--set bodies.gas.converging_speed=-1",
                 {"noh.toml", "bodies.gas.converging_speed", "expected a number > 0"});
  expect_refused(noh_scene, "--set bodies.gas.converging_speed=1e9",
                 {"bodies.gas.converging_speed", "faster than light"});
  expect_refused(noh_scene, "--set bodies.gas.converging_centre=[0,0,2]",
                 {"bodies.gas.converging_centre", "a point inside the region"});
  expect_refused(noh_scene, "--set bodies.gas.velocity=[1,0,0]",
                 {"unknown key 'bodies.gas.velocity'"});
  expect_refused(noh_scene, "--set bodies.gas.velocity_field=vortex",
                 {"bodies.gas.velocity_field", R"("uniform", "converging")"});
}

// A refusal repeats what the user gave; a line end or a terminal escape in it must not break the
// one line it promises or recolour the terminal (the scene-reader fuzzer's finding).
TEST(Scene, ARefusalEchoingControlBytesIsOneLineWithThemEscaped) {
  try {
    load_scene_text("periodic.toml", periodic_scene, {"units.length=\"km\\n\\u001b[31mkm\""});
    FAIL() << "a unit named km<newline><ESC>[31mkm was accepted";
  } catch (const SceneError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("units.length"), std::string::npos) << message;
    EXPECT_NE(message.find("km\\n\\x1b[31mkm"), std::string::npos) << message;
    for (const char c : message)
      ASSERT_TRUE(static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) << message;
  }
}

}  // namespace
}  // namespace sphlab
