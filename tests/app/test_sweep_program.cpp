// `sphlab sweep` through the program, as a lecturer meets it: a bad --vary value is refused
// (exit 2 naming the member and key) before any folder exists; --dry-run records every member
// pending and runs nothing; a sweep interrupted after its first member finished, run again with
// the same command, runs only the members that were not done; a member that goes unstable is
// marked failed with its diagnosis while the others finish, and the sweep exits 1.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/support/scratch_folder.hpp"
#include "tests/support/text_file.hpp"

namespace sphlab::app {
namespace {

namespace fs = std::filesystem;

const fs::path roche_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";

const auto read = testing::read_file;

// Three tiny Roche members (300 particles, a 64x36 movie, 0.3 h): a few seconds each here.
std::string tiny_members(const fs::path& out, int jobs = 1) {
  return roche_scene.string() +
         " --vary 'bodies.moon.position=[11000,0,0],[14700,0,0],[22000,0,0]'"
         " --set resolution.particles=300 --set resolution.width=64 --set resolution.height=36"
         " --set time.end=0.3 --set output.interval=0.05 --threads 2 --jobs " + std::to_string(jobs) +
         " --out " + out.string();
}

class SweepProgram : public ::testing::Test {
 protected:
  // `sphlab ARGS` with its own relaxed-body cache, stdout and stderr to files; the exit status.
  int sphlab(const std::string& args) {
    const std::string command = "SPHLAB_CACHE=" + (scratch_ / "cache").string() + " " +
                                SPHLAB_BINARY + " " + args + " > " +
                                (scratch_ / "stdout.txt").string() + " 2> " +
                                (scratch_ / "stderr.txt").string();
    const int status = std::system(command.c_str());
    stderr_ = read(scratch_ / "stderr.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  nlohmann::json manifest(const fs::path& out) {
    return nlohmann::json::parse(read(out / "sweep.json"));
  }

  testing::ScratchFolder scratch_{"sphlab-sweep"};
  std::string stderr_;
};

TEST_F(SweepProgram, BadVaryValueExits2NamingTheMemberBeforeAnythingIsWritten) {
  const fs::path out = scratch_ / "sweep";
  EXPECT_EQ(sphlab("sweep " + roche_scene.string() +
                   " --vary resolution.particles=300,-5 --out " + out.string()),
            2);
  EXPECT_NE(stderr_.find("sweep member 1 (resolution.particles=-5)"), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("resolution.particles"), std::string::npos);
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written for a refused sweep";

  EXPECT_EQ(sphlab("sweep " + roche_scene.string() + " --vary collision.sped=1,2 --out " +
                   out.string()),
            2);
  EXPECT_NE(stderr_.find("sweep member 0"), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(sphlab("sweep " + roche_scene.string() + " --vary seed=1,2 --vary seed=3 --out " +
                   out.string()),
            2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(SweepProgram, DryRunRecordsEveryMemberPendingAndRunsNothing) {
  const fs::path out = scratch_ / "sweep";
  ASSERT_EQ(sphlab("sweep " + tiny_members(out) + " --dry-run"), 0) << stderr_;
  const auto m = manifest(out);
  ASSERT_EQ(m["members"].size(), 3u);
  for (const auto& member : m["members"]) {
    EXPECT_EQ(member["state"], "pending");
    EXPECT_NE(member["command"].get<std::string>().find(" run "), std::string::npos);
  }
  EXPECT_EQ(m["members"][2]["folder"], "runs/2_bodies.moon.position=22000_0_0");
  EXPECT_FALSE(fs::exists(out / "runs"));
  const std::string lines = read(out / "members.txt");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 3) << lines;
}

TEST_F(SweepProgram, SlurmDryRunWritesAJobArrayAndAnAfterokCollectJob) {
  const fs::path out = scratch_ / "sweep";
  ASSERT_EQ(sphlab("sweep " + tiny_members(out, 2) + " --vary seed=1,2 --backend slurm "
                   "--slurm-args --time=10:00 --dry-run"),
            0)
      << stderr_;
  const std::string array = read(out / "sweep.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=0-5%2\n"), std::string::npos) << array;  // 3 x 2 members
  EXPECT_NE(array.find("sweep-member"), std::string::npos);
  EXPECT_NE(array.find("$SLURM_ARRAY_TASK_ID"), std::string::npos);
  EXPECT_NE(read(out / "collect.sbatch").find("sweep-collect"), std::string::npos);
  // Printed, not submitted: the array's id feeds the collect job's dependency.
  EXPECT_NE(stderr_.find("--dependency=afterok:$id"), std::string::npos) << stderr_;
  EXPECT_NE(stderr_.find("--time=10:00"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "runs"));
}

TEST_F(SweepProgram, RerunAfterAnInterruptRunsOnlyTheMembersNotDone) {
  const fs::path out = scratch_ / "sweep";
  // Started in its own process group, which then gets SIGINT as a terminal's Ctrl-C sends it,
  // as soon as the first member is done.
  const std::string command = "SPHLAB_CACHE=" + (scratch_ / "cache").string() + " exec " +
                              SPHLAB_BINARY + " sweep " + tiny_members(out) + " > " +
                              (scratch_ / "first.txt").string() + " 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  bool first_done = false;
  while (!first_done && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      first_done = manifest(out)["members"][0]["state"] == "done";
    } catch (...) {  // not written yet, or being renamed
    }
  }
  ASSERT_TRUE(first_done) << read(scratch_ / "first.txt");
  kill(-pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << read(scratch_ / "first.txt");
  auto m = manifest(out);
  EXPECT_EQ(m["members"][0]["state"], "done");
  EXPECT_NE(m["members"][2]["state"], "done");
  EXPECT_FALSE(fs::exists(out / "sweep.csv")) << "an unfinished sweep has no table yet";

  ASSERT_EQ(sphlab("sweep " + tiny_members(out)), 0) << stderr_;
  m = manifest(out);
  for (const auto& member : m["members"]) {
    EXPECT_EQ(member["state"], "done");
    EXPECT_TRUE(member["outcomes"].contains("bound_fraction"));
  }
  // The first member's log holds the one command it ran: the re-run did not run it again.
  const std::string log = read(out / m["members"][0]["folder"].get<std::string>() / "sweep_member.log");
  EXPECT_EQ(std::count(log.begin(), log.end(), '#'), 1) << log;
  const std::string csv = read(out / "sweep.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_TRUE(fs::exists(out / "sweep.html"));
}

TEST_F(SweepProgram, UnstableMemberIsFailedWithItsDiagnosisAndTheOthersFinish) {
  const fs::path out = scratch_ / "sweep";
  // An energy bound no run meets: member 1 stops as unstable at its first check.
  EXPECT_EQ(sphlab("sweep " + roche_scene.string() +
                   " --vary integrator.max_energy_error=0.1,1e-15 --set resolution.particles=300"
                   " --set resolution.width=64 --set resolution.height=36 --set time.end=0.2"
                   " --jobs 2 --threads 2 --out " + out.string()),
            1)
      << stderr_;
  const auto m = manifest(out);
  EXPECT_EQ(m["members"][0]["state"], "done");
  EXPECT_EQ(m["members"][1]["state"], "failed");
  EXPECT_NE(m["members"][1]["message"].get<std::string>().find("unstable"), std::string::npos)
      << m["members"][1].dump();
  const std::string csv = read(out / "sweep.csv");
  EXPECT_NE(csv.find(",failed,"), std::string::npos) << csv;
}

}  // namespace
}  // namespace sphlab::app
