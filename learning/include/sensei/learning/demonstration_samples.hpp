#pragma once
/// \file
/// \brief Demonstrations with their noisy samples and the features of both (seed Sec. 4.1, 4.3,
/// 5.1), and the demonstration optimizer of Sec. 4.1: a demonstration is replaced by a sample
/// around it whose deformation strictly dominates it.
///
/// Features come through engine::FeatureExtractor, so this code does not care how they are
/// computed (voxel cost model, soft-body simulation, or a test's function). Paths are evaluated
/// in parallel with TBB; every result lands in its own slot and every sample's noise comes from its
/// own seed (sample_seed), so the outcome does not depend on the number of threads.

#include <functional>
#include <string>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/learning/path_sampler.hpp"

namespace sensei::learning {

/// \brief One demonstration as the learner sees it.
struct DemonstrationPath {
  std::string name;                            ///< for reports (e.g. the file)
  std::vector<engine::Pose> waypoints;         ///< N waypoints (resample_path of the recording)
  std::vector<engine::CollisionPlane> planes;  ///< the task's funnel; samples must respect it
  int pair_a = -1, pair_b = -1;  ///< the task's object pair (indices), -1 when unknown
};

/// \brief The features of one demonstration and of its samples: the input of recovery.
struct FeatureSet {
  std::vector<double> demo;                  ///< V_k, one value per object
  std::vector<std::vector<double>> samples;  ///< V_kl, l = 0 .. L-1
  /// Far-off paths for the same task that the expert did not take (for example the planner's
  /// best under an earlier estimate of S), V_ka. Not samples: recovery asks that the
  /// demonstration be no dearer than each of them (recovery.hpp, "alternatives"). Usually empty.
  std::vector<std::vector<double>> alternatives;
};

/// True when `a` strictly dominates `b` (seed Sec. 4.1): every feature of a is no larger than
/// b's and at least one is smaller. Sizes must match.
bool strictly_dominates(const std::vector<double>& a, const std::vector<double>& b);

/// The index of the sample that strictly dominates `demo` with the smallest feature sum (ties:
/// the lowest index), or -1 when none does.
int dominating_sample(const std::vector<double>& demo,
                      const std::vector<std::vector<double>>& samples);

/// \brief One replacement the demonstration optimizer made.
struct Replacement {
  int round = 0;                      ///< 0-based optimizer round
  int demo = 0;                       ///< demonstration index
  int sample = 0;                     ///< the sample that replaced it (index in that round)
  std::vector<double> before, after;  ///< features of the old and the new demonstration
};

/// \brief A demonstration after sampling: its (possibly optimised) path and all features.
struct SampledDemonstration {
  std::vector<engine::Pose> waypoints;                ///< the demonstration path used in the end
  engine::PathFeatures demo;                          ///< its features
  std::vector<SampledPath> samples;                   ///< the final round's samples around it
  std::vector<engine::PathFeatures> sample_features;  ///< same order; empty for failed samples
  long redraws = 0;                                   ///< rejected draws over all rounds
  int failed = 0;                                     ///< samples given up in the final round
};

/// \brief Settings of sample_demonstrations.
struct SamplingOptions {
  /// Demonstration optimizer rounds (seed Sec. 4.1). 0: keep the demonstrations as given. After a
  /// round that replaced a demonstration, fresh samples are drawn around the new one (round r+1),
  /// so the samples used for recovery always surround the final demonstration.
  int optimizer_rounds = 1;
  /// Called with one progress line at a time (from any thread, never concurrently).
  std::function<void(const std::string&)> progress;
};

/// \brief What sample_demonstrations did.
struct SamplingReport {
  std::vector<SampledDemonstration> demos;  ///< same order as the input
  std::vector<Replacement> replacements;    ///< in order of round, then demonstration
  int rounds = 0;                           ///< sampling rounds run (>= 1)
  long redraws = 0;                         ///< over all demonstrations and rounds
  int failed = 0;                           ///< samples given up (final round)
  long paths_evaluated = 0;                 ///< feature evaluations made
  std::vector<std::string> warnings;        ///< extractor warnings, "demo k sample l: ..."
  /// Demonstrations and samples (of the final round) with at least one warning.
  int paths_with_warnings = 0;
};

/// One line for a person about `report.warnings`: how many of the final round's paths (each
/// demonstration and its samples not given up) had a warning, and the first warning, e.g. "3 of 63
/// paths have simulation warnings (the first: demonstration 0 sample 12: step 228: refused: ...)";
/// empty when there is none.
std::string warnings_summary(const SamplingReport& report);

/// Draws `sampler.settings().samples` samples around each demonstration, evaluates the features
/// of every demonstration and sample with `extractor` (in parallel), and runs the demonstration
/// optimizer. Deterministic in the sampler's seed.
SamplingReport sample_demonstrations(const std::vector<DemonstrationPath>& demos,
                                     const PathSampler& sampler,
                                     const engine::FeatureExtractor& extractor,
                                     const SamplingOptions& options = {});

/// The recovery input of a report: every demonstration's features and those of its valid samples
/// (failed samples and samples the extractor marked invalid are left out).
std::vector<FeatureSet> feature_sets(const SamplingReport& report);

}  // namespace sensei::learning
