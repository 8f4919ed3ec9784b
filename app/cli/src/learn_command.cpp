#include <filesystem>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/uncertainty.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/pipeline/uncertainty_report.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"
#include "sensei/engine/path.hpp"

namespace sensei::app::cli {
using method::learn_sensitivities;
using method::LearnOptions;
using nlohmann::json;

namespace {

// The sample paths around each demonstration and the demonstration optimizer.
void add_sampling_options(CLI::App* learn, LearnOptions& o) {
  learn->add_option("--waypoints", o.waypoints, "Waypoints per path")->capture_default_str();
  learn
      ->add_option("--noise", o.noise,
                   "Per-DOF noise stddev, comma separated: x,y,z,rx,ry (m, rad; planar: x,y,theta)")
      ->delimiter(',');
  learn->add_option("--rounds", o.rounds, "Demonstration optimizer rounds (0: off)")
      ->capture_default_str();
}

// The recovery's bounds, start and optimizer (seed Eq. 1).
void add_recovery_options(CLI::App* learn, LearnOptions& o) {
  learn->add_option("--lower", o.lower, "Lower bound of every sensitivity")->capture_default_str();
  learn->add_option("--upper", o.upper, "Upper bound of every sensitivity")->capture_default_str();
  learn->add_option("--start", o.start, "Initial sensitivity of every object")
      ->capture_default_str();
  learn->add_option("--l1", o.l1, "L1 weight (loglik form only)")->capture_default_str();
  learn->add_option("--algorithm", o.algorithm, "NLopt gradient algorithm")->capture_default_str();
}

// Plan rounds: the learned values' plans as alternatives of each demonstration.
void add_plan_round_options(CLI::App* learn, LearnOptions& o) {
  learn
      ->add_option(
          "--plan-rounds", o.plan_rounds,
          "Plan every demonstrated task with the learned values and learn again with the "
          "plans as alternatives the expert did not take, up to N times (0: the seed's Eq. 1 "
          "alone)")
      ->capture_default_str();
  learn->add_option("--plan-iterations", o.plan_iterations, "RRT* iterations per plan of a round")
      ->capture_default_str();
  learn
      ->add_option("--plan-tolerance", o.plan_tolerance,
                   "Stop the rounds once no plan is cheaper than its demonstration by more than "
                   "this fraction")
      ->capture_default_str();
  learn
      ->add_option("--alternative-weight", o.alternative_weight,
                   "Weight of the penalty on demonstrations dearer than an alternative")
      ->capture_default_str();
}

// Bootstrap intervals of the learned values.
void add_interval_options(CLI::App* learn, LearnOptions& o) {
  learn
      ->add_option("--bootstrap", o.bootstrap,
                   "Bootstrap draws for each value's interval (0: none, else at least 2)")
      ->capture_default_str();
  learn->add_option("--level", o.level, "Coverage of the intervals, in (0, 1)")
      ->capture_default_str();
}

// How the expert's answers constrain the values.
void add_answer_options(CLI::App* learn, LearnOptions& o) {
  learn
      ->add_option("--answer-margin", o.answer_margin,
                   "An answered pair holds as S_less * (1 + this) <= S_more")
      ->capture_default_str();
  learn
      ->add_option("--tie-tolerance", o.tie_tolerance,
                   "A tie answer holds as the two values within a factor 1 + this")
      ->capture_default_str();
  learn
      ->add_option("--rank-prior", o.rank_weight,
                   "Weight of the prior that pulls objects of equal rank in the answers' graph "
                   "together (0: off)")
      ->capture_default_str();
}

}  // namespace

void add_learn_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<LearnOptions>();
  // The best measured method is the command's default: 5 plan rounds on top of Eq. 1 and, with
  // --answers, the rank prior at weight 0.1
  // (docs/results.md, "Plan rounds, class ratios, the strict behaviour rule and the verdict");
  // --plan-rounds 0 --rank-prior 0 is the seed's Eq. 1 alone. The library's LearnOptions keep 0,
  // the seed's method, for the experiments that reproduce it.
  o->plan_rounds = 5;
  o->rank_weight = 0.1;
  CLI::App* learn = parent.add_subcommand(
      "learn", "Recover object sensitivities from demonstrations (seed Eq. 1 or PIIRL)");
  learn->add_option("DEMO", o->demos, "Demonstration files (sensei-demo), all of one scene")
      ->required();
  learn->add_option("--out", o->out, "Sensitivities file to write")->required();
  learn->add_option("--scene", o->scene, "Scene (default: the one the demonstrations name)");
  learn->add_option("--samples", o->samples, "Noisy samples per demonstration")
      ->capture_default_str();
  learn->add_option("--features", o->features, "Feature extractor: " + feature_extractor_choices())
      ->capture_default_str();
  learn->add_option("--form", o->form, "Objective: ratio (seed Eq. 1) or loglik (PIIRL)")
      ->capture_default_str();
  learn->add_option("--seed", o->seed, "Seed of the sample noise")
      ->capture_default_str()
      ->check(whole_number(0));
  learn->add_option("--threads", o->threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  add_sampling_options(learn, *o);
  add_recovery_options(learn, *o);
  add_plan_round_options(learn, *o);
  add_interval_options(learn, *o);
  auto answers = std::make_shared<std::string>();
  learn->add_option("--answers", *answers,
                    "The expert's answers as constraints of learning: an active run's active.json "
                    "(its pairs; default: none, the seed's recovery)");
  add_answer_options(learn, *o);
  learn->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  learn->callback([o, answers, &exit_code] {
    if (!answers->empty()) {
      std::error_code error;
      if (std::filesystem::equivalent(*answers, o->out, error)) {
        throw engine::InputError("--out", "", "\"" + o->out + "\" is also --answers; not replaced");
      }
      o->answers =
          method::answers_of_active_run(engine::JsonReader::parse_file(*answers), *answers);
    }
    const json document = learn_sensitivities(*o);
    engine::write_file_atomically(o->out, document.dump(2) + "\n");
    if (!o->quiet) std::cerr << "sensei learn: wrote " << o->out << "\n";
    std::cout << "sensitivities:";
    for (const auto& name : document["ranking"]) {
      std::cout << " " << name.get<std::string>() << "="
                << document["sensitivities"][name.get<std::string>()].get<double>();
    }
    if (!document["unidentifiable"].empty()) {
      std::cout << "; unidentifiable:";
      for (const auto& name : document["unidentifiable"])
        std::cout << " " << name.get<std::string>();
    }
    std::cout << "\n";
    if (document["class_ratios"].is_array() && !document["class_ratios"].empty()) {
      std::cout << "class ratios, learned (ground truth):";
      for (const auto& x : document["class_ratios"]) {
        std::cout << " " << x["higher"].get<std::string>() << "/" << x["lower"].get<std::string>()
                  << " "
                  << (x["learned"].is_number() ? format_number(x["learned"].get<double>(), "%.3g")
                                               : std::string("-"))
                  << " (" << format_number(x["truth"].get<double>(), "%.3g") << ")";
      }
      std::cout << "\n";
    }
    if (!document["contradicted_answers"].empty()) {
      std::cout << "answers the demonstrations contradict (left out):";
      for (const auto& label : document["contradicted_answers"])
        std::cout << " \"" << label.get<std::string>() << "\"";
      std::cout << "\n";
    }
    if (document.contains("uncertainty")) {
      std::cout << pipeline::uncertainty_text(document["uncertainty"], document["sensitivities"],
                                              document["ranking"]);
    }
    exit_code = kExitOk;
  });
}

}  // namespace sensei::app::cli
