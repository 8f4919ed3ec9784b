#include <memory>

#include "cli.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "live_experts.hpp"
#include "person_flags.hpp"
#include "sensei/app/pipeline/main_job.hpp"

namespace sensei::app::cli {
using pipeline::PipelineOptions;
using pipeline::run_pipeline;

namespace {

// The oracle's RRT* budget per demonstration.
void add_oracle_options(CLI::App* c, PipelineOptions& o) {
  c->add_option("--plan-iterations", o.plan_iterations,
                "Oracle: RRT* iterations per demonstration at most")
      ->capture_default_str()
      ->check(whole_number(1));
  c->add_option("--plan-plateau", o.plan_plateau,
                "Oracle: stop a plan once this many iterations improved it by < 1 % (0: off)")
      ->capture_default_str()
      ->check(whole_number(0));
  c->add_option("--oracle-restarts", o.oracle_restarts,
                "Oracle: independent plans per task; the cheapest is demonstrated")
      ->capture_default_str()
      ->check(whole_number(1));
  c->add_option("--plan-time", o.plan_time, "Oracle: RRT* seconds per demonstration at most")
      ->capture_default_str()
      ->check(positive_seconds());
}

// The plans of stage [2/4]: their RRT* budget, margin, refinement and threads.
void add_plan_options(CLI::App* c, PipelineOptions& o) {
  c->add_option("--iterations", o.iterations, "Plans: RRT* iterations per task")
      ->capture_default_str()
      ->check(whole_number(1));
  c->add_option("--time", o.time, "Plans: RRT* seconds per task at most (a safety net)")
      ->capture_default_str()
      ->check(positive_seconds());
  c->add_option("--plan-margin", o.plan_margin,
                "Plans: probe margin in m (< 0: one voxel; 0: the true probe)")
      ->capture_default_str()
      ->check(finite_metres());
  c->add_option("--refine", o.refine,
                "Plans and the oracle: local moves refining each path after RRT* (0: off)")
      ->capture_default_str()
      ->check(whole_number(0));
  c->add_option("--threads", o.threads, "Plans at once (0: one per core); the same plans on any")
      ->capture_default_str()
      ->check(whole_number(0));
}

// Stage [3/4]: the lenient and strict behaviour rules, the pictures and the videos.
void add_comparison_options(CLI::App* c, PipelineOptions& o) {
  c->add_option("--min-voxels", o.min_voxels,
                "A class counts as deformed above this many voxel volumes")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  c->add_option("--behaviour-share-distance", o.behaviour_share_distance,
                "Strict behaviour rule: the paths' shares of their displaced volume per object at "
                "most this total variation distance apart, in [0, 1)")
      ->capture_default_str();
  c->add_option("--behaviour-volume-factor", o.behaviour_volume_factor,
                "Strict behaviour rule: the plan's total displaced volume within this factor of "
                "the demonstration's")
      ->capture_default_str();
  c->add_option("--behaviour-cost-factor", o.behaviour_cost_factor,
                "Strict behaviour rule: the plan's true cost at most this times the "
                "demonstration's")
      ->capture_default_str();
  c->add_option("--size", o.size, "Size WxH of each half of the comparison pictures")
      ->capture_default_str()
      ->check(frame_size());
  c->add_option("--videos", o.videos,
                "Side-by-side videos of the first N planned tasks (about 7 s each on cube6)")
      ->capture_default_str()
      ->check(whole_number(0));
}

}  // namespace

void add_demo_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<PipelineOptions>();
  o->experts = &live_expert_factory();
  auto person = std::make_shared<PersonFlags>();
  CLI::App* c = parent.add_subcommand(
      "demo",
      "The main job with the oracle or the person model (cube6 unless SCENE is given): active "
      "learning, recovery, a plan per demonstrated task, comparison and report (DIR/report.md, "
      "DIR/summary.json)");
  c->add_option("SCENE", o->scene, "Scene file, or the name of a bundled scene")
      ->capture_default_str();
  c->add_option("--out", o->out, "Run folder (a re-run reuses its demonstrations)")
      ->capture_default_str();
  c->add_option("--seed", o->seed, "Random seed of the whole run")
      ->capture_default_str()
      ->check(whole_number(0));
  c->add_option("--expert", o->expert, "Who demonstrates: " + expert_choices(false))
      ->capture_default_str()
      ->check(CLI::IsMember(expert_names(false)));
  add_oracle_options(c, *o);
  c->add_option("--samples", o->samples, "Learning: noisy samples per demonstration")
      ->capture_default_str()
      ->check(whole_number(1));
  c->add_option("--features", o->features,
                "Features of the preferences and of learning: " + feature_extractor_choices())
      ->capture_default_str();
  add_plan_options(c, *o);
  c->add_option("--plan-rounds", o->plan_rounds,
                "Learning: plan every demonstrated task with the learned values and learn again "
                "with the plans as alternatives, up to N times (0: the seed's Eq. 1 alone; "
                "sensei learn)")
      ->capture_default_str()
      ->check(whole_number(0));
  c->add_option("--rank-prior", o->rank_weight,
                "Learning: weight of the prior that pulls objects of equal rank in the answers' "
                "graph together on a log scale (0: off; with --plan-rounds 0, the seed's Eq. 1 "
                "alone; sensei learn)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  add_comparison_options(c, *o);
  c->add_option("--target-rule", o->target_rule,
                "Where task targets lie: auto (default), cavity or free (as for tasks generate)")
      ->check(CLI::IsMember({"auto", "cavity", "free"}));
  c->add_option("--lean-ratio", o->lean_ratio,
                "Tasks: the least sensitivity ratio a task must tell apart (0: no check; as for "
                "tasks generate)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  c->add_option("--selector", o->selector,
                "Active learning: heuristic (Algorithm 1) or information (expected information)")
      ->capture_default_str()
      ->check(CLI::IsMember({"heuristic", "information"}));
  c->add_option("--bootstrap", o->bootstrap,
                "Bootstrap draws for the learned values' intervals (0: none, else at least 2)")
      ->capture_default_str();
  c->add_flag("--fresh", o->fresh, "Record every demonstration again (reuse none of DIR/active's)");
  c->add_flag("--reuse-recordings", o->reuse_recordings,
              "Reuse DIR/active's recordings although its run.json says they were made with "
              "other settings (the new run.json lists the differences)");
  add_person_flags(c, o->person, *person);
  c->callback([o, person, &exit_code] {
    apply_person_flags(*person, o->person, o->person_seed);
    exit_code = run_pipeline(*o);
  });
}

}  // namespace sensei::app::cli
