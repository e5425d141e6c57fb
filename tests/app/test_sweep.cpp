// A sweep's plan and records without running anything: members in the order and with the names
// and overrides the README promises, refused --vary lists, the manifest's progress estimate and
// the CSV's columns.
#include <gtest/gtest.h>

#include "sim/app/sweep_manifest.hpp"
#include "sim/app/sweep_plan.hpp"
#include "sim/app/sweep_report.hpp"

namespace sphlab::app::sweep {
namespace {

TEST(SweepPlan, CartesianProductVariesTheLastKeyFastest) {
  const auto members = expand({parse_vary("collision.speed=7,10,16"),
                               parse_vary("collision.angle=0,45")},
                              false);
  ASSERT_EQ(members.size(), 6u);
  EXPECT_EQ(members[0].label(), "collision.speed=7 collision.angle=0");
  EXPECT_EQ(members[1].label(), "collision.speed=7 collision.angle=45");
  EXPECT_EQ(members[5].label(), "collision.speed=16 collision.angle=45");
  EXPECT_EQ(members[3].folder, "runs/3_collision.speed=10_collision.angle=45");
  EXPECT_EQ(members[3].overrides({"resolution.particles=1500"}),
            (std::vector<std::string>{"resolution.particles=1500", "collision.speed=10",
                                      "collision.angle=45"}));
}

TEST(SweepPlan, ZipPairsTheListsValueByValue) {
  const auto members =
      expand({parse_vary("collision.speed=7,10"), parse_vary("collision.angle=0,45")}, true);
  ASSERT_EQ(members.size(), 2u);
  EXPECT_EQ(members[1].label(), "collision.speed=10 collision.angle=45");
  EXPECT_THROW(expand({parse_vary("a.b=1,2"), parse_vary("c.d=1,2,3")}, true), PlanError);
}

TEST(SweepPlan, CommasInsideArraysBelongToTheValue) {
  const Parameter p = parse_vary("bodies.moon.position=[11000,0,0],[22000, 0, 0]");
  EXPECT_EQ(p.key, "bodies.moon.position");
  EXPECT_EQ(p.values, (std::vector<std::string>{"[11000,0,0]", "[22000, 0, 0]"}));
  const auto members = expand({p}, false);
  // Brackets dropped, commas and spaces made underscores: a name a shell takes unquoted.
  EXPECT_EQ(members[1].folder, "runs/1_bodies.moon.position=22000_0_0");
}

TEST(SweepPlan, IndicesArePaddedSoFoldersListInOrder) {
  const auto members = expand({parse_vary("seed=1,2,3,4,5,6,7,8,9,10,11")}, false);
  EXPECT_EQ(members[3].folder, "runs/03_seed=4");
  EXPECT_EQ(members[10].folder, "runs/10_seed=11");
}

TEST(SweepPlan, RefusesMalformedLists) {
  EXPECT_THROW(parse_vary("collision.speed"), PlanError);
  EXPECT_THROW(parse_vary("=1,2"), PlanError);
  EXPECT_THROW(parse_vary("collision.speed=7,,16"), PlanError);
  EXPECT_THROW(parse_vary("bodies.moon.position=[1,2"), PlanError);
  EXPECT_THROW(expand({}, false), PlanError);
  EXPECT_THROW(expand({parse_vary("a.b=1"), parse_vary("a.b=2")}, false), PlanError);
}

nlohmann::json manifest_with(std::initializer_list<const char*> states) {
  nlohmann::json m = {{"jobs", 2}, {"vary", {{{"key", "seed"}, {"values", {"1"}}}}},
                      {"members", nlohmann::json::array()}};
  int index = 0;
  for (const char* state : states) {
    nlohmann::json member = {{"index", index}, {"label", "seed=" + std::to_string(index)},
                             {"folder", "runs/" + std::to_string(index)},
                             {"values", {{"seed", std::to_string(index)}}}, {"state", state}};
    if (std::string(state) == "done") {
      member["wall_seconds"] = 10.0;
      member["outcomes"] = {{"bound_fraction", 0.5}};
      member["errors"] = {{"energy", 1e-3}, {"momentum", 2e-4}, {"angular_momentum", 3e-5}};
    }
    if (std::string(state) == "running") member["started"] = 996.0;
    m["members"].push_back(member);
    ++index;
  }
  return m;
}

TEST(SweepManifest, ProgressCountsStatesAndEstimatesTimeLeft) {
  const auto m = manifest_with({"done", "done", "running", "pending", "pending", "failed"});
  const SweepProgress p = progress_of(m, 1000.0);
  EXPECT_EQ(p.done, 2);
  EXPECT_EQ(p.running, 1);
  EXPECT_EQ(p.pending, 2);
  EXPECT_EQ(p.failed, 1);
  // Mean 10 s per member: two pending (20 s) and the running one's last 6 s, over 2 jobs.
  EXPECT_DOUBLE_EQ(p.eta_seconds, 13.0);
  EXPECT_LT(progress_of(manifest_with({"pending"}), 0).eta_seconds, 0);  // nothing to go by
  EXPECT_NE(progress_line(m, 0, 1000.0).find("member 1/6 (seed=0) done in 10.0 s"),
            std::string::npos);
}

TEST(SweepReport, CsvHasOneRowPerMemberWithOutcomesAndErrors) {
  const std::string csv = sweep_csv(manifest_with({"done", "failed"}));
  EXPECT_EQ(csv,
            "index,folder,state,seed,bound_fraction,energy_error,momentum_error,"
            "angular_momentum_error,wall_seconds,message\n"
            "0,runs/0,done,0,0.5,0.001,0.0002,3e-05,10.0,\n"
            "1,runs/1,failed,1,,,,,,\n");
}

}  // namespace
}  // namespace sphlab::app::sweep
