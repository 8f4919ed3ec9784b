#include "sensei/learning/demonstration_samples.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>

#include "../engine/test_scenes.hpp"

namespace sensei::learning {
namespace {

using engine::Pose;
namespace t = engine::testing;

// Features of a path as a function of its waypoints: object 0 ("up") collects how far the path
// strays to y > 0, object 1 ("down") how far it strays to y < 0.
class SidewaysExtractor : public engine::FeatureExtractor {
 public:
  std::string name() const override { return "sideways"; }
  engine::PathFeatures extract(const std::vector<Pose>& poses) const override {
    engine::PathFeatures f;
    f.extractor = name();
    f.features = {0.0, 0.0};
    for (const auto& p : poses) {
      f.features[0] += std::max(0.0, p.position.y());
      f.features[1] += std::max(0.0, -p.position.y());
    }
    return f;
  }
};

std::vector<Pose> push(double bump) {
  std::vector<Pose> out;
  for (int i = 0; i < 10; ++i) {
    const double s = i / 9.0;
    out.push_back(
        engine::pose_from_axis({0.8 - 0.6 * s, bump * std::sin(M_PI * s), 0}, {-1, 0, 0}));
  }
  return out;
}

// `samples` samples of 10 waypoints per path, with 2 cm of noise across the push (y) only.
SamplerSettings sideways_noise(int samples) {
  SamplerSettings settings;
  settings.samples = samples;
  settings.waypoints = 10;
  settings.stddev = {0.0, 0.02, 0.0, 0.0, 0.0};
  return settings;
}

TEST(Dominance, StrictMeansNoneLargerAndOneSmaller) {
  EXPECT_TRUE(strictly_dominates({1, 2}, {1, 3}));
  EXPECT_FALSE(strictly_dominates({1, 3}, {1, 3}));
  EXPECT_FALSE(strictly_dominates({0, 4}, {1, 3}));
  EXPECT_EQ(dominating_sample({1, 3}, {{2, 0}, {1, 3}, {0.5, 2.9}, {0.9, 2}, {1, 3.1}}), 3);
  EXPECT_EQ(dominating_sample({1, 3}, {{2, 0}, {1, 3}}), -1);
  EXPECT_THROW(strictly_dominates({1}, {1, 2}), std::invalid_argument);
}

TEST(DemonstrationOptimizer, ReplacesADominatedDemonstrationAndNeverMakesOneWorse) {
  const engine::Scene scene = t::load_scene_json(t::minimal_scene_json());
  const PathSampler sampler(scene, sideways_noise(30));
  const SidewaysExtractor extractor;
  // Demo 0 bulges 5 cm to y > 0 (noise of 2 cm finds paths that bulge less: they dominate it);
  // demo 1 is straight (y = 0: nothing can dominate zero features).
  std::vector<DemonstrationPath> demos(2);
  demos[0].waypoints = push(0.05);
  demos[1].waypoints = push(0.0);
  const std::vector<double> given0 = extractor.extract(demos[0].waypoints).features;
  SamplingOptions options;
  options.optimizer_rounds = 3;
  std::vector<std::string> lines;
  options.progress = [&](const std::string& line) { lines.push_back(line); };
  const SamplingReport report = sample_demonstrations(demos, sampler, extractor, options);

  ASSERT_FALSE(report.replacements.empty());
  for (const auto& r : report.replacements) {
    EXPECT_EQ(r.demo, 0);
    EXPECT_TRUE(strictly_dominates(r.after, r.before));
  }
  EXPECT_EQ(report.replacements.front().before, given0);
  EXPECT_TRUE(strictly_dominates(report.demos[0].demo.features, given0));
  EXPECT_EQ(report.demos[1].demo.features, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(report.demos[0].samples.size(), 30u);
  EXPECT_FALSE(lines.empty());
  // The final samples surround the final demonstration: their start and end are its own.
  EXPECT_EQ(report.demos[0].samples[0].poses.front().position,
            report.demos[0].waypoints.front().position);

  // No rounds: the demonstrations stay as given.
  options.optimizer_rounds = 0;
  const SamplingReport kept = sample_demonstrations(demos, sampler, extractor, options);
  EXPECT_TRUE(kept.replacements.empty());
  EXPECT_EQ(kept.demos[0].demo.features, given0);
  EXPECT_EQ(kept.rounds, 1);

  const auto sets = feature_sets(kept);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].samples.size(), 30u);
  EXPECT_EQ(sets[0].demo, given0);
}

TEST(SampleDemonstrations, TheResultDoesNotDependOnTheThreadCount) {
  const engine::Scene scene = t::load_scene_json(t::minimal_scene_json());
  SamplerSettings settings;
  settings.samples = 40;
  settings.waypoints = 10;
  const PathSampler sampler(scene, settings);
  const SidewaysExtractor extractor;
  std::vector<DemonstrationPath> demos(3);
  demos[0].waypoints = push(0.05);
  demos[1].waypoints = push(-0.02);
  demos[2].waypoints = push(0.0);
  auto run = [&](int threads) {
    tbb::task_arena arena(threads);
    SamplingReport r;
    arena.execute([&] { r = sample_demonstrations(demos, sampler, extractor); });
    return r;
  };
  const SamplingReport one = run(1), two = run(2);
  ASSERT_EQ(one.demos.size(), two.demos.size());
  EXPECT_EQ(one.redraws, two.redraws);
  ASSERT_EQ(one.replacements.size(), two.replacements.size());
  for (std::size_t k = 0; k < one.demos.size(); ++k) {
    EXPECT_EQ(one.demos[k].demo.features, two.demos[k].demo.features);
    for (std::size_t l = 0; l < one.demos[k].samples.size(); ++l) {
      EXPECT_EQ(one.demos[k].sample_features[l].features, two.demos[k].sample_features[l].features);
      for (std::size_t w = 0; w < one.demos[k].samples[l].poses.size(); ++w) {
        EXPECT_EQ(one.demos[k].samples[l].poses[w].position,
                  two.demos[k].samples[l].poses[w].position);
      }
    }
  }
}

// Warns (twice) on every path that strays more than 2 cm to y > 0 somewhere.
class WarningExtractor : public SidewaysExtractor {
 public:
  engine::PathFeatures extract(const std::vector<Pose>& poses) const override {
    engine::PathFeatures f = SidewaysExtractor::extract(poses);
    for (const auto& p : poses) {
      if (p.position.y() <= 0.02) continue;
      f.warnings = {"step 1: refused: too far up", "step 2: refused: still too far up"};
      break;
    }
    return f;
  }
};

TEST(SampleDemonstrations, TheWarningsSummaryCountsPathsNotWarningsAndQuotesTheFirst) {
  const engine::Scene scene = t::load_scene_json(t::minimal_scene_json());
  const PathSampler sampler(scene, sideways_noise(20));
  const WarningExtractor extractor;
  std::vector<DemonstrationPath> demos(2);
  demos[0].waypoints = push(0.05);  // warns, and some of its samples
  demos[1].waypoints = push(-0.05);
  SamplingOptions options;
  options.optimizer_rounds = 0;
  const SamplingReport report = sample_demonstrations(demos, sampler, extractor, options);
  int warned = 0;
  for (const auto& d : report.demos) {
    warned += d.demo.warnings.empty() ? 0 : 1;
    for (std::size_t l = 0; l < d.samples.size(); ++l)
      warned += d.samples[l].failed || d.sample_features[l].warnings.empty() ? 0 : 1;
  }
  ASSERT_GT(warned, 1);
  EXPECT_LT(warned, 42);
  EXPECT_EQ(report.paths_with_warnings, warned);
  EXPECT_EQ(report.warnings.size(), 2u * warned);
  std::size_t paths = 0;
  for (const auto& d : report.demos) paths += 1 + d.samples.size() - d.failed;
  EXPECT_EQ(warnings_summary(report),
            std::to_string(warned) + " of " + std::to_string(paths) +
                " paths have simulation warnings (the first: demonstration 0: step 1: refused: "
                "too far up)");

  const SamplingReport quiet = sample_demonstrations(demos, sampler, SidewaysExtractor(), options);
  EXPECT_EQ(quiet.paths_with_warnings, 0);
  EXPECT_EQ(warnings_summary(quiet), "");
}

}  // namespace
}  // namespace sensei::learning
