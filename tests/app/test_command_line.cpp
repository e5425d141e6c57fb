// The program's refusals, as a user meets them: every bad command line, environment, output
// folder or --compare report ends with exit status 2, one line on stderr naming what was wrong and
// what was expected, and nothing written.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "sim/app/run_folder.hpp"
#include "tests/support/sanitizers.hpp"
#include "tests/support/scratch_folder.hpp"
#include "tests/support/text_file.hpp"

namespace sphlab::app {
namespace {

namespace fs = std::filesystem;

const fs::path roche_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";

using testing::quote;
const auto read = testing::read_file;

class CommandLine : public ::testing::Test {
 protected:
  // Runs `[ENV] sphlab ARGS` through the shell (`prefix` may set limits or variables); keeps
  // stdout and stderr apart and returns the exit status (-1 for a crash).
  int sphlab(const std::string& args, const std::string& prefix = "") {
    const fs::path out = scratch_ / "stdout.txt", err = scratch_ / "stderr.txt";
    const std::string command = prefix + " " + SPHLAB_BINARY + " " + args + " > " +
                                quote(out.string()) + " 2> " + quote(err.string());
    const int status = std::system(command.c_str());
    stdout_ = read(out);
    stderr_ = read(err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void expect_refused(const std::string& args, std::initializer_list<std::string> mentions,
                      const std::string& prefix = "") {
    EXPECT_EQ(sphlab(args, prefix), 2) << args << "\n" << stderr_;
    for (const std::string& text : mentions)
      EXPECT_NE(stderr_.find(text), std::string::npos)
          << "message lacks '" << text << "': " << stderr_;
    EXPECT_EQ(std::count(stderr_.begin(), stderr_.end(), '\n'), 1) << "one line: " << stderr_;
    EXPECT_LT(stderr_.size(), 400u) << "a short line: " << stderr_;
    EXPECT_FALSE(fs::exists(out())) << "the refused command made its output folder";
  }

  std::string run_roche(const std::string& more = "") const {
    return "run " + quote(roche_scene.string()) + " --out " + quote(out().string()) + " " + more;
  }
  fs::path out() const { return scratch_ / "out"; }

  const testing::ScratchFolder folder_{"sphlab-test-cli"};
  const fs::path& scratch_ = folder_.path();
  std::string stdout_, stderr_;
};

TEST_F(CommandLine, ThreadCountsTheMachineCannotRunAreRefused) {
  // 0 once printed a range up to 1.8e308, and 100000 crashed inside libgomp.
  for (const std::string count : {"0", "100000", "-2", "lots", "99999999999999999999999"})
    expect_refused(run_roche("--threads=" + count),
                   {"--threads", "expected a whole number", "from 1 to"});
  expect_refused("--threads 100000 validate --quick --out " + quote(out().string()), {"--threads"});
  expect_refused(run_roche(), {"OMP_NUM_THREADS", "from 1 to"}, "OMP_NUM_THREADS=100000");
}

TEST_F(CommandLine, EmptyOutputFolderIsRefused) {
  expect_refused("run " + quote(roche_scene.string()) + " --out ''", {"--out", "folder name"});
  expect_refused("validate --quick --out ''", {"--out", "folder name"});
}

TEST_F(CommandLine, ParticlesBeyondTheMemoryAreRefusedBeforeAllocating) {
#if SPHLAB_SANITIZED
  GTEST_SKIP() << "sanitizer runtimes reserve more address space than the limit this test sets";
#else
  // An address-space limit of 3 GB stands for a small machine: ten million particles need
  // several times that, and are refused with the estimate before any of them exists.
  expect_refused(run_roche("--set resolution.particles=10000000"),
                 {"roche.toml", "resolution.particles = 10000000", "needs ~", "GB", "ulimit -v"},
                 "ulimit -v 3000000;");
#endif
}

TEST_F(CommandLine, RunIntoAFolderAnotherRunHoldsIsRefusedAtOnce) {
  const RunFolder held(out());  // as a run in progress holds it
  EXPECT_EQ(sphlab(run_roche()), 2) << stderr_;
  EXPECT_NE(stderr_.find("in use by another sphlab run"), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("pid " + std::to_string(::getpid())), std::string::npos) << stderr_;
  EXPECT_EQ(std::count(stderr_.begin(), stderr_.end(), '\n'), 1) << stderr_;
  std::size_t entries = 0;
  for (const auto& entry : fs::directory_iterator(out())) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), RunFolder::lock_name) << "the refused run wrote into it";
  }
  EXPECT_EQ(entries, 1u);
}

// The renderer and encoder are a plugin beside the program, loaded when a command first draws:
// a copy of the program without it still refuses bad input and prints its help, and a command
// that draws fails as the renderer failing does (exit 1, one line naming the plugin).
TEST_F(CommandLine, CommandsThatDrawNothingRunWithoutTheRenderer) {
  const fs::path lone = scratch_ / "lone" / "sphlab";
  fs::create_directories(lone.parent_path());
  fs::copy_file(SPHLAB_BINARY, lone);
  const auto run = [&](const std::string& args) {
    const std::string command = quote(lone.string()) + " " + args + " > " +
                                quote((scratch_ / "stdout.txt").string()) + " 2> " +
                                quote((scratch_ / "stderr.txt").string());
    const int status = std::system(command.c_str());
    stderr_ = read(scratch_ / "stderr.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run("--help"), 0) << stderr_;
  EXPECT_EQ(run(run_roche("--set resolution.particles=nan")), 2) << stderr_;
  EXPECT_NE(stderr_.find("resolution.particles"), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(out()));
  EXPECT_EQ(run("bench render --n 100 --width 64 --height 64 --frames 1 --no-encode"), 1) << stderr_;
  EXPECT_NE(stderr_.find("cannot load the renderer"), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("libsphlab_media.so"), std::string::npos) << stderr_;
  EXPECT_EQ(std::count(stderr_.begin(), stderr_.end(), '\n'), 1) << stderr_;
}

TEST_F(CommandLine, ALongTitleIsNotEchoedWhole) {
  // 10 MB, far longer than a line is read and than an HDF5 object header holds (the snapshots
  // keep it whole all the same).
  const fs::path scene = scratch_ / "titled.toml";
  const std::string title(10'000'000, 'T');
  std::ofstream(scene) << std::regex_replace(read(roche_scene), std::regex("title = \"[^\"]*\""),
                                             "title = \"" + title + "\"",
                                             std::regex_constants::format_first_only);
  // A short run with another title drawn on the frames: only the echo on stderr is tested.
  EXPECT_EQ(sphlab("run " + quote(scene.string()) + " --out " + quote(out().string()) +
                   " --set resolution.particles=300 --set bodies.moon.relax=false"
                   " --set time.end=0.03 --set render.title=short"),
            0)
      << stderr_.substr(0, 2000);
  EXPECT_LT(stderr_.size(), 10000u) << "the title was echoed whole";
  EXPECT_NE(stderr_.find("TTTTTTTTTT... (10000000 bytes)"), std::string::npos)
      << stderr_.substr(0, 500);
}

class CompareWith : public CommandLine {
 protected:
  // `validate --compare FILE` with `text` in FILE: refused before any case runs.
  void expect_compare_refused(const std::string& text,
                              std::initializer_list<std::string> mentions) {
    const fs::path old = scratch_ / "old.json";
    std::ofstream(old, std::ios::binary) << text;
    expect_refused("validate --quick --only kernel_consistency --out " + quote(out().string()) +
                       " --compare " + quote(old.string()),
                   mentions);
    EXPECT_EQ(stdout_.find("[1/"), std::string::npos) << "a case ran first: " << stdout_;
  }

  // A report as report_json writes it, with one case of one passed check.
  static nlohmann::json report() {
    return nlohmann::json::parse(R"({
      "format": "sphlab-validation-report", "version": 1, "date": "2026-12-14T00:00:00Z",
      "cases": [{"name": "kernel_consistency", "checks": [
        {"name": "normalisation", "metric": "m", "value": 1e-6, "comparison": "<=",
         "tolerance": 1e-3, "expected": 0, "passed": true, "run": true, "noise": 0.05}]}]})");
  }
};

TEST_F(CompareWith, UnreadableOrMalformedReportsAreRefusedBeforeRunning) {
  expect_compare_refused("", {"--compare", "old.json", "empty"});
  const std::string whole = report().dump();
  expect_compare_refused(whole.substr(0, whole.size() / 2), {"old.json", "not JSON"});
  expect_compare_refused("\x7f garbage \x01", {"old.json", "not JSON"});
  const fs::path folder = scratch_ / "a-folder.json";
  fs::create_directory(folder);
  expect_refused(
      "validate --quick --out " + quote(out().string()) + " --compare " + quote(folder.string()),
      {"--compare", "a folder"});
  expect_refused("validate --quick --out " + quote(out().string()) + " --compare " +
                     quote((scratch_ / "absent.json").string()),
                 {"--compare", "absent.json", "No such file"});
}

TEST_F(CompareWith, ReportsOfAnotherSchemaOrVersionAreRefused) {
  // Each of these was once read as a report with nothing to compare ("0 metric(s) worse").
  nlohmann::json no_cases = report();
  no_cases.erase("cases");
  expect_compare_refused(no_cases.dump(), {"cases", "expected an array"});
  nlohmann::json future = report();
  future["version"] = 99;
  expect_compare_refused(future.dump(), {"version", "99"});
  for (const nlohmann::json& value : {nlohmann::json("0.001"), nlohmann::json(nullptr)}) {
    nlohmann::json bad = report();
    bad["cases"][0]["checks"][0]["value"] = value;
    expect_compare_refused(bad.dump(), {"cases[0].checks[0].value", "expected a number"});
  }
  nlohmann::json missing = report();
  missing["cases"][0]["checks"][0].erase("value");
  expect_compare_refused(missing.dump(), {"cases[0].checks[0].value", "missing"});
}

}  // namespace
}  // namespace sphlab::app
