// A run is reproducible bit for bit at a given thread count: no sum's order may depend on which
// thread finished first. The star-forming collapse exercises block steps, sink formation and
// accretion, fmm gravity and the threaded SPH loops.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// steps.log without its last column, the step's wall time.
std::string without_wall_times(const std::string& log) {
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(' ')) + '\n';
  return out;
}

fs::path run_collapse(const fs::path& folder, const fs::path& cache, int threads) {
  const fs::path scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "collapse.toml";
  const std::string command = "SPHLAB_CACHE='" + cache.string() + "' " + SPHLAB_BINARY +
                              " run '" + scene.string() +
                              "' --threads " + std::to_string(threads) +
                              " --set resolution.particles=3000 "
                              "--set resolution.width=320 --set resolution.height=180 --out '" +
                              folder.string() + "' > '" + folder.string() + ".out' 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  return folder;
}

// Two threads are the machine's; three are the fewest whose partial sums an arrival-order
// reduction could add in different orders (two sums add the same either way round).
class Determinism : public testing::TestWithParam<int> {};

TEST_P(Determinism, TwoRunsWriteTheSameOutputs) {
  const int threads = GetParam();
  const fs::path root = fs::temp_directory_path() /
                        ("sphlab-determinism-" + std::to_string(getpid()) + "-" + std::to_string(threads));
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path a = run_collapse(root / "a", root / "cache", threads);
  const fs::path b = run_collapse(root / "b", root / "cache", threads);
  const std::string csv_a = read(a / "diagnostics.csv"), csv_b = read(b / "diagnostics.csv");
  ASSERT_FALSE(csv_a.empty());
  EXPECT_EQ(csv_a, csv_b) << "diagnostics.csv differs between two identical runs";
  EXPECT_EQ(without_wall_times(read(a / "steps.log")), without_wall_times(read(b / "steps.log")));
  // The scene forms a star: sinks and accretion are part of what must repeat.
  EXPECT_NE(read(root / "a.out").find("sinks: 1 formed"), std::string::npos) << read(root / "a.out");
  fs::remove_all(root);
}

INSTANTIATE_TEST_SUITE_P(Threads, Determinism, testing::Values(2, 3),
                         [](const testing::TestParamInfo<int>& info) {
                           return std::to_string(info.param) + "Threads";
                         });

}  // namespace
