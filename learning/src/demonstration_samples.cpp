#include "sensei/learning/demonstration_samples.hpp"

#include <tbb/parallel_for.h>

#include <atomic>
#include <mutex>
#include <numeric>
#include <stdexcept>

namespace sensei::learning {
namespace {

// One path to evaluate: demonstration k's own path (sample == -1) or one of its samples.
struct Job {
  int demo = 0;
  int sample = -1;
};

class ProgressLine {
 public:
  ProgressLine(const std::function<void(const std::string&)>& out, long total, int round)
      : out_(out), total_(total), round_(round) {}
  void tick() {
    const long done = ++done_;
    if (!out_) return;
    const long step = std::max<long>(1, total_ / 10);
    if (done % step != 0 && done != total_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    out_("round " + std::to_string(round_) + ": features of " + std::to_string(done) + "/" +
         std::to_string(total_) + " paths");
  }

 private:
  const std::function<void(const std::string&)>& out_;
  long total_;
  int round_;
  std::atomic<long> done_{0};
  std::mutex mutex_;
};

}  // namespace

bool strictly_dominates(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("strictly_dominates: sizes differ");
  bool smaller = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) smaller = true;
  }
  return smaller;
}

int dominating_sample(const std::vector<double>& demo,
                      const std::vector<std::vector<double>>& samples) {
  int best = -1;
  double best_sum = 0.0;
  for (std::size_t l = 0; l < samples.size(); ++l) {
    if (!strictly_dominates(samples[l], demo)) continue;
    const double sum = std::accumulate(samples[l].begin(), samples[l].end(), 0.0);
    if (best < 0 || sum < best_sum) {
      best = static_cast<int>(l);
      best_sum = sum;
    }
  }
  return best;
}

SamplingReport sample_demonstrations(const std::vector<DemonstrationPath>& demos,
                                     const PathSampler& sampler,
                                     const engine::FeatureExtractor& extractor,
                                     const SamplingOptions& options) {
  const int samples = sampler.settings().samples;
  SamplingReport report;
  report.demos.resize(demos.size());
  for (std::size_t k = 0; k < demos.size(); ++k) report.demos[k].waypoints = demos[k].waypoints;

  // Demonstrations whose samples (and, in round 0, own features) must be (re)computed.
  std::vector<bool> stale(demos.size(), true);
  for (int round = 0;; ++round) {
    std::vector<Job> jobs;
    for (std::size_t k = 0; k < demos.size(); ++k) {
      if (!stale[k]) continue;
      if (round == 0) jobs.push_back({static_cast<int>(k), -1});
      for (int l = 0; l < samples; ++l) jobs.push_back({static_cast<int>(k), l});
      report.demos[k].samples.assign(samples, SampledPath{});
      report.demos[k].sample_features.assign(samples, engine::PathFeatures{});
    }
    if (jobs.empty()) break;
    report.rounds = round + 1;
    ProgressLine progress(options.progress, static_cast<long>(jobs.size()), round);
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t j) {
      const Job& job = jobs[j];
      SampledDemonstration& d = report.demos[job.demo];
      if (job.sample < 0) {
        d.demo = extractor.extract(d.waypoints);
      } else {
        SampledPath s =
            sampler.sample(d.waypoints, demos[job.demo].planes, job.demo, round, job.sample);
        if (!s.failed) d.sample_features[job.sample] = extractor.extract(s.poses);
        d.samples[job.sample] = std::move(s);
      }
      progress.tick();
    });
    report.paths_evaluated += static_cast<long>(jobs.size());

    // Tally this round in input order (deterministic), then optimise.
    const std::vector<bool> drawn = stale;
    std::fill(stale.begin(), stale.end(), false);
    for (const Job& job : jobs) {
      if (job.sample < 0) continue;
      SampledDemonstration& d = report.demos[job.demo];
      const SampledPath& s = d.samples[job.sample];
      d.redraws += s.redraws;
      report.redraws += s.redraws;
    }
    if (round >= options.optimizer_rounds) break;
    for (std::size_t k = 0; k < demos.size(); ++k) {
      SampledDemonstration& d = report.demos[k];
      if (!drawn[k]) continue;
      std::vector<std::vector<double>> candidates;
      std::vector<int> index;
      for (int l = 0; l < samples; ++l) {
        const auto& f = d.sample_features[l];
        if (d.samples[l].failed || !f.valid) continue;
        candidates.push_back(f.features);
        index.push_back(l);
      }
      const int best = d.demo.valid ? dominating_sample(d.demo.features, candidates) : -1;
      if (best < 0) continue;
      const int l = index[best];
      report.replacements.push_back(
          {round, static_cast<int>(k), l, d.demo.features, d.sample_features[l].features});
      d.waypoints = d.samples[l].poses;
      d.demo = d.sample_features[l];
      stale[k] = true;
      if (options.progress) {
        options.progress("round " + std::to_string(round) + ": demonstration " + std::to_string(k) +
                         " replaced by its sample " + std::to_string(l) +
                         ", which strictly dominates it");
      }
    }
  }

  // Final tallies and warnings, in input order.
  for (std::size_t k = 0; k < demos.size(); ++k) {
    SampledDemonstration& d = report.demos[k];
    for (const auto& w : d.demo.warnings) {
      report.warnings.push_back("demonstration " + std::to_string(k) + ": " + w);
    }
    report.paths_with_warnings += d.demo.warnings.empty() ? 0 : 1;
    for (int l = 0; l < samples; ++l) {
      if (d.samples[l].failed) {
        ++d.failed;
        continue;
      }
      for (const auto& w : d.sample_features[l].warnings) {
        report.warnings.push_back("demonstration " + std::to_string(k) + " sample " +
                                  std::to_string(l) + ": " + w);
      }
      report.paths_with_warnings += d.sample_features[l].warnings.empty() ? 0 : 1;
    }
    report.failed += d.failed;
  }
  return report;
}

std::string warnings_summary(const SamplingReport& report) {
  if (report.warnings.empty()) return {};
  std::size_t paths = 0;  // of the final round: each demonstration and its samples not given up
  for (const SampledDemonstration& d : report.demos) paths += 1 + d.samples.size() - d.failed;
  return std::to_string(report.paths_with_warnings) + " of " + std::to_string(paths) +
         " paths have simulation warnings (the first: " + report.warnings.front() + ")";
}

std::vector<FeatureSet> feature_sets(const SamplingReport& report) {
  std::vector<FeatureSet> out;
  for (const auto& d : report.demos) {
    FeatureSet set;
    set.demo = d.demo.features;
    for (std::size_t l = 0; l < d.samples.size(); ++l) {
      if (d.samples[l].failed || !d.sample_features[l].valid) continue;
      set.samples.push_back(d.sample_features[l].features);
    }
    out.push_back(std::move(set));
  }
  return out;
}

}  // namespace sensei::learning
