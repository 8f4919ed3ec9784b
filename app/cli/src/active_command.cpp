#include <iostream>
#include <memory>
#include <sstream>

#include "cli.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "live_experts.hpp"
#include "person_flags.hpp"
#include "sensei/app/live/live_devices.hpp"
#include "sensei/app/pipeline/active_run.hpp"

namespace sensei::app::cli {
using nlohmann::json;
using pipeline::ActiveOptions;
using pipeline::run_active_learning;

namespace {

int run_active(const ActiveOptions& o) {
  const json d = run_active_learning(o);
  std::ostringstream s;
  s << "active learning on " << d["scene"].get<std::string>() << " ("
    << d["expert"].get<std::string>() << "): " << d["questions"].size()
    << " demonstrations, ranking "
    << (d["ranking"]["complete"].get<bool>() ? "complete" : "incomplete") << ":";
  for (const auto& level : d["ranking"]["levels"]) {
    s << " {";
    for (std::size_t k = 0; k < level.size(); ++k)
      s << (k ? " " : "") << level[k].get<std::string>();
    s << "}";
  }
  s << "\n";
  for (const auto& u : d["untestable"]) {
    s << "untestable (no task): " << u["a"].get<std::string>() << ", " << u["b"].get<std::string>()
      << ": " << u["reason"].get<std::string>() << "\n";
  }
  if (d["sensitivities"].is_object()) {
    s << "sensitivities:";
    for (const auto& [n, v] : d["sensitivities"].items()) s << " " << n << "=" << v.get<double>();
    s << "\n";
  }
  std::cout << s.str();
  return d["ranking"]["complete"].get<bool>() && d["learning_error"].is_null() ? kExitOk
                                                                               : kExitInvalidResult;
}

}  // namespace

namespace {

// The oracle's options: its RRT* budget, refinement, noise and margin.
void add_oracle_options(CLI::App* active, ActiveOptions& o) {
  active->add_option("--plan-time", o.plan_time, "Oracle: RRT* seconds per task at most")
      ->capture_default_str()
      ->check(positive_seconds());
  active
      ->add_option("--plan-iterations", o.plan_iterations,
                   "Oracle: RRT* iterations per plan at most (0: time only)")
      ->capture_default_str();
  active
      ->add_option("--plan-plateau", o.plan_plateau,
                   "Oracle: stop a plan once this many iterations improved its cost by < 1 % "
                   "(0: run to --plan-iterations)")
      ->capture_default_str();
  active
      ->add_option("--oracle-restarts", o.oracle_restarts,
                   "Oracle: independent plans per task; the cheapest is demonstrated")
      ->capture_default_str()
      ->check(positive_number());
  active
      ->add_option("--refine", o.refine,
                   "Oracle: local moves refining each plan after RRT* (0: off)")
      ->capture_default_str();
  active
      ->add_option("--oracle-noise", o.oracle_noise,
                   "Oracle: log-normal noise on the truth it plans under (imperfect expert)")
      ->capture_default_str()
      ->check(nonnegative_number());
  active
      ->add_option("--oracle-margin", o.oracle_margin,
                   "Oracle: plan as if the cylinder probe were this much thicker (m; < 0: one "
                   "voxel; 0: the true probe). Recordings always use the true probe")
      ->capture_default_str();
}

// When two demonstrations of a pair tie, and how often a pair is asked again.
void add_tie_options(CLI::App* active, ActiveOptions& o) {
  active
      ->add_option("--tie-tries", o.tie_tries,
                   "Tasks tried per pair while its demonstrations tie; all tied: undecided")
      ->capture_default_str();
  active
      ->add_option("--tie-relative", o.relative_tie,
                   "A tie when the two objects' features differ by at most this fraction")
      ->capture_default_str();
  active
      ->add_option("--tie-absolute", o.absolute_tie,
                   "A tie when both features are at most this (m^3)")
      ->capture_default_str();
}

// The interactive expert's window, input device and controls.
void add_interactive_options(CLI::App* active, ActiveOptions& o) {
  active->add_option("--input", o.input, "Interactive: " + live::live_device_names())
      ->capture_default_str();
  active->add_option("--input-config", o.input_config, "Interactive: input config file");
  active
      ->add_option("--controls", o.controls,
                   "Interactive: keys move the probe in its own frame (probe: advance along the "
                   "shaft, slide, pivot about the tip) or along the world's axes (world)")
      ->capture_default_str()
      ->check(CLI::IsMember({"probe", "world"}));
  active->add_flag("--accept-short", o.accept_short,
                   "Interactive: a take short of the target is an answer without confirming it");
  active->add_flag("--hide-names", o.hide_names,
                   "Interactive: the window labels objects by number (names may reveal classes)");
  active->add_option("--camera", o.camera, "Interactive: camera preset");
  active->add_option("--size", o.size, "Interactive: window size WxH")
      ->capture_default_str()
      ->check(frame_size());
}

}  // namespace

void add_active_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<ActiveOptions>();
  o->experts = &live_expert_factory();
  auto person = std::make_shared<PersonFlags>();
  CLI::App* active = parent.add_subcommand(
      "active",
      "Active learning: ask an expert for the demonstrations that rank the objects, "
      "then learn their sensitivities");
  active->add_option("SCENE", o->scene, "Scene file, or the name of a bundled scene")->required();
  active->add_option("--expert", o->expert, "Who answers: " + expert_choices(true))->required();
  active->add_option("--out", o->out, "Run folder to write (tasks, demos, graph, results)")
      ->required();
  active->add_flag("--conservative", o->conservative, "Ask every adjacent pair once");
  active
      ->add_option("--selector", o->selector,
                   "How the next pair is chosen: heuristic (Algorithm 1) or information "
                   "(the pair whose answer is least predictable)")
      ->capture_default_str()
      ->check(CLI::IsMember({"heuristic", "information"}));
  active
      ->add_option("--bootstrap", o->bootstrap,
                   "Bootstrap draws for the learned values' intervals (0: none, else at least 2)")
      ->capture_default_str();
  active->add_option("--seed", o->seed, "Seed of tie-breaks, tasks, plans and samples")
      ->capture_default_str()
      ->check(whole_number(0));
  active->add_option("--samples", o->samples, "Noisy samples per demonstration for learning")
      ->capture_default_str();
  active
      ->add_option("--features", o->features,
                   "Features for preferences and learning: " + feature_extractor_choices())
      ->capture_default_str();
  add_oracle_options(active, *o);
  active
      ->add_option("--plan-rounds", o->plan_rounds,
                   "Learning: plan every demonstrated task with the learned values and learn again "
                   "with the plans as alternatives, up to N times (0: off; sensei learn)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  active
      ->add_option("--rank-prior", o->rank_weight,
                   "Learning: weight of the prior that pulls objects of equal rank in the "
                   "answers' graph together on a log scale (0: off; sensei learn)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  active
      ->add_option_function<std::string>(
          "--target-rule",
          [o](const std::string& rule) {
            o->tasks.target_rule = *learning::target_rule_from_name(rule);
          },
          "Where task targets lie: auto (default), cavity or free (as for tasks generate)")
      ->check(CLI::IsMember({"auto", "cavity", "free"}));
  active
      ->add_option("--lean-ratio", o->tasks.lean_ratio,
                   "Tasks: the least sensitivity ratio a task must tell apart (0: no check; as "
                   "for tasks generate)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  add_tie_options(active, *o);
  active->add_flag("--fresh", o->fresh, "Do not reuse demonstrations found in the run folder");
  active->add_flag("--reuse-recordings", o->reuse_recordings,
                   "Reuse the run folder's recordings although its run.json says they were made "
                   "with other settings (the new run.json lists the differences)");
  add_interactive_options(active, *o);
  active
      ->add_option("--redo", o->redo,
                   "Ask question N again instead of reusing its answer (repeatable)")
      ->check(CLI::PositiveNumber);
  add_person_flags(active, o->person, *person);
  active->callback([o, person, &exit_code] {
    apply_person_flags(*person, o->person, o->person_seed);
    exit_code = run_active(*o);
  });
}

}  // namespace sensei::app::cli
