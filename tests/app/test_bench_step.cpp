// `sphlab bench step` as a user runs it: one JSON object with the phases of the step, which add
// up to the measured total.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/scratch_folder.hpp"

namespace sphlab::app {
namespace {

namespace fs = std::filesystem;

TEST(BenchStep, JsonHasThePhasesAndTheyAddUpToTheTotal) {
  const testing::ScratchFolder folder{"sphlab-test-bench-step"};
  const fs::path out = folder.path() / "stdout.txt";
  const fs::path scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";
  // A small moon, relaxed here rather than taken from (or written to) the cache.
  const std::string command = std::string(SPHLAB_BINARY) + " bench step --scene '" +
                              scene.string() + "' --particles 500 --set cache_relaxed_bodies=false" +
                              " --steps 6 --json > '" + out.string() + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  std::ifstream in(out);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const nlohmann::json j = nlohmann::json::parse(text);
  for (const char* key : {"scene", "n", "steps", "seconds", "updates_per_second", "peak_rss_bytes",
                          "bytes_per_particle", "phases"})
    ASSERT_TRUE(j.contains(key)) << key << " in " << text;
  EXPECT_EQ(j["scene"], "roche");
  EXPECT_EQ(j["steps"], 6);
  EXPECT_GT(j["n"].get<int>(), 400);
  EXPECT_GT(j["updates_per_second"].get<double>(), 0);
  EXPECT_GT(j["peak_rss_bytes"].get<double>(), 1e6);
  const double seconds = j["seconds"].get<double>();
  double sum = 0;
  for (const char* phase : {"tree", "neighbours", "smoothing", "density", "eos", "hydro_forces",
                            "gravity", "integration", "sinks", "output", "driver"}) {
    ASSERT_TRUE(j["phases"].contains(phase)) << phase;
    const double s = j["phases"][phase].get<double>();
    EXPECT_GE(s, 0) << phase;
    sum += s;
  }
  EXPECT_GT(j["phases"]["density"].get<double>(), 0);
  EXPECT_GT(j["phases"]["hydro_forces"].get<double>(), 0);
  // `driver` is the rest of the total, so the phases reach it unless the timed phases overran
  // the total, which a clock that is read in order cannot do beyond its resolution.
  EXPECT_NEAR(sum, seconds, 1e-3 + 0.01 * seconds);
}

}  // namespace
}  // namespace sphlab::app
