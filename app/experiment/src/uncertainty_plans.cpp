/// \file
/// \brief `sensei experiment uncertainty`: every task of an active run planned under the learned
/// values, under a cautious quantile of their bootstrap draws, and under each of the first draws;
/// how often the plan's behaviour (the most sensitive class it deforms) changes.

#include <tbb/parallel_for.h>

#include "experiment_internal.hpp"
#include "sensei/app/html_report.hpp"
#include "sensei/app/method/planning_values.hpp"
#include "sensei/app/method/uncertainty.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/planning_model.hpp"

namespace sensei::app::experiment {
namespace {

// The sensitivities file's first `count` bootstrap draws, an object without a value in a draw
// planned with `fill` (as the main job plans an unidentified object).
std::vector<std::vector<double>> planned_draws(const std::string& file, const engine::Scene& scene,
                                               int count, double fill) {
  const json document = engine::JsonReader::parse_file(file);
  const engine::JsonReader root(document, file);
  const auto block = root.maybe("uncertainty");
  if (!block) {
    root.fail(
        "no \"uncertainty\" block: run `sensei active` (or `sensei demo`) with --bootstrap "
        "N, N >= 2");
  }
  std::vector<std::vector<double>> out;
  for (const auto& draw : block->at("draw_values").array(2)) {
    if (static_cast<int>(out.size()) >= count) break;
    std::vector<double> s;
    for (const auto& object : scene.objects) {
      const auto v = draw.maybe(object.name);
      s.push_back(v && !v->json().is_null() ? v->positive_number() : fill);
    }
    out.push_back(std::move(s));
  }
  return out;
}

struct PlannedValues {
  std::string name;
  std::vector<double> s;
};

// Every task planned under every variant: the plans' behaviour, indexed task x variants +
// variant.
struct DrawPlans {
  std::vector<PlannedValues> variants;  // the learned values, the quantile, then the draws
  std::size_t draws = 0;                // how many of the variants are bootstrap draws
  unsigned iterations = 0;              // RRT* iterations per plan
  std::vector<int> rank;                // the most sensitive class a plan deforms; -1: no plan
  std::vector<char> same;               // the plan keeps its demonstration's behaviour
  std::vector<int> demo_rank;           // per task: the demonstration's class rank
};

// The plans' behaviour per task and variant as report.md, report.html and uncertainty.json in
// options.out; returns (draw plans that changed behaviour, draw plans).
std::pair<int, int> write_plans_across_draws(const ExperimentOptions& o, const engine::Scene& scene,
                                             const std::vector<double>& truth,
                                             const DemonstrationSet& set, const DrawPlans& plans) {
  const fs::path dir(o.out);
  const std::vector<PlannedValues>& variants = plans.variants;
  const std::size_t draws = plans.draws;
  const unsigned iterations = plans.iterations;
  const std::vector<int>& rank = plans.rank;
  const std::vector<char>& same = plans.same;
  const std::vector<int>& demo_rank = plans.demo_rank;
  const std::size_t tasks = set.tasks.size(), per = variants.size();
  std::ostringstream md;
  md << "# Plans across the bootstrap draws\n\nThe tasks of the active run `" << o.from_active
     << "`, each planned (RRT*, " << iterations << " iterations, seed " << o.seed
     << " + task) under the learned values, under the quantile " << format_number(o.quantile)
     << " of the bootstrap draws (each object's ratio to the least sensitive one), and under "
        "each of the first "
     << draws
     << " draws. Behaviour: the most sensitive class a path deforms (more than half a voxel). "
        "Changed: the behaviour differs from the plan under the learned values.\n\n"
     << "| task | demonstration | learned | quantile | draws changed | draws keeping the "
        "demonstrated behaviour |\n|---|---|---|---|---|---|\n";
  json rows = json::array();
  int changed_total = 0, draw_plans = 0, kept_total = 0;
  for (std::size_t k = 0; k < tasks; ++k) {
    auto label = [&](int r) {
      return r < 0 ? std::string("no plan") : class_rank_label(scene, truth, r);
    };
    int changed = 0, kept = 0, solved = 0;
    json ranks = json::array();
    for (std::size_t v = 2; v < per; ++v) {
      const int r = rank[k * per + v];
      ranks.push_back(r);
      if (r < 0) continue;
      ++solved;
      changed += r != rank[k * per];
      kept += same[k * per + v];
    }
    changed_total += changed;
    kept_total += kept;
    draw_plans += solved;
    md << "| " << set.tasks[k].name << " | " << label(demo_rank[k]) << " | " << label(rank[k * per])
       << " | " << label(rank[k * per + 1]) << " | " << changed << " of " << solved << " | " << kept
       << " of " << solved << " |\n";
    rows.push_back({{"task", set.tasks[k].name},
                    {"demonstration", demo_rank[k]},
                    {"learned", rank[k * per]},
                    {"quantile", rank[k * per + 1]},
                    {"learned_keeps_demonstrated", static_cast<bool>(same[k * per])},
                    {"quantile_keeps_demonstrated", static_cast<bool>(same[k * per + 1])},
                    {"draws", ranks},
                    {"draws_changed", changed},
                    {"draws_keeping_demonstrated", kept}});
  }
  md << "\nOver all tasks, " << changed_total << " of " << draw_plans
     << " plans under a bootstrap draw changed behaviour ("
     << format_number(draw_plans > 0 ? 100.0 * changed_total / draw_plans : 0.0, "%.3g") << " %); "
     << kept_total << " kept the demonstrated behaviour.\n";
  json planned = json::array();
  for (const auto& v : variants) planned.push_back({{"name", v.name}, {"sensitivities", v.s}});
  write_json(dir / "uncertainty.json", {{"format", "sensei-uncertainty-plans"},
                                        {"version", 1},
                                        {"from_active", o.from_active},
                                        {"quantile", o.quantile},
                                        {"iterations", iterations},
                                        {"seed", o.seed},
                                        {"variants", planned},
                                        {"tasks", rows},
                                        {"draws_changed", changed_total},
                                        {"draw_plans", draw_plans},
                                        {"software_version", kVersion}});
  engine::write_file_atomically((dir / "report.md").string(), md.str());
  write_html_report(dir.string(), "sensei experiment uncertainty");
  return {changed_total, draw_plans};
}

}  // namespace

int run_plans_across_draws(const ExperimentOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.from_active.empty()) {
    throw OptionError("experiment", "from_active",
                      "the uncertainty experiment plans the tasks of an active run: give its "
                      "folder (for example DIR/active of `sensei demo --out DIR`)");
  }
  const std::string scene_name = !o.scene.empty() ? o.scene : "cube6";
  const engine::Scene scene = engine::load_scene(as_option("experiment", "scene", [&] {
    return resolve_asset(scene_name, "scenes", ".json", "scene");
  }));
  const json active = read_active_run(o.from_active, scene);
  if (!active.contains("sensitivities_file") || !active["sensitivities_file"].is_string()) {
    throw engine::InputError((fs::path(o.from_active) / "active.json").string(),
                             "sensitivities_file", "the run learned no sensitivities");
  }
  const std::string s_file = active["sensitivities_file"];
  const std::vector<double> truth = truth_sensitivities(scene);
  const bool cube = scene.probe_kind() == engine::ProbeKind::kFiveDof;
  const double fill = cube ? 1000.0 : 200.0;  // the learner's upper bound (Sec. 5.1, 5.3)
  std::vector<PlannedValues> variants = {
      {"learned", method::planning_sensitivities(s_file, scene)},
      {"quantile " + format_number(o.quantile, "%.3g"),
       method::quantile_planning_sensitivities(s_file, scene, o.quantile)}};
  const auto draws = planned_draws(s_file, scene, o.planned_draws, fill);
  for (std::size_t d = 0; d < draws.size(); ++d)
    variants.push_back({"draw " + std::to_string(d), draws[d]});

  const fs::path dir(o.out);
  fs::create_directories(dir / "demos");
  const DemonstrationSet set = active_demonstrations(o.from_active, active, scene, o.tasks, dir);
  progress("uncertainty: " + std::to_string(set.tasks.size()) + " tasks x " +
           std::to_string(variants.size()) + " plans (learned, quantile, " +
           std::to_string(draws.size()) + " bootstrap draws)");
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  const planning::PlanningModel planning_model(cost);
  const double min_volume = 0.5 * scene.voxel_size * scene.voxel_size * scene.voxel_size;
  const std::size_t tasks = set.tasks.size(), per = variants.size();
  std::vector<int> rank(tasks * per, -1);
  std::vector<char> same(tasks * per, 0);
  // Each demonstration once, not once per plan of its task.
  std::vector<TruthEvaluation> demos(tasks);
  std::vector<int> demo_rank(tasks, 0);
  tbb::parallel_for(std::size_t{0}, tasks, [&](std::size_t k) {
    demos[k] = evaluate_under_truth(cost, set.poses[k], truth);
    demo_rank[k] = deformed_class_rank(scene, truth, demos[k], min_volume);
  });
  const unsigned iterations = o.iterations > 0 ? o.iterations : 600;
  tbb::parallel_for(std::size_t{0}, tasks * per, [&](std::size_t job) {
    const std::size_t k = job / per, v = job % per;
    planning::PlanSettings ps;
    ps.max_iterations = iterations;
    ps.time_limit = 1e6;  // iteration-capped: the plan depends on its inputs and seed only
    ps.seed = static_cast<std::uint32_t>(o.seed + k);
    const planning::PlanResult plan =
        planning::plan(planning_model, set.tasks[k], variants[v].s, ps);
    if (plan.status != planning::PlanStatus::kSolved) return;
    const TruthEvaluation e = evaluate_under_truth(cost, plan.path.poses, truth);
    rank[job] = deformed_class_rank(scene, truth, e, min_volume);
    same[job] = same_behaviour(scene, truth, demos[k], e, min_volume);
  });

  const auto [changed_total, draw_plans] =
      write_plans_across_draws(o, scene, truth, set,
                               DrawPlans{variants, draws.size(), iterations, std::move(rank),
                                         std::move(same), std::move(demo_rank)});
  progress("uncertainty: " + std::to_string(changed_total) + " of " + std::to_string(draw_plans) +
           " draw plans changed behaviour; " +
           format_number(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(),
               "%.4g") +
           " s; wrote " + (dir / "report.md").string());
  return kExitOk;
}

}  // namespace sensei::app::experiment
