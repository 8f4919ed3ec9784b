#pragma once
/// \file
/// \brief The learning run behind `sensei learn`: recover object sensitivities from recorded
/// demonstrations (seed Sec. 4.1, 4.3, 5.1) as the document of a sensitivities file
/// (`docs/formats.md`, "Sensitivities"). Bad options raise OptionError naming the option.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sensei/app/method/answers.hpp"

namespace sensei::app::method {

/// \brief Everything `sensei learn` takes.
struct LearnOptions {
  std::vector<std::string> demos;  ///< sensei-demo files, all of one scene
  std::string scene;               ///< override of the scene the demonstrations name
  std::string out;                 ///< the sensitivities file to write
  int samples = 100;
  int waypoints = 30;
  std::vector<double> noise;  ///< per-DOF stddev (m, rad); empty: the sampler's defaults
  std::string features = "voxel";
  std::string form = "ratio";
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores
  int rounds = 1;   ///< demonstration optimizer rounds
  double lower = 0.1, upper = 1000, start = 500, l1 = 0.0;
  std::string algorithm = "LD_MMA";
  /// Plan rounds (beyond the seed; 0: off): after recovery, plan every demonstration's task with
  /// RRT* under the recovered values, add each plan to its demonstration as an alternative the
  /// expert did not take (learning/recovery.hpp), and recover again; stop early once no plan is
  /// cheaper than its demonstration by more than `plan_tolerance` under the values it was planned
  /// with.
  int plan_rounds = 0;
  unsigned plan_iterations = 1000;  ///< RRT* iterations per plan of a round (>= 1)
  double plan_tolerance = 0.05;     ///< in [0, 1)
  double alternative_weight = 1.0;  ///< the alternatives' penalty weight (>= 0)
  /// Bootstrap draws for the values' intervals (learning/bootstrap.hpp; 0: none, else >= 2): the
  /// document then has an `uncertainty` block.
  int bootstrap = 200;
  double level = 0.9;  ///< the intervals' coverage, in (0, 1)
  bool quiet = false;  ///< no progress lines
  /// The expert's answers (active learning's questions; `sensei learn --answers`): constraints of
  /// the recovery, held exactly in the values (learning/recovery.hpp, "Answers"). Empty: the
  /// seed's recovery, unchanged. Objects must be the scene's (OptionError "answers").
  std::vector<NamedAnswer> answers;
  /// Weight of the rank prior (learning/recovery.hpp; >= 0, 0: off; with answers only): objects
  /// of equal rank in the answers' graph pulled together on a log scale.
  double rank_weight = 0.0;
  double answer_margin = 0.1;   ///< S_less * (1 + margin) <= S_more; > 0
  double tie_tolerance = 0.01;  ///< a tie: the two within a factor 1 + tolerance; > 0
};

/// Runs the whole learning run and returns the document `sensei learn` writes (without
/// writing it). Progress lines go to stderr unless `options.quiet`. Throws InputError for bad
/// demonstrations or option values.
nlohmann::json learn_sensitivities(const LearnOptions& options);

}  // namespace sensei::app::method
