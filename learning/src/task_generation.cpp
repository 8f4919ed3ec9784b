#include "sensei/learning/task_generation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <utility>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/seeding.hpp"
#include "sensei/learning/smooth_noise.hpp"

namespace sensei::learning {

using engine::CollisionPlane;
using engine::InputError;
using engine::Pose;

namespace {

constexpr double kHalfDiagonal = 0.8660254037844386;  // sqrt(3) / 2

std::string scene_file(const engine::Scene& scene) {
  return scene.source_file.empty() ? scene.name : scene.source_file;
}

const engine::CylinderProbe& cylinder_of(const engine::Scene& scene) {
  const auto* c = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (!c) {
    throw InputError(scene_file(scene), "probe",
                     "automatic task generation needs a cylinder probe (5DoF scene); planar "
                     "(polygon probe) scenes are not supported yet");
  }
  return *c;
}

// The task as a reader of its file gets it: format_task and task_from_json, repeated until the
// text no longer changes (reading normalises axes and normals, which can move their last bits).
// Only such a task reads back bit for bit, so that a recording of it (which embeds the task as
// format_task writes it) replays from the very start pose it was recorded from. Some directions
// never settle (the last bits alternate); those return nothing.
std::optional<engine::DemonstrationTask> settle(engine::DemonstrationTask task,
                                                const engine::Scene& scene) {
  std::string text = engine::format_task(task, scene);
  for (int round = 0; round < 4; ++round) {
    task = engine::task_from_json(nlohmann::json::parse(text), "generated task", scene);
    std::string again = engine::format_task(task, scene);
    if (again == text) return task;
    text = std::move(again);
  }
  return std::nullopt;
}

// The SDF gradient of `sdf` at `p` by central differences over one cell (zero at the border).
Eigen::Vector3d sdf_gradient(const engine::Grid3<float>& sdf, const Eigen::Vector3d& p) {
  const auto& g = sdf.geometry();
  const Eigen::Vector3i c = g.cell_of(p);
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3i step = Eigen::Vector3i::Unit(k);
    if (!g.in_bounds(c + step) || !g.in_bounds(c - step)) return Eigen::Vector3d::Zero();
    gradient[k] = (sdf.at(c + step) - sdf.at(c - step)) / (2 * g.resolution());
  }
  return gradient;
}

}  // namespace

Pose insertion_end(const engine::Scene& scene, const Pose& start, const Eigen::Vector3d& target) {
  Pose end = start;
  end.position += target - engine::probe_tip(scene, start);
  return end;
}

const char* target_rule_name(TargetRule rule) {
  switch (rule) {
    case TargetRule::kCavity:
      return "cavity";
    case TargetRule::kFree:
      return "free";
    case TargetRule::kAuto:
      break;
  }
  return "auto";
}

std::optional<TargetRule> target_rule_from_name(const std::string& name) {
  for (TargetRule rule : {TargetRule::kAuto, TargetRule::kCavity, TargetRule::kFree}) {
    if (name == target_rule_name(rule)) return rule;
  }
  return std::nullopt;
}

AdjacencyGraph adjacency_graph(const engine::VoxelModel& model) {
  std::vector<std::pair<int, int>> pairs;
  for (const auto& p : model.adjacency()) pairs.emplace_back(p.a, p.b);
  return AdjacencyGraph(static_cast<int>(model.object_count()), pairs);
}

// ---------------------------------------------------------------------------------------------
// Checks

bool planes_exclude_object(const engine::VoxelModel& model, int object,
                           const std::vector<CollisionPlane>& planes, double margin) {
  const auto& grid = model.grid();
  const auto& voxels = model.object_voxels(object);
  if (voxels.cells.empty()) return true;
  const double limit = margin + kHalfDiagonal * grid.resolution();
  auto outside = [&](const Eigen::Vector3d& p) {
    for (const auto& plane : planes) {
      if ((p - plane.point).dot(plane.normal) < -limit) return true;
    }
    return false;
  };
  // The whole box of cell centres beyond one plane settles it at once.
  const Eigen::Vector3d lo = grid.centre(voxels.box.min), hi = grid.centre(voxels.box.max);
  for (const auto& plane : planes) {
    bool all = true;
    for (int corner = 0; corner < 8 && all; ++corner) {
      const Eigen::Vector3d p((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(),
                              (corner & 4) ? hi.z() : lo.z());
      all = (p - plane.point).dot(plane.normal) < -limit;
    }
    if (all) return true;
  }
  for (std::uint32_t cell : voxels.cells) {
    if (!outside(grid.centre(grid.coordinates(cell)))) return false;
  }
  return true;
}

TaskCheck check_task(const engine::VoxelModel& model, const engine::DemonstrationTask& task) {
  const engine::Scene& scene = model.scene();
  const auto& probe = cylinder_of(scene);
  const int o1 = scene.object_index(task.pair.first), o2 = scene.object_index(task.pair.second);
  TaskCheck check;
  auto fail = [&](const std::string& problem) {
    if (check.problem.empty()) check.problem = problem;
  };
  const engine::DeformationCost cost(model);

  const auto at_start = cost.configuration(task.start);
  check.start_free = at_start.valid;
  for (double v : at_start.features) check.start_free = check.start_free && v == 0.0;
  if (!check.start_free) fail("the probe at the start pose overlaps material");

  const Pose end = insertion_end(scene, task.start, task.target);
  const int steps = std::max(64, cost.steps_between(task.start, end));
  check.respects_planes = true;
  for (int i = 0; i <= steps && check.respects_planes; ++i) {
    const Pose pose = engine::interpolate(task.start, end, static_cast<double>(i) / steps);
    check.respects_planes = engine::probe_respects_planes(scene.probe, pose, task.planes);
  }
  if (!check.respects_planes) fail("the straight insertion crosses a collision plane");

  const auto insertion = cost.path({task.start, end});
  check.rigid_free = insertion.valid;
  check.features = insertion.features;
  if (!check.rigid_free) fail("the straight insertion overlaps a rigid obstacle");

  check.excludes_others = true;
  for (int j = 0; j < static_cast<int>(scene.objects.size()); ++j) {
    if (j == o1 || j == o2) continue;
    if (!planes_exclude_object(model, j, task.planes, probe.radius)) {
      check.excludes_others = false;
      fail("the funnel does not keep the probe away from \"" + scene.objects[j].name + "\"");
    }
  }
  check.reaches_target = engine::target_reached(scene, task, end);
  if (!check.reaches_target) fail("the straight insertion does not reach the target");
  return check;
}

// ---------------------------------------------------------------------------------------------
// Leaning

std::optional<Leans> lean_insertions(const engine::VoxelModel& model,
                                     const engine::DemonstrationTask& task,
                                     const Eigen::Vector3d& edge, double shift) {
  const engine::Scene& scene = model.scene();
  const int o1 = scene.object_index(task.pair.first), o2 = scene.object_index(task.pair.second);
  const Eigen::Vector3d axis = (task.target - edge).normalized();
  Eigen::Vector3d towards_first =
      sdf_gradient(model.object_sdf(o2), edge) - sdf_gradient(model.object_sdf(o1), edge);
  towards_first -= towards_first.dot(axis) * axis;
  if (towards_first.norm() < 1e-6) return std::nullopt;
  towards_first.normalize();
  const engine::DeformationCost cost(model);
  const Pose end = insertion_end(model.scene(), task.start, task.target);
  auto shifted = [&](double by) {
    Pose a = task.start, b = end;
    a.position += by * towards_first;
    b.position += by * towards_first;
    return cost.path({a, b});
  };
  const auto first = shifted(shift), second = shifted(-shift);
  if (!first.valid || !second.valid) return std::nullopt;
  return Leans{first.features, second.features};
}

bool leans_agree(const Leans& leans, int o1, int o2, double symmetry) {
  const double a1 = leans.first[o1], a2 = leans.first[o2];
  const double b1 = leans.second[o1], b2 = leans.second[o2];
  if (!(a1 >= 2 * a2 && b2 >= 2 * b1)) return false;
  const double total_a = a1 + a2, total_b = b1 + b2;
  return std::max(total_a, total_b) <= symmetry * std::min(total_a, total_b);
}

namespace {

// The seam between objects o1 and o2: cells of the medial surface between them (|d1 - d2| <= one
// cell) with the smallest min(d1, d2), within one cell and the adjacency gap.
std::vector<std::size_t> seam_cells(const engine::VoxelModel& model, int o1, int o2) {
  const engine::Scene& scene = model.scene();
  const auto& grid = model.grid();
  const double res = grid.resolution();
  const auto& env = model.environment_sdf();
  const auto& d1 = model.object_sdf(o1);
  const auto& d2 = model.object_sdf(o2);
  const int grow = static_cast<int>(std::ceil(std::max(scene.adjacency_gap, res) / res)) + 2;
  const engine::CellBox b1 = model.object_voxels(o1).box.grown(grow, grid);
  const engine::CellBox b2 = model.object_voxels(o2).box.grown(grow, grid);
  // Each object's SDF covers its own box grown by the model's margin (more than `grow`), on a
  // grid of its own: `first1` / `first2` are its first cell in the scene grid's coordinates.
  const Eigen::Vector3i first1 = grid.cell_of(d1.geometry().centre(Eigen::Vector3i::Zero()));
  const Eigen::Vector3i first2 = grid.cell_of(d2.geometry().centre(Eigen::Vector3i::Zero()));
  engine::CellBox box;
  box.min = b1.min.cwiseMax(b2.min).cwiseMax(first1).cwiseMax(first2);
  box.max = b1.max.cwiseMin(b2.max)
                .cwiseMin(first1 + d1.geometry().dims() - Eigen::Vector3i::Ones())
                .cwiseMin(first2 + d2.geometry().dims() - Eigen::Vector3i::Ones());
  std::vector<std::pair<std::size_t, float>> medial;
  if (!box.empty()) {
    for (int z = box.min.z(); z <= box.max.z(); ++z) {
      for (int y = box.min.y(); y <= box.max.y(); ++y) {
        for (int x = box.min.x(); x <= box.max.x(); ++x) {
          const Eigen::Vector3i c(x, y, z);
          const std::size_t i = grid.index(c);
          const float a = d1.at(c - first1), b = d2.at(c - first2);
          // Free cells, and cells of the pair's own material within half a cell of its surface:
          // a seam narrower than a cell (a 2 mm slot between 5 mm voxels) holds no free centre.
          const bool near_both = a >= -0.5 * res && b >= -0.5 * res;
          if ((env[i] > 0 || std::min(a, b) < 0) && near_both && std::abs(a - b) <= res) {
            medial.emplace_back(i, std::min(a, b));
          }
        }
      }
    }
  }
  float closest = std::numeric_limits<float>::infinity();
  for (const auto& [i, m] : medial) closest = std::min(closest, m);
  std::vector<std::size_t> seam;
  for (const auto& [i, m] : medial) {
    if (m <= closest + res && m <= std::max(scene.adjacency_gap, 2 * res)) seam.push_back(i);
  }
  return seam;
}

// The funnel of a task along `axis` (unit) ending at `target`: `settings.funnel_sides` side
// planes, a cap just past the target and a back plane behind the start pose's tail (`tail`).
std::vector<CollisionPlane> funnel_planes(const TaskGenerationSettings& settings,
                                          const Eigen::Vector3d& target,
                                          const Eigen::Vector3d& axis,
                                          const Eigen::Vector3d& tail) {
  const double tan_angle = std::tan(settings.funnel_half_angle_deg * M_PI / 180.0);
  const Eigen::Vector3d least =
      std::abs(axis.x()) <= std::min(std::abs(axis.y()), std::abs(axis.z()))
          ? Eigen::Vector3d::UnitX()
          : (std::abs(axis.y()) <= std::abs(axis.z()) ? Eigen::Vector3d::UnitY()
                                                      : Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d u = axis.cross(least).normalized();
  const Eigen::Vector3d v = axis.cross(u);
  std::vector<CollisionPlane> planes;
  for (int k = 0; k < settings.funnel_sides; ++k) {
    const double angle = 2 * M_PI * k / settings.funnel_sides;
    const Eigen::Vector3d e = std::cos(angle) * u + std::sin(angle) * v;
    planes.push_back(
        {target + settings.funnel_half_width * e, -(e + tan_angle * axis).normalized()});
  }
  planes.push_back({target + axis * settings.tolerance, -axis});
  planes.push_back({tail - axis * settings.back_margin, axis});
  return planes;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// TaskGenerator

TaskGenerator::TaskGenerator(const engine::VoxelModel& model, TaskGenerationSettings settings,
                             InsertionFilter filter)
    : model_(model),
      settings_(settings),
      filter_(std::move(filter)),
      inside_(model.environment_sdf()) {
  const engine::Scene& scene = model.scene();
  cylinder_of(scene);
  const auto& s = settings_;
  std::string problem;
  if (!(s.range_min > 0 && s.range_max >= s.range_min)) {
    problem = "target range: expected 0 < min <= max";
  } else if (!(s.clearance >= 0)) {
    problem = "target clearance: expected >= 0";
  } else if (!(s.tolerance > 0)) {
    problem = "tolerance: expected > 0";
  } else if (!(s.funnel_half_width > 0) || !(s.funnel_half_angle_deg >= 0) ||
             !(s.funnel_half_angle_deg < 80) || s.funnel_sides < 3) {
    problem = "funnel: expected half-width > 0, half-angle in [0, 80) degrees, >= 3 sides";
  } else if (s.max_tries < 1) {
    problem = "max tries: expected >= 1";
  } else if (!(s.balance >= 0 && s.balance <= 1)) {
    problem = "balance: expected a fraction in [0, 1]";
  } else if (!(s.lean_shift_radii >= 0) || !(s.lean_symmetry >= 1)) {
    problem = "lean: expected a shift >= 0 probe radii and a symmetry >= 1";
  } else if (!(s.lean_ratio >= 0) || !std::isfinite(s.lean_ratio)) {
    problem = "lean_ratio: expected a finite ratio >= 0 (0: no check)";
  } else if (!(s.free_range_min > 0 && s.free_range_max >= s.free_range_min) ||
             !(s.free_clearance >= 0) || !(s.free_clearance_radii >= 0) ||
             !(s.free_channel_fraction >= 0 && s.free_channel_fraction <= 1)) {
    problem =
        "free rule: expected 0 < range min <= range max, clearances >= 0, channel fraction in "
        "[0, 1]";
  } else if (s.target_region && s.target_region->isEmpty()) {
    problem = "target region: expected min <= max";
  }
  if (!problem.empty()) throw InputError(scene_file(scene), "task generation settings", problem);
}

std::optional<GeneratedTask> TaskGenerator::candidate(int o1, int o2, const Eigen::Vector3d& edge,
                                                      const Eigen::Vector3d& axis,
                                                      const Eigen::Vector3d& target,
                                                      std::map<std::string, int>& rejected) {
  const engine::Scene& scene = model_.scene();
  const auto& probe = cylinder_of(scene);
  const auto& grid = model_.grid();
  const double res = grid.resolution();
  const auto& env = model_.environment_sdf();
  const auto& s = settings_;
  const double start_sdf = probe.radius + s.start_clearance;
  const double walk_limit = grid.bounds().diagonal().norm();
  // 3. Start pose: back along the axis from the edge point until the tip is outside, clear.
  Eigen::Vector3d tip = edge;
  bool found = false;
  for (double back = res; back <= walk_limit; back += res) {
    tip = edge - axis * back;
    const Eigen::Vector3i c = grid.cell_of(tip);
    if (!grid.in_bounds(c) || (env.at(c) >= start_sdf && !inside_.inside(c))) {
      found = true;
      break;
    }
  }
  if (!found) {
    ++rejected["no clear start outside"];
    return std::nullopt;
  }
  const Pose start = engine::pose_from_axis(tip - axis * (probe.length / 2), axis);
  const Eigen::Vector3d end_centre = target - axis * (probe.length / 2);
  if (!scene.workspace.contains(start.position) || !scene.workspace.contains(end_centre)) {
    ++rejected["probe centre leaves the workspace"];
    return std::nullopt;
  }

  // The funnel: side planes around the axis, a cap past the target, a back plane.
  const std::vector<CollisionPlane> planes =
      funnel_planes(s, target, axis, start.position - axis * (probe.length / 2));

  engine::DemonstrationTask task;
  task.name = scene.name + "-" + scene.objects[o1].name + "-" + scene.objects[o2].name;
  task.scene = scene.name;
  task.pair = {scene.objects[o1].name, scene.objects[o2].name};
  task.start = start;
  task.target = target;
  task.tolerance = s.tolerance;
  task.planes = planes;
  try {
    auto settled = settle(std::move(task), scene);
    if (!settled) {
      ++rejected["task does not read back bit for bit"];
      return std::nullopt;
    }
    task = std::move(*settled);
  } catch (const InputError& e) {
    ++rejected["task file rejected (" + e.problem() + ")"];
    return std::nullopt;
  }

  const TaskCheck check = check_task(model_, task);
  if (!check.ok()) {
    ++rejected[check.problem];
    return std::nullopt;
  }
  const double v1 = check.features[o1], v2 = check.features[o2];
  if (s.balance > 0 && !(std::min(v1, v2) >= s.balance * std::max(v1, v2) && v1 + v2 > 0)) {
    ++rejected["the straight insertion displaces one object of the pair far more (balance)"];
    return std::nullopt;
  }
  GeneratedTask out;
  if (s.lean_shift_radii > 0) {
    const std::optional<Leans> leans =
        lean_insertions(model_, task, edge, s.lean_shift_radii * probe.radius);
    if (!leans || !leans_agree(*leans, o1, o2, s.lean_symmetry)) {
      ++rejected["leaning into one object costs far more than into the other (lean)"];
      return std::nullopt;
    }
    out.lean_first = leans->first;
    out.lean_second = leans->second;
  }
  out.task = std::move(task);
  out.edge_point = edge;
  out.direction = axis;
  return out;
}

TaskGenerator::Limits TaskGenerator::free_limits(int o1, int o2) const {
  const auto& s = settings_;
  if (!s.free_scaled) return {s.range_min, s.range_max, s.clearance};
  const double res = model_.grid().resolution();
  auto size_of = [&](int o) {
    const engine::CellBox& box = model_.object_voxels(o).box;
    return box.empty() ? 0.0 : box.sizes().cast<double>().mean() * res;
  };
  const double size = std::min(size_of(o1), size_of(o2));
  const double radius = cylinder_of(model_.scene()).radius;
  Limits limits;
  limits.range_min = std::max(s.free_range_min * size, res);
  limits.range_max = std::max(s.free_range_max * size, limits.range_min);
  limits.clearance =
      std::min(s.clearance, std::max(s.free_clearance * size, s.free_clearance_radii * radius));
  return limits;
}

std::optional<GeneratedTask> TaskGenerator::draw(int o1, int o2,
                                                 const std::vector<std::size_t>& seam,
                                                 TargetRule rule, std::uint64_t seed,
                                                 std::map<std::string, int>& rejected) {
  const auto& grid = model_.grid();
  const auto& env = model_.environment_sdf();
  const auto& s = settings_;
  const Limits limits = rule == TargetRule::kFree ? free_limits(o1, o2)
                                                  : Limits{s.range_min, s.range_max, s.clearance};
  std::mt19937_64 rng(seed);
  for (int attempt = 1; attempt <= s.max_tries; ++attempt) {
    // 2. A target at a distance in T_range from a random edge point.
    const Eigen::Vector3d edge = grid.centre(grid.coordinates(seam[rng() % seam.size()]));
    Eigen::Vector3d target, axis;
    if (s.target_region) {
      // Uniform in the region, kept at a distance in T_range.
      const Eigen::Vector3d lo = s.target_region->min(), hi = s.target_region->max();
      for (int k = 0; k < 3; ++k) target[k] = lo[k] + engine::uniform01(rng) * (hi[k] - lo[k]);
      const double distance = (target - edge).norm();
      if (!(distance >= limits.range_min && distance <= limits.range_max)) {
        ++rejected["target region out of T_range of the edge point"];
        continue;
      }
      axis = (target - edge) / distance;
    } else {
      Eigen::Vector3d dir(standard_normal(rng), standard_normal(rng), standard_normal(rng));
      if (dir.norm() < 1e-9) continue;
      dir.normalize();
      const double distance =
          limits.range_min + engine::uniform01(rng) * (limits.range_max - limits.range_min);
      target = edge + dir * distance;
      axis = dir;
    }
    const Eigen::Vector3i cell = grid.cell_of(target);
    if (!grid.in_bounds(cell)) {
      ++rejected["target outside the grid"];
      continue;
    }
    if (env.at(cell) < limits.clearance) {
      ++rejected["target closer than T_clearance to material"];
      continue;
    }
    if (rule == TargetRule::kCavity && !inside_.inside(cell)) {
      ++rejected["target not inside"];
      continue;
    }
    if (rule == TargetRule::kCavity) {
      if (reachable_.empty()) {
        reachable_ = probe_reachable(env, cylinder_of(model_.scene()).radius);
      }
      if (reachable_[grid.index(cell)]) {
        ++rejected["target inside but open to the outside (a probe reaches it)"];
        continue;
      }
    }
    std::optional<GeneratedTask> out = candidate(o1, o2, edge, axis, target, rejected);
    if (!out) continue;
    if (rule == TargetRule::kFree && !free_channel_closed(model_, *out, s)) {
      ++rejected["a straight insertion of the funnel displaces little of the pair (free channel)"];
      continue;
    }
    if (s.lean_ratio > 0) {
      const CheapestInsertions cheapest =
          cheapest_insertions(model_, *out, s, s.lean_ratio, filter_);
      if (!lean_pays_off(cheapest, o1, o2)) {
        ++rejected
            ["the cheapest insertion deforms the same object more whichever is the less "
             "sensitive (lean payoff)"];
        continue;
      }
      out->cheapest_first = cheapest.first;
      out->cheapest_second = cheapest.second;
    }
    out->tries = attempt;
    out->edge_candidates = static_cast<int>(seam.size());
    out->rule = rule;
    out->range_min = limits.range_min;
    out->range_max = limits.range_max;
    out->clearance = limits.clearance;
    return out;
  }
  return std::nullopt;
}

GeneratedTask TaskGenerator::generate(int o1, int o2, std::uint64_t seed) {
  const engine::Scene& scene = model_.scene();
  cylinder_of(scene);  // throws for a polygon probe
  const int n = static_cast<int>(scene.objects.size());
  if (o1 < 0 || o2 < 0 || o1 >= n || o2 >= n || o1 == o2) {
    throw InputError(scene_file(scene), "pair", "expected two different objects of the scene");
  }
  const std::string pair_name = scene.objects[o1].name + ", " + scene.objects[o2].name;
  auto fail = [&](const std::string& problem) -> InputError {
    return InputError(scene_file(scene), "objects " + pair_name,
                      "cannot generate a demonstration task: " + problem);
  };

  // 1. The seam.
  const std::vector<std::size_t> seam = seam_cells(model_, o1, o2);
  if (seam.empty()) throw fail("the objects share no seam (they are not adjacent)");

  std::vector<TargetRule> rules;
  if (settings_.target_rule != TargetRule::kFree) rules.push_back(TargetRule::kCavity);
  if (settings_.target_rule != TargetRule::kCavity) rules.push_back(TargetRule::kFree);
  std::ostringstream why;
  why << "no target passed in " << settings_.max_tries << " tries";
  for (TargetRule rule : rules) {
    std::map<std::string, int> rejected;
    std::optional<GeneratedTask> out = draw(o1, o2, seam, rule, seed, rejected);
    if (out) return std::move(*out);
    if (rules.size() > 1)
      why << (rule == rules.front() ? ": " : "; ") << target_rule_name(rule) << " rule";
    why << " (";
    bool first = true;
    for (const auto& [reason, count] : rejected) {
      why << (first ? "" : "; ") << reason << ": " << count;
      first = false;
    }
    why << ")";
  }
  throw fail(why.str());
}

}  // namespace sensei::learning
