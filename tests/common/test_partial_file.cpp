// Files written under a temporary name and renamed when complete: whatever fails on the way (a
// full disk, a rename that cannot be made, an object destroyed unfinished), nothing is left
// under the final name and no partial file survives.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/partial_file.hpp"
#include "tests/support/scratch_folder.hpp"

namespace sphlab {
namespace {

namespace fs = std::filesystem;

class PartialFileTest : public ::testing::Test {
 protected:
  std::size_t entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder_)) ++n;
    return n;
  }

  // Puts a link to /dev/full where `destination`'s partial file goes: every write that reaches
  // it fails with ENOSPC, as on a full disk.
  bool partial_on_a_full_disk(const fs::path& destination) const {
    if (!fs::exists("/dev/full")) return false;
    fs::create_symlink("/dev/full", partial_path_for(destination));
    return true;
  }

  const testing::ScratchFolder scratch_{"sphlab-test-partial"};
  const fs::path& folder_ = scratch_.path();
};

TEST_F(PartialFileTest, PartialNameIsHiddenIgnoredAndThisProcesssOwn) {
  const fs::path partial = partial_path_for(folder_ / "steps.log");
  EXPECT_EQ(partial.parent_path(), folder_);  // beside it, so the rename stays on one disk
  const std::string name = partial.filename().string();
  EXPECT_EQ(name, ".steps.log." + std::to_string(::getpid()) + ".partial");
  EXPECT_EQ(name.substr(name.size() - 8), ".partial") << "matched by .gitignore's *.partial";
}

TEST_F(PartialFileTest, FullDiskWhenATextFileCommitsLeavesNoPartialFile) {
  const fs::path destination = folder_ / "steps.log";
  if (!partial_on_a_full_disk(destination)) GTEST_SKIP() << "no /dev/full";
  {
    PartialTextFile file(destination, "step time dt active occupied_bins wall_ms\n");
    for (int i = 0; i < 10; ++i) std::fprintf(file.get(), "%d 0 0 0 1 0\n", i);
    try {
      file.commit();
      FAIL() << "a commit onto a full disk must throw";
    } catch (const std::runtime_error& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(destination.string()), std::string::npos) << what;
      EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
    }
    EXPECT_FALSE(fs::exists(destination));
  }
  EXPECT_FALSE(fs::is_symlink(partial_path_for(destination)));
  EXPECT_EQ(entries(), 0u) << "the partial file is removed once the writer is gone";
}

TEST_F(PartialFileTest, WritesThatFailedBeforeTheCommitAreNotPublished) {
  // More than the stream's buffer: the failure shows while writing, and the commit must still
  // see it.
  const fs::path destination = folder_ / "diagnostics.csv";
  if (!partial_on_a_full_disk(destination)) GTEST_SKIP() << "no /dev/full";
  {
    PartialTextFile file(destination, "t,dt\n");
    const std::string row(1000, 'x');
    for (int i = 0; i < 200; ++i) std::fprintf(file.get(), "%s\n", row.c_str());
    EXPECT_THROW(file.commit(), std::runtime_error);
  }
  EXPECT_FALSE(fs::exists(destination));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(PartialFileTest, FailedRenameLeavesNoPartialFile) {
  const fs::path destination = folder_ / "steps.log";
  fs::create_directories(destination / "in the way");  // a non-empty folder cannot be replaced
  {
    PartialTextFile file(destination, "header\n");
    EXPECT_TRUE(fs::exists(partial_path_for(destination)));
    EXPECT_THROW(file.commit(), std::runtime_error);
  }
  EXPECT_FALSE(fs::exists(partial_path_for(destination)));
  EXPECT_TRUE(fs::is_directory(destination / "in the way")) << "what was there is untouched";
  EXPECT_EQ(entries(), 1u);
}

TEST_F(PartialFileTest, TextFileDestroyedWithoutCommitLeavesNothing) {
  const fs::path destination = folder_ / "diagnostics.csv";
  {
    PartialTextFile file(destination, "t,dt\n");
    std::fprintf(file.get(), "0,1\n");
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(PartialFileTest, CommittedTextFileHoldsEverythingWritten) {
  const fs::path destination = folder_ / "diagnostics.csv";
  PartialTextFile file(destination, "t,dt\n");
  std::fprintf(file.get(), "0,1\n");
  file.commit();
  std::ifstream in(destination);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "t,dt\n0,1\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(PartialFileTest, WholeFileOntoAFullDiskLeavesNothing) {
  const fs::path destination = folder_ / "report.json";
  if (!partial_on_a_full_disk(destination)) GTEST_SKIP() << "no /dev/full";
  EXPECT_THROW(write_file_atomically(destination, std::string(100000, '{')), std::runtime_error);
  EXPECT_EQ(entries(), 0u);
}

}  // namespace
}  // namespace sphlab
