#pragma once
// What the experiment command tests share: a run whole and as two merged shards, and the
// invariants of an evaluation under the ground truth.

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "run_sensei.hpp"

namespace sensei::testing {

using nlohmann::json;

// `command` once whole into `whole`, then as shards 0/2 and 1/2 (with `shard_flags` too) into
// `whole`-s0 and `whole`-s1, merged in the order `first`, `second` (suffixes) into `merged`.
inline void run_whole_and_two_shards(const std::string& command, const std::string& whole,
                                     const std::string& shard_flags, const std::string& merged,
                                     const std::string& first, const std::string& second) {
  const RunResult a = run_sensei(command + " --out '" + whole + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  for (int i = 0; i < 2; ++i) {
    const std::string k = std::to_string(i);
    const RunResult r =
        run_sensei(command + shard_flags + " --shard " + k + "/2 --out '" + whole + "-s" + k + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const RunResult m = run_sensei("experiment merge '" + whole + first + "' '" + whole + second +
                                 "' --out '" + merged + "'");
  ASSERT_EQ(m.exit_code, 0) << m.err;
}

// An evaluation's invariants: costs >= 0, cost = S x V per object, per-class sums = per-object
// sums = the total. `objects`: name -> (class, truth).
inline void check_evaluation(const json& e,
                             std::map<std::string, std::pair<std::string, double>> objects) {
  double sum_objects = 0.0, sum_classes = 0.0;
  std::map<std::string, double> by_class;
  for (const auto& [name, c] : e["object_cost"].items()) {
    EXPECT_GE(c.get<double>(), 0.0);
    EXPECT_GE(e["volumes_m3"][name].get<double>(), 0.0);
    EXPECT_NEAR(c.get<double>(), objects[name].second * e["volumes_m3"][name].get<double>(),
                1e-15 + 1e-12 * c.get<double>());
    sum_objects += c.get<double>();
    by_class[objects[name].first] += c.get<double>();
  }
  for (const auto& [label, c] : e["class_cost"].items()) {
    EXPECT_NEAR(c.get<double>(), by_class[label], 1e-12 + 1e-9 * by_class[label]);
    sum_classes += c.get<double>();
  }
  EXPECT_NEAR(sum_objects, sum_classes, 1e-12 + 1e-9 * sum_objects);
  EXPECT_NEAR(sum_objects, e["total"].get<double>(), 1e-12 + 1e-9 * sum_objects);
}

inline std::map<std::string, std::pair<std::string, double>> objects_of(const json& header) {
  std::map<std::string, std::pair<std::string, double>> objects;  // name -> class, truth
  for (const auto& o : header["objects"]) objects[o["name"]] = {o["class"], o["truth"]};
  return objects;
}

}  // namespace sensei::testing
