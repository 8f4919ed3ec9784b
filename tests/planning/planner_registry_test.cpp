#include "sensei/planning/planner_registry.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "sensei/planning/planner.hpp"

namespace sensei::planning {
namespace {

TEST(PlannerRegistry, EveryPlannerHasAUniqueNameAndAHelp) {
  const auto& planners = registered_planners();
  ASSERT_GE(planners.size(), 3u);  // rrtstar, informed-rrtstar, bitstar at least
  std::set<std::string> names;
  for (const PlannerInfo& p : planners) {
    EXPECT_FALSE(p.name.empty());
    EXPECT_EQ(p.name.find_first_of(" ,\t\n"), std::string::npos) << p.name;
    EXPECT_FALSE(p.help.empty()) << p.name;
    EXPECT_FALSE(p.benchmark_name.empty()) << p.name;
    EXPECT_EQ(p.benchmark_name.find_first_of(" \t\n"), std::string::npos) << p.name;
    EXPECT_TRUE(names.insert(p.name).second) << p.name << " registered twice";
    EXPECT_EQ(find_planner(p.name), &p);
    EXPECT_EQ(&planner_info(p.name), &p);
  }
  EXPECT_EQ(planner_names().size(), planners.size());
}

TEST(PlannerRegistry, TheDefaultIsTheFirstAndTheSeedsRRTstar) {
  EXPECT_EQ(registered_planners().front().name, PlanSettings().planner);
  EXPECT_EQ(PlanSettings().planner, "rrtstar");
  EXPECT_TRUE(planner_info("rrtstar").rewire_factor);
  EXPECT_FALSE(planner_info("rrtstar").batch);
  EXPECT_TRUE(planner_info("bitstar").batch);
  EXPECT_FALSE(planner_info("bitstar").rewire_factor);
}

TEST(PlannerRegistry, AnUnknownNameIsRefusedWithTheListOfNames) {
  EXPECT_EQ(find_planner("RRTstar"), nullptr);
  EXPECT_EQ(find_planner(""), nullptr);
  try {
    planner_info("no-such-planner");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'no-such-planner'"), std::string::npos) << what;
    for (const std::string& name : planner_names()) {
      EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
  EXPECT_EQ(planner_name_list().find("rrtstar, "), 0u) << planner_name_list();
}

}  // namespace
}  // namespace sensei::planning
