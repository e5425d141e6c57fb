// The limits a run is held to before it starts: thread counts the machine can run and particle
// counts its memory can hold.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <string>

#include "sim/app/run_limits.hpp"

namespace sphlab::app {
namespace {

TEST(RunLimits, ThreadCountsFromOneToFourPerProcessorAreAccepted) {
  const int most = max_threads();
  EXPECT_EQ(most, 4 * omp_get_num_procs());
  for (const std::string& ok :
       {std::string("1"), std::to_string(omp_get_num_procs()), std::to_string(most)})
    EXPECT_EQ(threads_problem(ok), "") << ok;
  for (const std::string& bad :
       {std::string("0"), std::string("-1"), std::to_string(most + 1), std::string("100000"),
        std::string("1e3"), std::string("2.5"), std::string("four"), std::string(""),
        std::string("99999999999999999999999999")}) {
    const std::string problem = threads_problem(bad);
    EXPECT_NE(problem.find("from 1 to " + std::to_string(most)), std::string::npos) << bad;
    EXPECT_LT(problem.size(), 200u) << "a short sentence: " << problem;
  }
  EXPECT_LT(threads_problem(std::string(100000, '9')).size(), 250u) << "the value is cut short";
}

TEST(RunLimits, MemoryLimitIsNoMoreThanThePhysicalMemory) {
  const MemoryLimit limit = memory_limit();
  const double physical = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGESIZE));
  EXPECT_GT(limit.bytes, 0u);
  EXPECT_LE(double(limit.bytes), physical);
  EXPECT_FALSE(limit.source.empty());
}

TEST(RunLimits, EstimateGrowsWithParticlesNeighboursAndThreads) {
  // Per particle: the ~250 bytes of particles.hpp's arrays and 57 neighbour indices of 4 bytes
  // at least, and below 2 KB (runs measured 1.2-1.3 KB a particle on one and two threads).
  const auto per_particle = [](int threads) {
    return double(run_memory_estimate(2'000'000, 57, threads) -
                  run_memory_estimate(1'000'000, 57, threads)) /
           1e6;
  };
  EXPECT_GT(per_particle(1), 250 + 57 * 4);
  EXPECT_LT(per_particle(2), 2000);
  EXPECT_GT(per_particle(2), per_particle(1)) << "each thread keeps its own gravity sums";
  EXPECT_LT(run_memory_estimate(1'000'000, 0, 2), run_memory_estimate(1'000'000, 57, 2));
  EXPECT_GT(run_memory_estimate(1, 57, 1), 100u << 20) << "the renderer and encoder need their own";
}

TEST(RunLimits, CountsBeyondMemoryAreRefusedWithTheEstimateAndTheLimit) {
  EXPECT_EQ(memory_problem(1000, 57, 2), "");
  // 1e12 particles need terabytes on any machine this runs on.
  const std::string problem = memory_problem(1'000'000'000'000, 57, 2);
  EXPECT_NE(problem.find("needs ~"), std::string::npos) << problem;
  EXPECT_NE(problem.find(" GB"), std::string::npos) << problem;
  EXPECT_TRUE(problem.find("this machine has") != std::string::npos ||
              problem.find("this process may use") != std::string::npos)
      << problem;
}

}  // namespace
}  // namespace sphlab::app
