#include "experiment_internal.hpp"

#include <stdexcept>

#include "sensei/app/experiment/experiment_record.hpp"
#include "sensei/app/experiment/experiment_registry.hpp"

namespace sensei::app::experiment {

namespace {

// The sensitivities the plans use, and where they came from.
struct PlanningSensitivities {
  std::vector<double> values;  // per scene object
  std::string source;
  json notes = json::array();
};

// From --sensitivities, or from the active run's sensitivities.json (read before the slow work,
// so a bad file fails at once); empty values when they are to be learned.
PlanningSensitivities read_sensitivities_given(const ExperimentOptions& o,
                                               const engine::Scene& scene,
                                               const std::vector<double>& truth, double upper) {
  PlanningSensitivities s;
  if (o.sensitivities.empty() && (o.from_active.empty() || o.plan_rounds > 0)) return s;
  const std::string file = !o.sensitivities.empty()
                               ? o.sensitivities
                               : (fs::path(o.from_active) / "sensitivities.json").string();
  s.source = !o.sensitivities.empty()
                 ? "--sensitivities " + file
                 : "--from-active " + o.from_active + " (its sensitivities.json)";
  if (file == "truth") {
    s.values = truth;
  } else {
    s.values =
        planning_values(engine::sensitivities_for_scene(engine::read_sensitivities(file), scene),
                        scene, upper, s.notes);
  }
  return s;
}

// The active run's answers on the pairs of the demonstrations used (--tasks may select some).
std::vector<NamedAnswer> active_answers(const ExperimentOptions& o, const json& active_doc,
                                        const DemonstrationSet& set, const engine::Scene& scene) {
  std::vector<NamedAnswer> answers;
  const std::string file = (fs::path(o.from_active) / "active.json").string();
  for (const auto& a : answers_of_active_run(active_doc, file)) {
    const bool used = std::any_of(set.tasks.begin(), set.tasks.end(), [&](const auto& t) {
      return (t.pair.first == a.less && t.pair.second == a.more) ||
             (t.pair.first == a.more && t.pair.second == a.less);
    });
    if (used && scene.object_index(a.less) >= 0) answers.push_back(a);
  }
  return answers;
}

// Learns them from the demonstrations (writing DIR/sensitivities.json) with the seed's bounds;
// the answers (an active run's; none for the bundled scripted demonstrations) are constraints.
struct LearningInputs {
  const std::vector<std::string>& demo_files;
  bool from_active;  // the demonstrations are an active run's
  const std::vector<NamedAnswer>& answers;
  double lower, upper, start;  // the seed's bounds and starting value of S
};
void learn_planning_sensitivities(const ExperimentOptions& o, const engine::Scene& scene,
                                  const LearningInputs& in, const fs::path& dir,
                                  PlanningSensitivities& s) {
  const std::vector<std::string>& demo_files = in.demo_files;
  const bool from_active = in.from_active;
  const std::vector<NamedAnswer>& answers = in.answers;
  const double lower = in.lower, upper = in.upper, start = in.start;
  progress("learning sensitivities from the " + std::to_string(demo_files.size()) +
           " demonstrations (voxel features, " + std::to_string(o.samples) + " samples each)");
  LearnOptions lo;
  lo.demos = demo_files;
  lo.samples = o.samples;
  lo.seed = o.seed;
  lo.lower = lower;
  lo.upper = upper;
  lo.start = start;
  lo.plan_rounds = o.plan_rounds;
  lo.answers = answers;
  const json learned = learn_sensitivities(lo);
  for (const auto& label : learned["contradicted_answers"]) {
    s.notes.push_back("the demonstrations contradict the active run's answer \"" +
                      label.get<std::string>() + "\": left out of learning's constraints");
  }
  write_json(dir / "sensitivities.json", learned);
  std::vector<std::optional<double>> values;
  for (const auto& obj : scene.objects) {
    values.push_back(learned["sensitivities"].contains(obj.name)
                         ? std::optional<double>(learned["sensitivities"][obj.name].get<double>())
                         : std::nullopt);
  }
  s.values = planning_values(values, scene, upper, s.notes);
  s.source = std::string("learned from the ") +
             (from_active ? "active run's" : "bundled scripted") + " demonstrations" +
             (o.plan_rounds > 0 ? " with --plan-rounds " + std::to_string(o.plan_rounds) : "") +
             ", sensitivities.json";
}

// The planning variants: two budgets (table1), recovered and uniform (generalize), uniform and
// recovered (planar).
std::vector<PlanVariant> plan_variants(const ExperimentOptions& o, const engine::Scene& scene,
                                       const std::vector<double>& s_hat) {
  std::vector<PlanVariant> variants;
  const std::vector<double> uniform(scene.objects.size(), 1.0);
  if (o.name == "table1") {
    for (int b = 1; b <= 2; ++b) {
      std::string label = format_number(b * o.time) + " s/plan";
      if (o.iterations > 0) label += ", <= " + std::to_string(b * o.iterations) + " iterations";
      variants.push_back(
          {"budget" + std::to_string(b), label, b * o.time, b * o.iterations, s_hat});
    }
  } else if (o.name == "generalize") {
    variants.push_back({"recovered", "recovered", o.time, o.iterations, s_hat});
    variants.push_back({"uniform", "uniform (every S = 1)", o.time, o.iterations, uniform});
  } else {
    variants.push_back({"uniform", "uniform", o.time, o.iterations, uniform});
    variants.push_back({"recovered", "recovered", o.time, o.iterations, s_hat});
  }
  return variants;
}

// Plans variant v of task k in `trial`, writes the plan (and trial 0's pictures and videos), and
// appends its row and timing.
void run_one_plan(const PlanningRun& c, std::size_t v, std::size_t k, int trial, json& rows,
                  json& timing) {
  const ExperimentOptions& o = c.o;
  const engine::Scene& scene = c.scene;
  const std::vector<double>& truth = c.truth;
  const std::vector<engine::DemonstrationTask>& tasks = c.set.tasks;
  const std::vector<std::vector<engine::Pose>>& demo_poses = c.set.poses;
  const std::vector<Demonstration>& demos = c.set.demos;
  const engine::DeformationCost& cost = c.cost;
  const std::vector<TruthEvaluation>& demo_evals = c.demo_evals;
  const std::vector<PlanVariant>& variants = c.variants;
  const fs::path& dir = c.dir;
  planning::PlanSettings ps;
  ps.time_limit = variants[v].time;
  ps.max_iterations = variants[v].iterations;
  ps.refine_iterations = o.refine;
  ps.seed = trial_seed(o.seed, static_cast<int>(v), static_cast<int>(k), trial);
  const planning::PlanResult r =
      planning::plan(c.planning_model, tasks[k], variants[v].sensitivities, ps);
  const bool solved = r.status == planning::PlanStatus::kSolved;
  json row = {{"variant", variants[v].id},
              {"task", tasks[k].name},
              {"trial", trial},
              {"seed", ps.seed},
              {"status", solved ? "solved" : planning::to_string(r.status)}};
  std::string line = "trial " + std::to_string(trial) + " " + variants[v].id + " " + tasks[k].name +
                     ": " + planning::to_string(r.status);
  if (solved) {
    const TruthEvaluation e = evaluate_under_truth(cost, r.path.poses, truth);
    row["evaluation"] = evaluation_json(scene, e);
    row["volumes_flat"] = row["evaluation"]["volumes_m3"];
    row["class_cost_flat"] = row["evaluation"]["class_cost"];
    const std::string plan_file =
        "plans/" + variants[v].id + "-" + tasks[k].name + "-" + std::to_string(trial) + ".csv";
    row["plan"] = plan_file;
    engine::write_file_atomically((dir / plan_file).string(), engine::format_path(r.path));
    line += ", true cost " + format_number(e.total) + " (demonstration " +
            format_number(demo_evals[k].total) + ")";
    if (trial == 0 && o.pictures) {
      fs::create_directories(dir / "compare");
      write_png((dir / "compare" / (variants[v].id + "-" + tasks[k].name + ".png")).string(),
                comparison_picture({cost, tasks[k]}, {demo_poses[k], demo_evals[k]},
                                   {r.path.poses, e}, {"", cv::Size(400, 300)}));
    }
    if (trial == 0 && o.videos) {
      fs::create_directories(dir / "compare");
      progress("rendering the side-by-side video of " + tasks[k].name);
      write_comparison_video(
          (dir / "compare" / (variants[v].id + "-" + tasks[k].name + ".mp4")).string(),
          {cost, tasks[k]}, demos[k], r.path.poses, truth, {"", cv::Size(400, 300)});
    }
  }
  json entry = plan_timing(r);
  entry["variant"] = variants[v].id;
  entry["task"] = tasks[k].name;
  entry["trial"] = trial;
  timing.push_back(entry);
  rows.push_back(row);
  progress(with_plan_time(line, r));
}

// The header of experiment.json (docs/formats.md, "Experiment directory") before its variants,
// demonstrations and the plans' probe margin.
json experiment_header(const ExperimentOptions& o, const engine::Scene& scene,
                       const std::vector<double>& truth, const std::vector<std::string>& task_names,
                       const PlanningSensitivities& s, const json& active_doc) {
  const Shard shard = parse_shard(o.shard);
  json header;
  header["format"] = "sensei-experiment";
  header["version"] = kFormatVersion;
  header["experiment"] = o.name;
  header["scene"] = scene.name;
  header["settings"] = {{"trials", o.trials}, {"time_s", o.time},    {"iterations", o.iterations},
                        {"seed", o.seed},     {"tasks", task_names}, {"samples", o.samples}};
  header["settings"]["plan_rounds"] = o.plan_rounds;
  header["settings"]["refine"] = o.refine;
  header["shard"] = {{"index", shard.index}, {"count", shard.count}};
  header["sensitivities_source"] = s.source;
  header["demonstrations_source"] =
      active_doc.is_null() ? std::string("the bundled scripted demonstrations")
                           : "the " + active_doc.value("expert", std::string("?")) +
                                 " expert's demonstrations of the active run " + o.from_active;
  header["sensitivities"] = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    header["sensitivities"][scene.objects[i].name] = s.values[i];
  header["notes"] = s.notes;
  add_scene_objects(header, scene, truth);
  header["software_version"] = kVersion;
  return header;
}

// Adds each demonstration (task, file, evaluation under the truth) to the header; returns the
// evaluations in task order.
std::vector<TruthEvaluation> add_demonstrations(json& header, const engine::Scene& scene,
                                                const engine::DeformationCost& cost,
                                                const DemonstrationSet& set,
                                                const std::vector<double>& truth) {
  const std::vector<engine::DemonstrationTask>& tasks = set.tasks;
  header["demonstrations"] = json::array();
  std::vector<TruthEvaluation> demo_evals;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const TruthEvaluation e = evaluate_under_truth(cost, set.poses[k], truth);
    demo_evals.push_back(e);
    json sim = json::object();
    for (const auto& [name, v] : set.demos[k].sim_features) sim[name] = v;
    header["demonstrations"].push_back({{"task", tasks[k].name},
                                        {"pair", {tasks[k].pair.first, tasks[k].pair.second}},
                                        {"file", "demos/" + tasks[k].name + ".demo"},
                                        {"steps", set.demos[k].steps.size()},
                                        {"reached", set.demos[k].reached},
                                        {"evaluation", evaluation_json(scene, e)},
                                        {"sim_volumes_m3", sim}});
  }
  return demo_evals;
}

}  // namespace

int run_experiment(const ExperimentOptions& o) {
  const ExperimentEntry* entry = find_experiment(o.name);
  if (!entry) {
    throw std::invalid_argument("unknown experiment '" + o.name +
                                "' (known: " + experiment_name_list() + ")");
  }
  // The run record: written before the work, completed (removing the earlier run's outputs
  // this one did not write) only when the experiment ran to its end.
  pipeline::RunRecord record(experiment_run_start(o));
  const int code = entry->run(o);
  record.finish({}, progress);
  return code;
}

int run_planning_experiment(const ExperimentOptions& o) {
  const Shard shard = parse_shard(o.shard);
  // cube6 (planar: planar5) unless --scene names another.
  const std::string scene_name =
      !o.scene.empty() ? o.scene : (o.name == "planar" ? "planar5" : "cube6");
  const auto t_start = std::chrono::steady_clock::now();

  const engine::Scene scene = engine::load_scene(as_option("experiment", "scene", [&] {
    return resolve_asset(scene_name, "scenes", ".json", "scene");
  }));
  // The seed's learning bounds: [0.1, 1000] from 500 for the 5DoF probe (Sec. 5.1), [1, 200]
  // from 100 for the planar one (Sec. 5.3).
  const bool cube = scene.probe_kind() == engine::ProbeKind::kFiveDof;
  const double lower = cube ? 0.1 : 1.0, upper = cube ? 1000.0 : 200.0,
               start = cube ? 500.0 : 100.0;
  const std::vector<double> truth = truth_sensitivities(scene);
  // An active run's tasks and demonstrations (checked before the slow work).
  json active_doc;
  if (!o.from_active.empty()) active_doc = read_active_run(o.from_active, scene);
  std::vector<std::string> task_names = o.tasks;
  if (active_doc.is_null() && task_names.empty()) task_names = bundled_tasks(scene.name);
  if (active_doc.is_null() && task_names.empty())
    throw OptionError(
        "experiment", "tasks",
        "no bundled tasks for scene " + scene.name + ": give --tasks or --from-active");
  PlanningSensitivities s = read_sensitivities_given(o, scene, truth, upper);
  const fs::path dir(o.out);
  fs::create_directories(dir / "demos");
  fs::create_directories(dir / "plans");

  // Demonstrations: those of the active run, or the bundled scripted ones.
  DemonstrationSet set;
  if (!active_doc.is_null()) {
    set = active_demonstrations(o.from_active, active_doc, scene, o.tasks, dir);
    task_names.clear();
    for (const auto& t : set.tasks) task_names.push_back(t.name);
    progress("using the " + std::to_string(set.tasks.size()) +
             " demonstrations of the active run " + o.from_active);
  } else {
    set = scripted_demonstrations(task_names, scene, dir);
  }
  const std::vector<engine::DemonstrationTask>& tasks = set.tasks;
  if (s.values.empty()) {
    const std::vector<NamedAnswer> answers = active_doc.is_null()
                                                 ? std::vector<NamedAnswer>{}
                                                 : active_answers(o, active_doc, set, scene);
    learn_planning_sensitivities(
        o, scene, LearningInputs{set.files, !active_doc.is_null(), answers, lower, upper, start},
        dir, s);
  }
  const std::vector<double>& s_hat = s.values;

  progress("building the voxel model of " + scene.name);
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  // Plans keep the oracle's margin (a thicker cylinder probe; planar probes have none) and are
  // evaluated with the true probe, as the demonstrations are.
  const MarginPlanningModel margin_model(cost, o.plan_margin, "experiment", "plan_margin");

  json header = experiment_header(o, scene, truth, task_names, s, active_doc);
  header["settings"]["plan_margin_m"] = margin_model.margin();

  const std::vector<PlanVariant> variants = plan_variants(o, scene, s_hat);
  header["variants"] = json::array();
  for (const auto& v : variants) {
    header["variants"].push_back(
        {{"id", v.id}, {"label", v.label}, {"time_s", v.time}, {"iterations", v.iterations}});
  }
  const std::vector<TruthEvaluation> demo_evals =
      add_demonstrations(header, scene, cost, set, truth);

  const PlanningRun context{o,          scene,    truth, set, cost, margin_model.planning(),
                            demo_evals, variants, dir};
  if (o.name == "generalize") return run_generalize(context, shard, header, t_start);

  // Trials.
  json rows = json::array(), timing = json::array();
  int done = 0;
  const int mine = (o.trials - shard.index + shard.count - 1) / shard.count;
  for (int trial = shard.index; trial < o.trials; trial += shard.count) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      for (std::size_t k = 0; k < tasks.size(); ++k)
        run_one_plan(context, v, k, trial, rows, timing);
    }
    ++done;
    progress("trial " + std::to_string(done) + " of " + std::to_string(mine) +
             " in this shard done");
  }
  return finish_run(dir, header, rows, timing, t_start);
}

}  // namespace sensei::app::experiment
