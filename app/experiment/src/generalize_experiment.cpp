/// \file
/// \brief `sensei experiment generalize`: offset targets and a blocking obstacle (seed Fig. 6).

#include "experiment_internal.hpp"

namespace sensei::app::experiment {
namespace {

// Distance (m) from `p` to the segment a-b.
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

struct ObstaclePlacement {
  bool ok = false;
  std::string note;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double half = 0.0;      // half edge of the cube (m)
  double fraction = 0.0;  // where on the demonstration's tip path (arc length fraction)
};

// A cube obstacle centred on the demonstration's tip path, in its middle half (arc length 25% to
// 75%) where the tip is in free space: the point there farthest from all material (bounding
// boxes of the scene's bodies, a conservative distance), from the probe at the start and from the
// target's tolerance ball; half edge = half that distance (so even its corners keep clear), at
// most 3 cm, small enough that the probe can pass it inside the task's funnel, and at least
// two voxels.
ObstaclePlacement place_obstacle(const engine::Scene& scene, const engine::DemonstrationTask& task,
                                 const std::vector<engine::Pose>& demo) {
  ObstaclePlacement best;
  const auto* probe = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (!probe) {
    best.note = "only the cylinder probe (cube6) has an obstacle scenario";
    return best;
  }
  std::vector<Eigen::Vector3d> tips;
  std::vector<double> arc = {0.0};
  for (const auto& p : demo) {
    tips.push_back(engine::probe_tip(scene, p));
    if (tips.size() > 1) arc.push_back(arc.back() + (tips.back() - tips[tips.size() - 2]).norm());
  }
  const Eigen::Vector3d start_tip = engine::probe_tip(scene, task.start);
  const Eigen::Vector3d start_tail = 2.0 * task.start.position - start_tip;
  const double length = arc.back();
  if (length <= 0.0) {
    best.note = "the demonstration does not move";
    return best;
  }
  double best_score = -1.0;
  for (int pass = 0; pass < 2 && best_score < 4.0 * scene.voxel_size; ++pass) {
    for (std::size_t k = 0; k < tips.size(); ++k) {
      const double f = arc[k] / length;
      if (pass == 0 && (f < 0.25 || f > 0.75)) continue;
      const Eigen::Vector3d& p = tips[k];
      double score = segment_distance(p, start_tail, start_tip) - probe->radius;
      score = std::min(score, (p - task.target).norm() - task.tolerance);
      for (const auto& o : scene.objects)
        score = std::min(score, engine::shape_bounds(o.shape, o.pose).exteriorDistance(p));
      for (const auto& o : scene.obstacles)
        score = std::min(score, engine::shape_bounds(o.shape, o.pose).exteriorDistance(p));
      if (score > best_score) {
        best_score = score;
        best.centre = p;
        best.fraction = f;
      }
    }
  }
  // Beside the demonstrated line rather than across it: the probe is a rigid rod in a narrow
  // funnel (its side planes tilt about 10 degrees off the insertion direction), so it cannot pass
  // a cube centred on its line; a cube that overlaps the demonstrated probe by two voxels from
  // the side of the nearest side plane blocks the demonstration and leaves the plan the other
  // side. Its near face lies at least `half` from its centre in any direction.
  const Eigen::Vector3d d = (task.target - start_tip).normalized();
  Eigen::Vector3d toward = d.cross(Eigen::Vector3d::UnitZ());
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& plane : task.planes) {
    if (std::abs(plane.normal.dot(d)) > 0.5) continue;  // a stop plane across the way
    const double w = (best.centre - plane.point).dot(plane.normal);
    if (w < nearest) {
      nearest = w;
      toward = -(plane.normal - plane.normal.dot(d) * d);
    }
  }
  if (toward.norm() < 1e-9) toward = d.cross(Eigen::Vector3d::UnitX());
  toward.normalize();
  best.half = std::min(0.5 * best_score, 0.015);
  if (best.half < 2.0 * scene.voxel_size) {
    best.note = "no free point on the demonstration's tip path leaves room for an obstacle";
    return best;
  }
  best.centre += toward * (best.half + probe->radius - 2.0 * scene.voxel_size);
  best.ok = true;
  return best;
}

// The unit vectors perpendicular to the insertion direction (start tip to target): u horizontal
// (d x z, or d x x when d is vertical), v = d x u.
std::pair<Eigen::Vector3d, Eigen::Vector3d> perpendiculars(const engine::Scene& scene,
                                                           const engine::DemonstrationTask& task) {
  const Eigen::Vector3d d = (task.target - engine::probe_tip(scene, task.start)).normalized();
  Eigen::Vector3d u = d.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = d.cross(Eigen::Vector3d::UnitX());
  u.normalize();
  return {u, d.cross(u).normalized()};
}

json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

Eigen::Vector3d vec3(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

struct ScenarioSpec {
  std::string id, label;
  int axis;  // 0 u, 1 v, -1 obstacle
  double sign;
  int index;  // in the full list: trial seeds do not depend on --scenarios
};

// The scenarios --scenarios asks for (all when empty), in the full list's order.
std::vector<ScenarioSpec> scenario_specs(const ExperimentOptions& o) {
  const double offset = o.offset;
  const std::vector<ScenarioSpec> all_specs = {
      {"offset_u+", "target +" + format_number(100 * offset) + " cm along u", 0, 1.0, 0},
      {"offset_u-", "target -" + format_number(100 * offset) + " cm along u", 0, -1.0, 1},
      {"offset_v+", "target +" + format_number(100 * offset) + " cm along v", 1, 1.0, 2},
      {"offset_v-", "target -" + format_number(100 * offset) + " cm along v", 1, -1.0, 3},
      {"obstacle", "rigid cube beside the demonstrated line, blocking it", -1, 0.0, 4}};
  std::vector<ScenarioSpec> specs;
  for (const auto& s : all_specs) {
    if (o.scenarios.empty() ||
        std::find(o.scenarios.begin(), o.scenarios.end(), s.id) != o.scenarios.end())
      specs.push_back(s);
  }
  return specs;
}

// The task of each scenario (the demonstrated task itself for the obstacle; none when an offset
// target is unusable), with each scenario's entry of `g` (available, target, note).
std::vector<std::optional<engine::DemonstrationTask>> scenario_tasks_of(
    const engine::Scene& scene, const engine::DemonstrationTask& task,
    const std::vector<ScenarioSpec>& specs, double offset, json& g) {
  const Eigen::Vector3d u = vec3(g["u"]), v = vec3(g["v"]);
  std::vector<std::optional<engine::DemonstrationTask>> scenario_tasks;
  for (const auto& s : specs) {
    json info = {{"available", false}};
    if (s.axis < 0) {
      scenario_tasks.push_back(task);
      g[s.id] = info;
      continue;
    }
    engine::DemonstrationTask moved = task;
    moved.target = task.target + s.sign * offset * (s.axis == 0 ? u : v);
    info["target"] = vec_json(moved.target);
    std::string why;
    if (!scene.workspace.contains(moved.target)) why = "the offset target leaves the workspace";
    for (const auto& p : task.planes) {
      if ((moved.target - p.point).dot(p.normal) < scene.voxel_size)
        why = "the offset target leaves the task's funnel (a collision plane)";
    }
    if (engine::target_reached(scene, moved, task.start))
      why = "the start already reaches the offset target";
    if (why.empty()) {
      info["available"] = true;
      scenario_tasks.push_back(moved);
    } else {
      info["note"] = why;
      scenario_tasks.push_back(std::nullopt);
    }
    g[s.id] = info;
  }
  return scenario_tasks;
}

// The scene with the obstacle of one task, its voxel model and costs (empty when not placed).
struct BlockedScene {
  std::unique_ptr<engine::Scene> scene;
  std::unique_ptr<engine::VoxelModel> model;
  std::unique_ptr<engine::DeformationCost> cost;
  std::unique_ptr<MarginPlanningModel> margin;
};

// The obstacle scenario of task k: the blocked scene when the obstacle is placed, with its entry
// `oinfo` (available, centre, size, whether it blocks the demonstration, or a note).
BlockedScene blocked_scene(const PlanningRun& run, std::size_t k, bool with_obstacle, json& oinfo) {
  const engine::DemonstrationTask& task = run.set.tasks[k];
  ObstaclePlacement place;
  place.note = "not asked for (--scenarios)";
  if (with_obstacle) place = place_obstacle(run.scene, task, run.set.poses[k]);
  BlockedScene b;
  if (!place.ok) {
    oinfo = {{"available", false}, {"note", place.note}};
    return b;
  }
  b.scene = std::make_unique<engine::Scene>(run.scene);
  engine::RigidObstacle obstacle;
  obstacle.name = "blocker";
  obstacle.shape = engine::BoxShape{Eigen::Vector3d::Constant(2.0 * place.half)};
  obstacle.pose.position = place.centre;
  obstacle.color = {0.85f, 0.1f, 0.1f};
  b.scene->obstacles.push_back(obstacle);
  progress(task.name + ": voxelising the scene with a " + format_number(200 * place.half) +
           " cm rigid cube at " + format_number(100 * place.fraction) +
           "% of the demonstration's tip path");
  b.model = std::make_unique<engine::VoxelModel>(*b.scene);
  b.cost = std::make_unique<engine::DeformationCost>(*b.model);
  b.margin = std::make_unique<MarginPlanningModel>(*b.cost, run.o.plan_margin, "experiment",
                                                   "plan_margin");
  const bool start_free = b.cost->configuration(task.start).valid;
  const bool demo_valid = evaluate_under_truth(*b.cost, run.set.poses[k], run.truth).valid;
  oinfo = {{"available", start_free && !demo_valid},
           {"centre", vec_json(place.centre)},
           {"size_m", 2.0 * place.half},
           {"path_fraction", place.fraction},
           {"start_free", start_free},
           {"demonstration_valid", demo_valid}};
  if (!start_free) oinfo["note"] = "the obstacle overlaps the probe at the start";
  if (demo_valid) oinfo["note"] = "the demonstration passes the obstacle (not blocked)";
  return b;
}

// One plan of task k in scenario s: where it is planned (the blocked scene for the obstacle).
struct ScenarioPlan {
  std::size_t k, variant;
  const ScenarioSpec& s;
  const engine::DemonstrationTask& task;  // the scenario's task
  const engine::DeformationCost& cost;
  const planning::PlanningModel& planning_model;
  int trial;
};

// Plans it, writes the plan (and trial 0's picture and video), appends its row and timing.
void plan_scenario(const PlanningRun& run, const json& header, const ScenarioPlan& p, json& rows,
                   json& timing) {
  const ExperimentOptions& o = run.o;
  const engine::Scene& scene = run.scene;
  const std::vector<double>& truth = run.truth;
  const DemonstrationSet& set = run.set;
  const PlanVariant& variant = run.variants[p.variant];
  const fs::path& dir = run.dir;
  const std::size_t k = p.k;
  const ScenarioSpec& s = p.s;
  const engine::DemonstrationTask& task = set.tasks[k];
  const int trial = p.trial;
  planning::PlanSettings ps;
  ps.time_limit = variant.time;
  ps.max_iterations = variant.iterations;
  ps.refine_iterations = o.refine;
  ps.seed =
      trial_seed(o.seed, static_cast<int>(p.variant * 8 + s.index), static_cast<int>(k), trial);
  const planning::PlanResult r =
      planning::plan(p.planning_model, p.task, variant.sensitivities, ps);
  const bool solved = r.status == planning::PlanStatus::kSolved;
  json row = {
      {"variant", variant.id}, {"task", task.name},
      {"scenario", s.id},      {"trial", trial},
      {"seed", ps.seed},       {"status", solved ? "solved" : planning::to_string(r.status)}};
  std::string line = "trial " + std::to_string(trial) + " " + variant.id + " " + task.name + " " +
                     s.id + ": " + planning::to_string(r.status);
  if (solved) {
    const TruthEvaluation e = evaluate_under_truth(p.cost, r.path.poses, truth);
    row["evaluation"] = evaluation_json(scene, e);
    row["volumes_flat"] = row["evaluation"]["volumes_m3"];
    row["class_cost_flat"] = row["evaluation"]["class_cost"];
    row["deformed_class"] = class_rank_label(scene, truth, deformed_class_rank(scene, truth, e));
    row["same_behaviour"] = same_behaviour(scene, truth, run.demo_evals[k], e);
    const std::string stem = variant.id + "-" + task.name + "-" + s.id;
    const std::string plan_file = "plans/" + stem + "-" + std::to_string(trial) + ".csv";
    row["plan"] = plan_file;
    engine::write_file_atomically((dir / plan_file).string(), engine::format_path(r.path));
    line += ", deforms " + row["deformed_class"].get<std::string>() + " (demonstration " +
            header["demonstrations"][k]["deformed_class"].get<std::string>() + ")" +
            (e.valid ? "" : ", INVALID");
    if (trial == 0 && o.pictures) {
      fs::create_directories(dir / "compare");
      write_png((dir / "compare" / (stem + ".png")).string(),
                comparison_picture({p.cost, p.task}, {set.poses[k], run.demo_evals[k]},
                                   {r.path.poses, e}, {"", cv::Size(400, 300)}));
    }
    // Videos replay the recording in the scene: with the obstacle in place the recorded
    // commands would run into it, so the obstacle scenario has pictures only.
    if (trial == 0 && o.videos && s.axis >= 0) {
      fs::create_directories(dir / "compare");
      progress("rendering the side-by-side video of " + task.name + " " + s.id);
      write_comparison_video((dir / "compare" / (stem + ".mp4")).string(), {p.cost, p.task},
                             set.demos[k], r.path.poses, truth, {"", cv::Size(400, 300)});
    }
  }
  json entry = plan_timing(r);
  entry["variant"] = variant.id;
  entry["task"] = task.name;
  entry["scenario"] = s.id;
  entry["trial"] = trial;
  timing.push_back(entry);
  rows.push_back(row);
  progress(with_plan_time(line, r));
}

}  // namespace

int run_generalize(const PlanningRun& run, const Shard& shard, json header,
                   std::chrono::steady_clock::time_point t_start) {
  const ExperimentOptions& o = run.o;
  const engine::Scene& scene = run.scene;
  const std::vector<double>& truth = run.truth;
  const DemonstrationSet& set = run.set;
  const std::vector<ScenarioSpec> specs = scenario_specs(o);
  const bool with_obstacle = !specs.empty() && specs.back().axis < 0;
  header["settings"]["offset_m"] = o.offset;
  header["settings"]["scenarios"] = json::array();
  for (const auto& sc : specs) header["settings"]["scenarios"].push_back(sc.id);
  header["scenarios"] = json::array();
  for (const auto& s : specs) header["scenarios"].push_back({{"id", s.id}, {"label", s.label}});
  header["generalize"] = json::object();
  for (std::size_t k = 0; k < set.tasks.size(); ++k) {
    header["demonstrations"][k]["deformed_class"] =
        class_rank_label(scene, truth, deformed_class_rank(scene, truth, run.demo_evals[k]));
  }

  json rows = json::array(), timing = json::array();
  // Task by task (one obstacle model at a time), every trial, variant and scenario.
  for (std::size_t k = 0; k < set.tasks.size(); ++k) {
    const engine::DemonstrationTask& task = set.tasks[k];
    const auto [u, v] = perpendiculars(scene, task);
    json g = json::object();
    g["u"] = vec_json(u);
    g["v"] = vec_json(v);
    const auto scenario_tasks = scenario_tasks_of(scene, task, specs, o.offset, g);
    const BlockedScene blocked = blocked_scene(run, k, with_obstacle, g["obstacle"]);
    header["generalize"][task.name] = g;
    for (int trial = shard.index; trial < o.trials; trial += shard.count) {
      for (std::size_t vi = 0; vi < run.variants.size(); ++vi) {
        for (std::size_t si = 0; si < specs.size(); ++si) {
          const ScenarioSpec& s = specs[si];
          if (!g[s.id]["available"].get<bool>()) continue;
          const bool obstacle = s.axis < 0;
          plan_scenario(
              run, header,
              ScenarioPlan{k, vi, s, *scenario_tasks[si], obstacle ? *blocked.cost : run.cost,
                           obstacle ? blocked.margin->planning() : run.planning_model, trial},
              rows, timing);
        }
      }
    }
  }
  sort_rows(header, rows);
  sort_rows(header, timing);
  return finish_run(run.dir, header, rows, timing, t_start);
}

}  // namespace sensei::app::experiment
