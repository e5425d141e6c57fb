// A run owns its output folder: a second claim is refused naming the holder, a holder that died
// blocks nobody, and a folder the run made is taken away again when nothing was written into it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "sim/app/run_folder.hpp"
#include "tests/support/scratch_folder.hpp"

namespace sphlab::app {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class RunFolderTest : public ::testing::Test {
 protected:
  // The message of the FolderError that claiming `folder` throws, or "" if it does not.
  static std::string refusal(const fs::path& folder) {
    try {
      RunFolder claimed(folder);
    } catch (const FolderError& error) {
      return error.what();
    }
    return "";
  }

  // Forks a process that claims `folder` and then does `then()`: it holds the folder until it
  // is killed (`release` false: the claim is never given back) or until `then` returns and it
  // exits 0. Returns its pid once it holds the folder, -1 if it could not start.
  template <class Then>
  static pid_t child_holding(const fs::path& folder, bool release, Then then) {
    int ready[2];
    if (::pipe(ready) != 0) return -1;
    const pid_t child = ::fork();
    if (child == 0) {
      auto* held = new RunFolder(folder);
      const char byte = 1;
      if (::write(ready[1], &byte, 1) != 1) ::_exit(1);
      then();
      if (release) delete held;
      ::_exit(0);
    }
    char byte = 0;
    const bool holds = child > 0 && ::read(ready[0], &byte, 1) == 1;
    ::close(ready[0]);
    ::close(ready[1]);
    return holds ? child : -1;
  }

  const testing::ScratchFolder folder_{"sphlab-test-folder"};
  const fs::path& scratch_ = folder_.path();
};

TEST_F(RunFolderTest, HoldsALockNamingItsRunAndTakesAwayTheEmptyFoldersItMade) {
  const fs::path folder = scratch_ / "output" / "roche";
  {
    const RunFolder claimed(folder);
    EXPECT_EQ(claimed.path(), folder);
    ASSERT_TRUE(fs::is_directory(folder));
    const std::string holder = read(folder / RunFolder::lock_name);
    EXPECT_NE(holder.find("pid " + std::to_string(::getpid())), std::string::npos) << holder;
    EXPECT_NE(holder.find("started "), std::string::npos) << holder;
  }
  EXPECT_FALSE(fs::exists(scratch_ / "output"))
      << "both levels were made by the run, and are empty";
  EXPECT_TRUE(fs::exists(scratch_));

  // A failed run may have made its frames/ and snapshots/ without writing into them.
  {
    const RunFolder claimed(folder);
    fs::create_directories(folder / "frames");
    fs::create_directories(folder / "snapshots" / "deeper");
  }
  EXPECT_FALSE(fs::exists(scratch_ / "output")) << "empty subfolders leave nothing worth keeping";
}

TEST_F(RunFolderTest, KeepsWhatTheRunWroteAndFoldersThatWereThere) {
  const fs::path kept = scratch_ / "kept";
  {
    const RunFolder claimed(kept);
    fs::create_directories(kept / "frames");
    std::ofstream(kept / "frames" / "frame_000000.png") << "png";
    fs::create_directories(kept / "snapshots");
  }
  EXPECT_TRUE(fs::exists(kept / "frames" / "frame_000000.png"));
  EXPECT_TRUE(fs::is_directory(kept / "snapshots"))
      << "a run that wrote files keeps its folder whole";
  EXPECT_FALSE(fs::exists(kept / RunFolder::lock_name)) << "the lock file goes with the run";

  const fs::path existing = scratch_ / "existing";
  fs::create_directory(existing);
  { const RunFolder claimed(existing); }
  EXPECT_TRUE(fs::is_directory(existing)) << "an empty folder the run did not make is left alone";
  EXPECT_TRUE(fs::is_empty(existing));
}

TEST_F(RunFolderTest, SecondClaimIsRefusedNamingTheHolder) {
  const fs::path folder = scratch_ / "same";
  {
    const RunFolder first(folder);
    // flock locks belong to each opening of the file, so a second claim conflicts even from
    // this process, as one from another run would.
    const std::string message = refusal(folder);
    EXPECT_NE(message.find("in use by another sphlab run"), std::string::npos) << message;
    EXPECT_NE(message.find("pid " + std::to_string(::getpid())), std::string::npos) << message;
    EXPECT_NE(message.find(folder.string()), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    EXPECT_TRUE(fs::exists(folder / RunFolder::lock_name)) << "the refused claim left the lock";
  }
  EXPECT_EQ(refusal(folder), "") << "free again once the first run is done";
}

TEST_F(RunFolderTest, AHolderThatWasKilledBlocksNobody) {
  const fs::path folder = scratch_ / "killed";
  const pid_t child = child_holding(folder, false, [] { ::pause(); });
  ASSERT_GT(child, 0);
  EXPECT_NE(refusal(folder).find("pid " + std::to_string(child)), std::string::npos);
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  ASSERT_TRUE(fs::exists(folder / RunFolder::lock_name)) << "the killed run could not clean up";
  const RunFolder next(folder);
  EXPECT_NE(read(folder / RunFolder::lock_name).find("pid " + std::to_string(::getpid())),
            std::string::npos);
}

// The grace a claim waits for a killed holder's lock to drop is not for a live run that is about
// to end: two runs started together into one folder must not both succeed, one after the other.
TEST_F(RunFolderTest, ALiveHolderIsRefusedAtOnceEvenIfItEndsWithinTheGrace) {
  const fs::path folder = scratch_ / "ending";
  // It ends well inside the 1.5 s a claim would wait for a holder that is being killed.
  const pid_t child = child_holding(folder, true, [] { ::usleep(1000 * 1000); });
  ASSERT_GT(child, 0);
  const std::string message = refusal(folder);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_NE(message.find("in use by another sphlab run (pid " + std::to_string(child)),
            std::string::npos)
      << "claimed after the holder ended instead of refusing: '" << message << "'";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST_F(RunFolderTest, WhatCannotBeAFolderIsRefusedClearly) {
  EXPECT_NE(refusal("").find("expected a folder name"), std::string::npos);

  const fs::path file = scratch_ / "a-file";
  std::ofstream(file) << "x";
  EXPECT_NE(refusal(file).find("exists and is not a folder"), std::string::npos);
  EXPECT_NE(refusal(file / "below").find("cannot create"), std::string::npos);
  EXPECT_EQ(read(file), "x");

  // A lock file that is a link is not followed, so its target is never truncated.
  const fs::path folder = scratch_ / "planted";
  fs::create_directory(folder);
  fs::create_symlink(file, folder / RunFolder::lock_name);
  EXPECT_NE(refusal(folder).find(RunFolder::lock_name), std::string::npos);
  EXPECT_EQ(read(file), "x");
}

}  // namespace
}  // namespace sphlab::app
