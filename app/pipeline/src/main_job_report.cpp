/// \file
/// \brief The main job's report and what it prints (see main_job_stages.hpp): report.md up to its
/// table of seconds, the answers' paragraph, the table of seconds and the two lines on stdout.

#include "sensei/app/pipeline/main_job_stages.hpp"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/planner.hpp"

#include "sensei/app/method/uncertainty.hpp"
#include "sensei/app/method/untestable.hpp"
#include "sensei/app/pipeline/uncertainty_report.hpp"

namespace sensei::app::pipeline {
using method::BehaviourRule;
using method::class_rank_label;
using method::class_ratios;
using method::LearnOptions;
using method::untestable_text;

// report.md up to its table of seconds per stage.
namespace {

// The report's "How sure are the values" section, when learning drew bootstrap intervals.
void report_uncertainty(std::ostringstream& r, const PipelineOutcome& c) {
  if (c.values.uncertainty.is_null()) return;
  json sensitivities = json::object();
  for (std::size_t i = 0; i < c.names.size(); ++i)
    if (c.values.learned[i]) sensitivities[c.names[i]] = *c.values.learned[i];
  r << uncertainty_markdown(c.values.uncertainty, sensitivities, c.names, "active/intervals.png");
}

// The title, whose line is the verdict, the settings, and every problem.
void report_verdict(std::ostringstream& r, const PipelineOutcome& c) {
  const PipelineOptions& o = c.o;
  const std::string person = o.expert == "person" ? method::person_device_name(person_of(o)) +
                                                        " following the oracle's plans; "
                                                  : std::string();
  r << "# sensei demo on " << c.scene.name << ": "
    << (c.ok ? std::string("ok")
             : "NOT ok: " + c.problems.front().get<std::string>() +
                   (c.problems.size() > 1
                        ? " (and " + std::to_string(c.problems.size() - 1) + " more below)"
                        : std::string()))
    << "\n\n"
    << "With the " << o.expert << " expert. Seed " << o.seed << "; " << person
    << "oracle: RRT* until " << o.plan_plateau << " iterations improve its cost by < 1 % (at most "
    << o.plan_iterations << " iterations, best of " << o.oracle_restarts
    << ") per demonstration; learning " << o.samples << " samples per demonstration, "
    << (o.features == "sim" ? "simulated" : "voxel") << " features (--features " << o.features
    << "), " << o.plan_rounds << " plan rounds (--plan-rounds), rank prior "
    << format_number(o.rank_weight, "%.4g") << " (--rank-prior); plans " << o.iterations
    << " RRT* iterations per task under the learned sensitivities, planned "
    << (c.margin > 0 ? "with the probe " + format_number(1000 * c.margin, "%.4g") +
                           " mm thicker (--plan-margin; evaluated with the true probe).\n\n"
                     : std::string("with the true probe.\n\n"))
    << "Result: **" << (c.ok ? "ok" : "NOT ok") << "**: "
    << (c.ok ? "the ranking is complete, every task has a plan, and the expert's answers, the "
               "order of the learned values and every plan's behaviour (strict rule) agree with "
               "the ground truth.\n\n"
             : "\n\n");
  for (const auto& p : c.problems) r << "- " << p.get<std::string>() << "\n";
  if (!c.ok) r << "\n";
}

// The learned ratios of the classes beside the truth's.
void report_class_ratios(std::ostringstream& r, const PipelineOutcome& c) {
  const auto ratios = class_ratios(c.scene, c.truth, c.values.learned);
  if (ratios.empty()) return;
  r << "Ratios of the classes (geometric means of their objects' values): the learned beside the "
       "ground truth's.\n\n| classes | ground truth | learned |\n|---|---|---|\n";
  for (const auto& x : ratios) {
    r << "| " << x.higher << " / " << x.lower << " | " << format_number(x.truth, "%.3g") << " | "
      << (x.learned ? format_number(*x.learned, "%.3g") : std::string("-")) << " |\n";
  }
  r << "\n";
}

// The "Sensitivities" section: ranking, values, ratios, answers, graph, intervals.
void report_sensitivities(std::ostringstream& r, const PipelineOutcome& c) {
  const json& active = c.active;
  const auto& learned = c.values.learned;
  r << "## Sensitivities\n\n"
    << c.runs.size() << " demonstrations; ranking " << (c.complete ? "complete" : "**incomplete**")
    << ", least sensitive first:";
  for (const auto& level : active["ranking"]["levels"]) {
    r << " {";
    for (std::size_t k = 0; k < level.size(); ++k)
      r << (k ? ", " : "") << level[k].get<std::string>();
    r << "}";
  }
  r << "." << untestable_text(active) << " Learned values order the objects like the ground truth: "
    << (active["ordered_like_truth"].is_boolean()
            ? (active["ordered_like_truth"].get<bool>() ? "yes" : "**no**")
            : "unknown")
    << " (sensitivities are identified up to scale, within the learner's bounds "
    << format_number(LearnOptions{}.lower, "%.4g") << " to " << format_number(c.values.fill, "%.4g")
    << ").\n\n"
    << "| object | class | ground truth S | learned S | planned with |\n"
    << "|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < c.names.size(); ++i) {
    r << "| " << c.names[i] << " | " << c.scene.objects[i].class_label << " | "
      << format_number(c.truth[i], "%.4g") << " | "
      << (learned[i] ? format_number(*learned[i], "%.4g") : std::string("not identified")) << " | "
      << format_number(c.values.s_plan[i], "%.4g") << " |\n";
  }
  for (const auto& note : c.values.notes) r << "\n- " << note.get<std::string>();
  r << "\n\n";
  report_class_ratios(r, c);
  r << answers_markdown(active, LearnOptions{}.answer_margin)
    << "The preference graph (arrows from the less to the more sensitive object):\n\n"
    << "![preference graph](active/preference.png)\n\n";
  report_uncertainty(r, c);
}

// The median and the largest plan / demonstration cost under the truth, "-" without plans.
std::string cost_ratio_summary(const std::vector<TaskRun>& runs) {
  std::vector<double> ratios;
  for (const auto& t : runs)
    if (t.solved) ratios.push_back(t.strict.cost_ratio);
  if (ratios.empty()) return "-";
  std::sort(ratios.begin(), ratios.end());
  const std::size_t m = ratios.size();
  const double median = m % 2 ? ratios[m / 2] : 0.5 * (ratios[m / 2 - 1] + ratios[m / 2]);
  return "median " + format_number(median, "%.3g") + ", worst " +
         format_number(ratios.back(), "%.3g");
}

// The "Demonstrations and plans" table.
void report_tasks(std::ostringstream& r, const PipelineOutcome& c) {
  const auto& labels = c.labels;
  const BehaviourRule& rule = c.rule;
  r << "## Demonstrations and plans\n\n"
    << "Costs are per class under the ground truth (S x m^3, the voxel deformation cost); plan / "
       "demonstration cost: "
    << cost_ratio_summary(c.runs) << ". **Strict rule** (the seed's Sec. 5.1: \"deforming the "
    << "same objects with similar amounts of deformation\", or a path superior to the "
    << "demonstration): the two paths split their displaced volume among the objects alike (the "
    << "total variation distance of the shares at most "
    << format_number(rule.share_distance, "%.3g") << "), the plan displaces within "
    << format_number(rule.volume_factor, "%.3g")
    << "x the demonstration's volume and costs at most " << format_number(rule.cost_factor, "%.3g")
    << "x the demonstration under the truth; or it costs less than the demonstration: "
    << c.strict_count << " of " << c.runs.size()
    << " tasks. Lenient rule: the plan deforms the class the demonstration deforms or a cheaper "
       "one (a class counts as deformed when its objects displace more than "
    << format_number(c.o.min_voxels, "%.4g") << " voxel volumes, "
    << format_number(c.min_volume, "%.4g") << " m^3): " << c.same_count << " of " << c.runs.size()
    << ".\n\n| task | pair |";
  for (const auto& l : labels) r << " demo " << l << " |";
  for (const auto& l : labels) r << " plan " << l << " |";
  r << " plan / demo | strict rule | deformed (demo / plan) | lenient rule | picture |\n|---|---|";
  for (std::size_t k = 0; k < 2 * labels.size(); ++k) r << "---|";
  r << "---|---|---|---|---|\n";
  for (const auto& t : c.runs) {
    r << "| " << t.id << " | " << t.a << " / " << t.b << " |";
    for (double x : t.demo_eval.class_cost) r << " " << format_number(x, "%.4g") << " |";
    for (std::size_t k = 0; k < labels.size(); ++k) {
      r << " "
        << (t.solved ? format_number(t.plan_eval.class_cost[k], "%.4g") : std::string("no plan"))
        << " |";
    }
    r << " " << (t.solved ? format_number(t.strict.cost_ratio, "%.3g") : std::string("-")) << " | "
      << (!t.solved     ? std::string("-")
          : t.strict.ok ? std::string("yes")
                        : "**no**: " + t.strict.problem)
      << " | " << class_rank_label(c.scene, c.truth, t.demo_rank) << " / "
      << (t.solved ? class_rank_label(c.scene, c.truth, t.plan_rank) : std::string("-")) << " | "
      << (t.same ? "yes" : "**no**") << " | "
      << (t.solved ? "[png](" + relative(t.picture_file, c.dir) + ")" : std::string("-")) << " |\n";
  }
  r << "\nDemonstrations: `active/demos/<task>.demo`; tasks: `active/tasks/<task>.json`; plans: "
       "`plans/<task>.csv` (sensei-path); the active-learning run: `active/active.json`.\n\n";
}

}  // namespace

void report_results(std::ostringstream& r, const PipelineOutcome& c) {
  report_verdict(r, c);
  report_sensitivities(r, c);
  report_tasks(r, c);
  r << "## Demonstration against plan\n\n"
    << "Each picture: the demonstration (left) and the plan (right), their costs per class "
       "below.\n\n";
  for (const auto& t : c.runs) {
    if (t.solved) r << "![" << t.id << "](" << relative(t.picture_file, c.dir) << ")\n\n";
    if (!t.video_file.empty()) {
      const std::string video = relative(t.video_file, c.dir);
      r << "Video, the demonstration replayed (left) and the plan simulated (right): [" << video
        << "](" << video << ")\n\n";
    }
  }
  r << "## Seconds per stage\n\n| stage | seconds |\n|---|---|\n";
}

std::string answers_markdown(const json& active, double margin) {
  const auto answers = active.find("answers");
  if (answers == active.end() || !answers->is_array() || answers->empty()) return "";
  int held = 0, against = 0;
  std::ostringstream table;
  table << "| answer | in the learned values | learned S_more / S_less | without the answers |\n"
        << "|---|---|---|---|\n";
  auto ratio = [](const json& x) {
    return x.is_number() ? format_number(x.get<double>(), "%.4g") : std::string("-");
  };
  for (const auto& a : *answers) {
    const std::string status = a.value("status", std::string());
    held += status == "held" ? 1 : 0;
    const bool data_against = a["data_agrees"].is_boolean() && !a["data_agrees"].get<bool>();
    against += status == "held" && data_against ? 1 : 0;
    table << "| " << a.value("label", std::string()) << " | "
          << (status == "held" ? (a.value("binding", false) ? "held, at its margin" : "held")
                               : "**" + status + "**")
          << " | " << ratio(a["ratio"]) << " | " << ratio(a["data_ratio"])
          << (data_against ? " (against the answer)" : "") << " |\n";
  }
  std::ostringstream r;
  r << "The expert's " << answers->size()
    << " answers are constraints of learning (an answered pair at least "
    << format_number(100 * margin, "%.3g")
    << " % apart, a tie within its tolerance; docs/design.md, \"Answers as constraints\"): " << held
    << " hold in the learned values, " << against
    << " of them only by the constraint (the demonstrations alone order the pair the other way). "
    << "Contradicted by the demonstrations and left out: ";
  const auto contradicted = active.find("contradicted_answers");
  if (contradicted == active.end() || !contradicted->is_array() || contradicted->empty()) {
    r << "none";
  } else {
    for (std::size_t k = 0; k < contradicted->size(); ++k)
      r << (k ? "; " : "") << "**" << (*contradicted)[k].get<std::string>() << "**";
  }
  r << ".\n\n" << table.str() << "\n";
  return r.str();
}

json seconds_table(std::ostringstream& r, const std::vector<std::pair<std::string, double>>& stages,
                   double total, double s_tasks, double s_expert) {
  json seconds = json::object();
  for (const auto& [stage, s] : stages) {
    seconds[stage] = s;
    r << "| " << stage << " | " << format_number(s, "%.1f") << " |\n";
  }
  seconds["total"] = total;
  r << "| total | " << format_number(total, "%.1f") << " |\n\n"
    << "active: task generation and the expert's demonstrations (" << format_number(s_tasks, "%.1f")
    << " s and " << format_number(s_expert, "%.1f")
    << " s); setup: voxel models and the preference graph. A re-run into the same folder reuses "
       "the demonstrations in active/demos/ of the same tasks (so its active stage takes "
       "seconds). Written by sensei "
    << kVersion << ".\n";
  return seconds;
}

void print_outcome(const PipelineOutcome& c, int solved, double total) {
  const engine::Scene& scene = c.scene;
  const std::vector<std::string>& names = c.names;
  const auto& learned = c.values.learned;
  const int n = static_cast<int>(c.runs.size()), same_count = c.same_count;
  const int strict_count = c.strict_count;
  const bool complete = c.complete;
  const fs::path& dir = c.dir;
  std::ostringstream s;
  s << "sensei demo on " << scene.name << ": " << n << " demonstrations, ranking "
    << (complete ? "complete" : "incomplete") << "; learned:";
  for (std::size_t i = 0; i < names.size(); ++i) {
    s << " " << names[i] << "="
      << (learned[i] ? format_number(*learned[i], "%.4g") : std::string("?"));
  }
  s << "\n"
    << solved << " of " << n << " tasks planned, " << strict_count << " of " << n
    << " with the demonstrated behaviour (strict rule; " << same_count
    << " with the same class or a cheaper one); " << (c.ok ? "ok" : "NOT ok") << "; "
    << format_number(total, "%.0f") << " s\nreport " << (dir / "report.md").string() << ", summary "
    << (dir / "summary.json").string() << "\n";
  std::cout << s.str();
}

}  // namespace sensei::app::pipeline
