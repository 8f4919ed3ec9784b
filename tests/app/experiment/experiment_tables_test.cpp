// The experiment tables from hand-built headers and rows, in-process (milliseconds): counts,
// means, errors and ratios, and the same numbers in CSV, Markdown and JSON.
#include <gtest/gtest.h>

#include <stdexcept>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "sensei/app/experiment/experiment.hpp"
#include "sensei/app/experiment/experiment_tables.hpp"

namespace sensei::app::experiment {
namespace {

// Two classes, one variant, two tasks. Task t1's demonstration costs 1 (L only); task t2's
// costs nothing, so its plan-over-demonstration ratio is undefined.
json header() {
  return {{"class_labels", {"L", "H"}},
          {"variants", {{{"id", "v"}, {"label", "V budget"}}}},
          {"demonstrations",
           {{{"task", "t1"},
             {"pair", {"A", "B"}},
             {"evaluation", {{"class_cost", {{"L", 1.0}, {"H", 0.0}}}, {"total", 1.0}}}},
            {{"task", "t2"},
             {"pair", {"B", "C"}},
             {"evaluation", {{"class_cost", {{"L", 0.0}, {"H", 0.0}}}, {"total", 0.0}}}}}}};
}

json solved(const std::string& task, double l, double h) {
  return {{"variant", "v"},
          {"task", task},
          {"status", "solved"},
          {"class_cost_flat", {{"L", l}, {"H", h}}},
          {"evaluation", {{"total", l + h}}}};
}

json rows() {
  return {solved("t1", 1.0, 1.0),
          solved("t1", 1.0, 3.0),
          {{"variant", "v"}, {"task", "t1"}, {"status", "no_solution"}},
          solved("t2", 0.5, 0.0)};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(Table1, CountsMeansErrorsAndRatiosOfHandBuiltRows) {
  const Tables t = table1(header(), rows());
  const json& r1 = t.table["rows"][0];
  ASSERT_EQ(r1["task"], "t1");
  const json& p = r1["planned"]["v"];
  EXPECT_EQ(p["trials"], 3);
  EXPECT_EQ(p["solved"], 2);
  EXPECT_DOUBLE_EQ(p["class_cost"]["L"]["mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p["class_cost"]["H"]["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(p["class_cost"]["H"]["std"].get<double>(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(p["total"]["mean"].get<double>(), 3.0);
  // E = C(demo) - C(plan): 1 - 2 and 1 - 4.
  EXPECT_DOUBLE_EQ(p["error"]["mean"].get<double>(), -2.0);
  EXPECT_DOUBLE_EQ(p["error"]["std"].get<double>(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(p["ratio"]["median"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(p["ratio"]["max"].get<double>(), 4.0);
  // A free demonstration has no ratio.
  const json& p2 = t.table["rows"][1]["planned"]["v"];
  EXPECT_EQ(p2["solved"], 1);
  EXPECT_TRUE(p2["ratio"]["median"].is_null());
}

TEST(Table1, CsvMarkdownAndJsonAgree) {
  const Tables t = table1(header(), rows());
  ASSERT_EQ(t.csvs.size(), 1u);
  EXPECT_EQ(t.csvs[0].first, "table1.csv");
  const auto csv = lines(t.csvs[0].second);
  ASSERT_EQ(csv.size(), 3u);  // header and one line per task
  EXPECT_EQ(csv[0].rfind("task,pair,demo_L,demo_H,demo_total,v_trials,v_solved,", 0), 0u);
  EXPECT_NE(csv[0].find(",v_ratio_median,v_ratio_max"), std::string::npos);
  EXPECT_EQ(csv[1].rfind("t1,A-B,1,0,1,3,2,", 0), 0u) << csv[1];
  EXPECT_NE(csv[1].find(",3,4"), std::string::npos) << csv[1];  // ratio median, max
  EXPECT_EQ(csv[2].substr(csv[2].size() - 2), ",,") << csv[2];  // no ratio for t2
  const auto md = lines(t.markdown);
  ASSERT_EQ(md.size(), 4u);
  EXPECT_NE(md[0].find("V budget"), std::string::npos);
  EXPECT_NE(md[2].find("plan/demo 3 (max 4), 2/3 solved"), std::string::npos) << md[2];
  EXPECT_EQ(md[3].find("plan/demo"), std::string::npos) << md[3];
  EXPECT_EQ(t.table["format"], "sensei-table");
  EXPECT_EQ(t.table["table"], "table1");
}

TEST(Table1, RowOrderDoesNotChangeTheTable) {
  json shuffled = json::array();
  const json r = rows();
  for (auto it = r.rbegin(); it != r.rend(); ++it) shuffled.push_back(*it);
  // The standard deviation sums the same terms in another order: equal to rounding.
  const Tables a = table1(header(), r), b = table1(header(), shuffled);
  EXPECT_EQ(a.csvs[0].second, b.csvs[0].second);
  EXPECT_EQ(a.markdown, b.markdown);
}

TEST(TrialSeed, DependsOnEveryPartAndIsNeverZero) {
  const std::uint32_t s = trial_seed(5, 0, 1, 2);
  EXPECT_EQ(s, trial_seed(5, 0, 1, 2));
  EXPECT_NE(s, trial_seed(6, 0, 1, 2));
  EXPECT_NE(s, trial_seed(5, 1, 1, 2));
  EXPECT_NE(s, trial_seed(5, 0, 2, 2));
  EXPECT_NE(s, trial_seed(5, 0, 1, 3));
  for (int t = 0; t < 1000; ++t) EXPECT_NE(trial_seed(0, 0, 0, t), 0u);
}

TEST(Shards, ParseAndRefuseBadSpecifications) {
  const Shard s = parse_shard("1/3");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 3);
  for (const char* bad : {"3/3", "-1/2", "1/0", "1", "1/2x", ""}) {
    EXPECT_ANY_THROW(parse_shard(bad)) << bad;
  }
}

TEST(TableBuilder, OneCellWritesTheCsvAndTheJsonOfItsColumn) {
  TableBuilder table;
  for (int k = 0; k < 2; ++k) {
    table.cell("name", "/name", k == 0 ? "a/b" : "c");
    table.cell("count", "/counts/" + TableBuilder::key("x/y~z"), k + 3);
    table.cell("mean", "/mean", k == 0 ? json(0.125) : json(nullptr));
    table.cell("ok", "", k == 0);
    table.cell("", "/extra", json::array({1, 2}));
    table.end_row();
  }
  EXPECT_EQ(table.csv(), "name,count,mean,ok\na/b,3,0.125,true\nc,4,,false\n");
  EXPECT_EQ(
      table.rows()[0],
      (json{{"name", "a/b"}, {"counts", {{"x/y~z", 3}}}, {"mean", 0.125}, {"extra", {1, 2}}}));
  EXPECT_TRUE(table.rows()[1]["mean"].is_null());
  // Later rows must give the first row's columns in its order.
  EXPECT_THROW(table.cell("count", "/count", 1), std::logic_error);
  TableBuilder empty;
  EXPECT_EQ(empty.csv(), "");
}

TEST(MeanStd, SampleStandardDeviation) {
  EXPECT_EQ(mean_std({}), std::make_pair(0.0, 0.0));
  EXPECT_EQ(mean_std({2.0}), std::make_pair(2.0, 0.0));
  const auto [m, s] = mean_std({1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(m, 2.0);
  EXPECT_DOUBLE_EQ(s, 1.0);
}

}  // namespace
}  // namespace sensei::app::experiment
