#include "sensei/app/method/truth_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "sensei/engine/error.hpp"
#include "sensei/engine/sensitivities.hpp"

namespace sensei::app::method {
using nlohmann::json;

std::vector<double> truth_sensitivities(const engine::Scene& scene) {
  const auto values = engine::ground_truth_sensitivities(scene);
  std::vector<double> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) {
      throw engine::InputError(scene.source_file,
                               "objects." + scene.objects[i].name + ".sensitivity",
                               "no ground-truth sensitivity; costs under the ground truth need one "
                               "per object");
    }
    out.push_back(*values[i]);
  }
  return out;
}

TruthEvaluation evaluate_under_truth(const engine::DeformationCost& cost,
                                     const std::vector<engine::Pose>& poses,
                                     const std::vector<double>& truth) {
  const engine::Scene& scene = cost.model().scene();
  const engine::CostEvaluation e = cost.path(poses);
  TruthEvaluation out;
  out.valid = e.valid;
  out.volumes = e.features;
  const auto labels = scene.class_labels();
  out.class_cost.assign(labels.size(), 0.0);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const double c = truth[i] * e.features[i];
    out.object_cost.push_back(c);
    out.total += c;
    const auto at = std::find(labels.begin(), labels.end(), scene.objects[i].class_label);
    out.class_cost[static_cast<std::size_t>(at - labels.begin())] += c;
  }
  return out;
}

DisplacedCells displaced_cells(const engine::DeformationCost& cost,
                               const std::vector<engine::Pose>& poses) {
  const engine::VoxelModel& model = cost.model();
  DisplacedCells out;
  out.cell_size = model.grid().resolution();
  if (poses.empty()) return out;
  engine::DisplacedVoxels displaced(model.grid());
  bool valid = cost.displace(poses.front(), displaced).valid;
  for (std::size_t k = 1; valid && k < poses.size(); ++k)
    valid = cost.motion(poses[k - 1], poses[k], displaced).valid;
  append_displaced_cells(model, displaced, 0, out);
  return out;
}

std::size_t append_displaced_cells(const engine::VoxelModel& model,
                                   const engine::DisplacedVoxels& displaced, std::size_t from,
                                   DisplacedCells& out) {
  const auto& cells = displaced.cells();
  for (std::size_t k = from; k < cells.size(); ++k) {
    const int object = model.object_of_owner(model.owners()[cells[k]]);
    if (object < 0) continue;
    out.centres.push_back(model.grid().centre(model.grid().coordinates(cells[k])));
    out.objects.push_back(object);
  }
  return cells.size();
}

std::vector<int> class_ranks(const engine::Scene& scene, const std::vector<double>& truth) {
  const auto labels = scene.class_labels();
  std::vector<double> top(labels.size(), -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto k = static_cast<std::size_t>(
        std::find(labels.begin(), labels.end(), scene.objects[i].class_label) - labels.begin());
    top[k] = std::max(top[k], truth[i]);
  }
  std::vector<int> rank(labels.size(), 1);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    for (std::size_t j = 0; j < labels.size(); ++j) rank[k] += top[j] < top[k] ? 1 : 0;
  }
  return rank;
}

int deformed_class_rank(const engine::Scene& scene, const std::vector<double>& truth,
                        const TruthEvaluation& e, double min_volume) {
  const auto labels = scene.class_labels();
  const std::vector<int> rank = class_ranks(scene, truth);
  std::vector<double> volume(labels.size(), 0.0);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto k = static_cast<std::size_t>(
        std::find(labels.begin(), labels.end(), scene.objects[i].class_label) - labels.begin());
    volume[k] += e.volumes[i];
  }
  int deepest = 0;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (volume[k] > min_volume) deepest = std::max(deepest, rank[k]);
  }
  return deepest;
}

std::string class_rank_label(const engine::Scene& scene, const std::vector<double>& truth,
                             int rank) {
  if (rank == 0) return "none";
  const auto labels = scene.class_labels();
  const std::vector<int> ranks = class_ranks(scene, truth);
  std::string out;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (ranks[k] == rank) out += (out.empty() ? "" : "/") + labels[k];
  }
  return out;
}

bool same_behaviour(const engine::Scene& scene, const std::vector<double>& truth,
                    const TruthEvaluation& demo, const TruthEvaluation& plan, double min_volume) {
  return deformed_class_rank(scene, truth, plan, min_volume) <=
         deformed_class_rank(scene, truth, demo, min_volume);
}

namespace {

// a / b: 1 when both are 0, infinity when only b is.
double ratio_of(double a, double b) {
  if (b > 0.0) return a / b;
  return a > 0.0 ? std::numeric_limits<double>::infinity() : 1.0;
}

}  // namespace

BehaviourMatch strict_behaviour(const engine::Scene& scene, const TruthEvaluation& demo,
                                const TruthEvaluation& plan, const BehaviourRule& rule) {
  BehaviourMatch m;
  double total_demo = 0.0, total_plan = 0.0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    total_demo += demo.volumes[i];
    total_plan += plan.volumes[i];
  }
  double largest = 0.0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const double d = total_demo > 0.0 ? demo.volumes[i] / total_demo : 0.0;
    const double p = total_plan > 0.0 ? plan.volumes[i] / total_plan : 0.0;
    m.share_distance += 0.5 * std::abs(p - d);
    if (std::abs(p - d) > largest) {
      largest = std::abs(p - d);
      m.most_changed = scene.objects[i].name;
      m.demo_share = d;
      m.plan_share = p;
    }
  }
  if ((total_demo > 0.0) != (total_plan > 0.0)) m.share_distance = 1.0;
  m.volume_ratio = ratio_of(total_plan, total_demo);
  m.cost_ratio = ratio_of(plan.total, demo.total);
  m.superior = m.cost_ratio < 1.0;
  char buffer[240];
  if (m.share_distance > rule.share_distance) {
    std::snprintf(
        buffer, sizeof buffer,
        "the plan deforms other objects: shares differ by %.2f (at most %.2f), %s %.0f %% "
        "of the demonstration's volume, %.0f %% of the plan's",
        m.share_distance, rule.share_distance, m.most_changed.c_str(), 100.0 * m.demo_share,
        100.0 * m.plan_share);
    m.problem = buffer;
  } else if (m.volume_ratio > rule.volume_factor || m.volume_ratio * rule.volume_factor < 1.0) {
    std::snprintf(buffer, sizeof buffer,
                  "the plan displaces %.3gx the demonstration's volume (within %.3gx either way)",
                  m.volume_ratio, rule.volume_factor);
    m.problem = buffer;
  } else if (m.cost_ratio > rule.cost_factor) {
    std::snprintf(buffer, sizeof buffer, "the plan costs %.3gx its demonstration (at most %.3gx)",
                  m.cost_ratio, rule.cost_factor);
    m.problem = buffer;
  }
  if (m.superior) m.problem.clear();
  m.ok = m.problem.empty();
  return m;
}

std::vector<ClassRatio> class_ratios(const engine::Scene& scene, const std::vector<double>& truth,
                                     const std::vector<std::optional<double>>& learned) {
  const auto labels = scene.class_labels();
  const std::size_t k_count = labels.size();
  std::vector<double> log_truth(k_count, 0.0), log_learned(k_count, 0.0);
  std::vector<int> count(k_count, 0);
  std::vector<bool> complete(k_count, true);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto k = static_cast<std::size_t>(
        std::find(labels.begin(), labels.end(), scene.objects[i].class_label) - labels.begin());
    log_truth[k] += std::log(truth[i]);
    ++count[k];
    if (learned[i] && *learned[i] > 0.0)
      log_learned[k] += std::log(*learned[i]);
    else
      complete[k] = false;
  }
  std::vector<std::size_t> order(k_count);
  for (std::size_t k = 0; k < k_count; ++k) {
    order[k] = k;
    log_truth[k] /= count[k];
    log_learned[k] /= count[k];
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return log_truth[a] < log_truth[b]; });
  std::vector<ClassRatio> out;
  for (std::size_t x = 0; x < k_count; ++x) {
    for (std::size_t y = x + 1; y < k_count; ++y) {
      const std::size_t lo = order[x], hi = order[y];
      if (!(log_truth[lo] < log_truth[hi])) continue;
      ClassRatio r{labels[lo], labels[hi], std::exp(log_truth[hi] - log_truth[lo]), std::nullopt};
      if (complete[lo] && complete[hi]) r.learned = std::exp(log_learned[hi] - log_learned[lo]);
      out.push_back(r);
    }
  }
  return out;
}

json class_ratios_json(const engine::Scene& scene, const std::vector<double>& truth,
                       const std::vector<std::optional<double>>& learned) {
  json out = json::array();
  for (const auto& x : class_ratios(scene, truth, learned)) {
    out.push_back({{"lower", x.lower},
                   {"higher", x.higher},
                   {"truth", x.truth},
                   {"learned", x.learned ? json(*x.learned) : json(nullptr)}});
  }
  return out;
}

std::vector<engine::Pose> demonstration_poses(const Demonstration& demo,
                                              const engine::DemonstrationTask& task) {
  std::vector<engine::Pose> poses = {task.start};
  for (const auto& s : demo.steps) poses.push_back(s.pose);
  return poses;
}

engine::DemonstrationTask demonstration_task(const Demonstration& demo,
                                             const engine::Scene& scene) {
  json document;
  try {
    document = json::parse(demo.task_json);
  } catch (const json::exception& e) {
    throw engine::InputError(demo.file, "task", std::string("not JSON: ") + e.what());
  }
  return engine::task_from_json(document, demo.file + ": task", scene);
}

std::optional<bool> ordered_like_truth(const engine::Scene& scene,
                                       const nlohmann::json& sensitivities) {
  const auto truth = engine::ground_truth_sensitivities(scene);
  bool ok = true;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    for (std::size_t j = 0; j < truth.size(); ++j) {
      if (!truth[i] || !truth[j]) return std::nullopt;
      if (!(*truth[i] < *truth[j])) continue;
      const std::string& a = scene.objects[i].name;
      const std::string& b = scene.objects[j].name;
      if (!sensitivities.is_object() || !sensitivities.contains(a) || !sensitivities.contains(b) ||
          !(sensitivities[a].get<double>() < sensitivities[b].get<double>())) {
        ok = false;
      }
    }
  }
  return ok;
}

}  // namespace sensei::app::method
