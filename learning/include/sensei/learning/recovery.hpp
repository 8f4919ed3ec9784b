#pragma once
/// \file
/// \brief Sensitivity recovery from demonstrations and their samples (seed Sec. 4.3, Eq. 1; PIIRL,
/// Kalakrishnan et al., ICRA 2013), solved with NLopt using analytic gradients.
///
/// Features are first divided by the largest feature value of all demonstrations and samples
/// (seed Sec. 5.1), so recovery does not depend on their units. A demonstration whose features are
/// all zero carries no information and is dropped with a note (seed Sec. 4.3), as is one whose
/// samples are all free of deformation or that has no samples. An object with no feature in any
/// remaining demonstration or sample is unidentifiable (seed Sec. 4.2): it is left out of the
/// optimisation and gets no value.
///
/// Forms (S: sensitivities of the identifiable objects, V_k demonstration k, V_kl its sample l):
/// - ratio (the seed's Eq. 1): minimise sum_k S.V_k / sum_l S.V_kl.
/// - loglik (PIIRL proper): minimise sum_k -log P_k + l1 * sum_i S_i, where
///   P_k = exp(-S.V_k) / (exp(-S.V_k) + sum_l exp(-S.V_kl)) (the demonstration is one of the
///   alternatives, so P_k <= 1 and the objective is bounded below).
/// Both over the box [lower, upper]^n from S = start.
///
/// Alternatives (FeatureSet::alternatives; beyond the seed). The samples of Eq. 1 are small
/// perturbations of each demonstration, so they never show the far-off trade an optimal plan can
/// make (lean much deeper into one object to spare a little of another), and nothing bounds a
/// ratio such as S_H / S_M from above. An alternative a of demonstration k adds the soft
/// constraint "the demonstration is no dearer than a": the penalty
///   alternative_weight * max(0, S.V_k / S.V_ka - 1)^2
/// to either form. It is scale-free, as Eq. 1 is. An alternative that deforms no object more than
/// the demonstration and some less (it strictly dominates the demonstration, so no S can prefer
/// the demonstration) or deforms nothing is left out with a note.
///
/// Rank prior (RecoverySettings::rank_weight; beyond the seed, off by default, only with answers).
/// The answers relate only the pairs the expert was asked about: two chains of answers that meet
/// only at their ends (A1 < B1 < C1 and A2 < B2 < C2, with C1 > A2 and C2 > A1) leave B1 and C2
/// unrelated, and Eq. 1, the alternatives and the answers are all scale-free, so each chain's level
/// can float against the other's. The seed ranks objects by their depth in the answers' graph
/// (Sec. 4.2: the longest chain of answers ending at an object; answer_ranks()); the prior pulls
/// objects of equal rank together on a log scale, adding
///   rank_weight * (1/n) * sum_r sum_{i of rank r} (ln S_i - mean_{j of rank r} ln S_j)^2
/// over the n identifiable objects (a rank held by one object adds nothing). It is scale-free
/// and never moves a value against an answer (the answers stay exact constraints); with it, the
/// constrained solve runs even when the data-only values already meet every answer, and
/// `data_only` stays the values without answers and prior.
///
/// Answers (recover()'s `answers`; beyond the seed). Each answer of the expert is a constraint of
/// the recovery, not a penalty: "a is less sensitive than b" holds as
/// S_a * (1 + answer_margin) <= S_b, a tie as S_a / (1 + tie_tolerance) <= S_b <= S_a *
/// (1 + tie_tolerance), exactly in the values returned (after the bounds; see
/// learning/answer_constraints.hpp). The recovery first runs without answers (the values it gives
/// are `data_only`); when they already meet every answer they are the result, otherwise NLopt
/// solves again with the answers as linear inequality constraints (from the repaired data-only
/// values and from the repaired start, the lower objective wins) and the result is repaired onto
/// the constraints exactly. Answers that cannot all hold (a cycle of answers, or a chain longer
/// than the bounds allow at the margin) are not chosen among silently: they are taken in the
/// order the data-only values support them (most first) and an answer that cannot join those
/// kept is "contradicted" by the demonstrations, left out and named in `contradicted` and a
/// note. An answer naming an object without a value is left out with a note.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sensei/learning/answer_constraints.hpp"
#include "sensei/learning/demonstration_samples.hpp"

namespace sensei::learning {

enum class RecoveryForm { kRatio, kLogLikelihood };

/// "ratio" / "loglik".
std::string form_name(RecoveryForm form);

/// \brief Settings of recover().
struct RecoverySettings {
  RecoveryForm form = RecoveryForm::kRatio;
  double lower = 0.1;   ///< lower bound of every S (> 0)
  double upper = 1000;  ///< upper bound (> lower)
  double start = 500;   ///< initial S of every object (clamped into the bounds)
  double l1 = 0.0;      ///< loglik only: L1 weight on S (PIIRL's regulariser), >= 0
  /// Weight of the alternatives' penalty, >= 0 (see above). At 1, a demonstration 10 % dearer
  /// than an alternative costs 0.01, about one demonstration's term of the ratio form with 100
  /// samples.
  double alternative_weight = 1.0;
  /// Weight of the rank prior, >= 0 (see above; 0: off). At 0.1, a class whose two objects
  /// differ by a factor 10 costs 0.1 * 2 * 1.15^2 / n (0.033 for n = 8), about the whole ratio
  /// objective of eight demonstrations with 100 samples each.
  double rank_weight = 0.0;
  /// An NLopt gradient algorithm: LD_MMA (default), LD_LBFGS, LD_SLSQP. On cube6 demonstrations
  /// that barely deform anything, LD_SLSQP stopped after 17 evaluations far from the minimum
  /// (objective 16x the others'), so it is not the default.
  /// With answers, NLopt's algorithms that take no constraints (LD_LBFGS, ...) are replaced by
  /// LD_MMA for the constrained solve, with a note.
  std::string algorithm = "LD_MMA";
  double xtol_rel = 1e-10;      ///< NLopt relative tolerance on S
  double ftol_rel = 1e-14;      ///< NLopt relative tolerance on the objective
  int max_evaluations = 20000;  ///< NLopt evaluation limit
  /// A strict answer holds as S_less * (1 + answer_margin) <= S_more (> 0; 0.1: at least 10 %
  /// apart, well inside the bounds' 10^4 for chains of up to 96 answers).
  double answer_margin = 0.1;
  /// A tie answer holds as S_a / (1 + tie_tolerance) <= S_b and S_b / (1 + tie_tolerance) <= S_a
  /// (> 0; 0.01: within 1 %).
  double tie_tolerance = 0.01;
};

/// Throws std::invalid_argument naming the problem when `settings` are out of range (bounds,
/// start, l1, evaluations, answer margin, tie tolerance) or name no NLopt gradient ("LD_")
/// algorithm.
void check_settings(const RecoverySettings& settings);

/// \brief The normalised, filtered problem recovery solves.
struct RecoveryProblem {
  double normalisation = 0.0;             ///< the largest feature value the inputs were divided by
  std::vector<int> objects;               ///< identifiable object indices (the variables, in order)
  std::vector<int> demos;                 ///< indices of the demonstrations kept
  std::vector<std::vector<double>> demo;  ///< per kept demo: V_k over `objects`
  std::vector<std::vector<std::vector<double>>> samples;  ///< per kept demo: V_kl over `objects`
  /// per kept demo: its usable alternatives V_ka over `objects`
  std::vector<std::vector<std::vector<double>>> alternatives;
  std::vector<std::string> notes;  ///< why demonstrations were dropped, etc.
  /// Groups of variables (indices into `objects`) of equal rank under the answers kept, two or
  /// more each, that the rank prior pulls together; empty from make_problem().
  std::vector<std::vector<int>> rank_groups;
};

/// Normalises and filters `sets` (features for `object_count` objects each).
/// Throws std::invalid_argument when a feature vector has the wrong size or a negative or
/// non-finite value.
RecoveryProblem make_problem(const std::vector<FeatureSet>& sets, std::size_t object_count);

/// The ratio objective at `s` (one value per problem object); fills `gradient` when non-null.
double ratio_objective(const RecoveryProblem& problem, const std::vector<double>& s,
                       std::vector<double>* gradient);
/// The loglik objective at `s`, with L1 weight `l1`; fills `gradient` when non-null.
double loglik_objective(const RecoveryProblem& problem, const std::vector<double>& s, double l1,
                        std::vector<double>* gradient);
/// The alternatives' penalty at `s` with `weight`; adds its gradient to `gradient` when non-null
/// (which must then hold one value per problem object).
double alternative_penalty(const RecoveryProblem& problem, const std::vector<double>& s,
                           double weight, std::vector<double>* gradient);

/// The rank prior at `s` (one value > 0 per problem object) over `problem.rank_groups` with
/// `weight`; adds its gradient to `gradient` when non-null (which must then hold one value per
/// object). 0 without groups or with weight 0.
double rank_penalty(const RecoveryProblem& problem, const std::vector<double>& s, double weight,
                    std::vector<double>* gradient);

/// \brief Per demonstration, under the recovered S and normalised features.
struct DemoMargin {
  int demo = 0;
  bool used = false;  ///< false when dropped (see `note`)
  std::string note;
  int samples = 0;               ///< samples compared against
  double demo_cost = 0.0;        ///< S.V_k
  double min_sample_cost = 0.0;  ///< min_l S.V_kl
  double mean_sample_cost = 0.0;
  double margin = 0.0;      ///< min_sample_cost - demo_cost: > 0 when the demo beats all
  int cheaper_samples = 0;  ///< samples with S.V_kl < S.V_k
  int alternatives = 0;     ///< usable alternatives compared against
  /// min_a S.V_ka / S.V_k over the usable alternatives (< 1: an alternative is cheaper under the
  /// recovered S); 0 when there are none
  double min_alternative_ratio = 0.0;
};

/// \brief A preference a demonstration shows between its task's two objects (seed Sec. 4.2:
/// the preferentially deformed object ranks below the avoided one).
struct Preference {
  int demo = 0;
  int deformed = -1, avoided = -1;  ///< object indices
  /// S[deformed] < S[avoided] under the recovered values; empty when either has no value.
  std::optional<bool> consistent;
};

/// What became of an answer: it holds in the result, it names an object without a value (left
/// out), or it cannot hold together with the answers the data support more (left out).
enum class AnswerStatus { kHeld, kNoValue, kContradicted };

/// "held", "no value", "contradicted".
const char* answer_status_name(AnswerStatus status);

/// \brief One answer's outcome in recover().
struct AnswerOutcome {
  Answer answer;
  std::string label;  ///< answer.label, or "answer k"
  AnswerStatus status = AnswerStatus::kHeld;
  /// The values without answers (RecoveryResult::data_only) order the two as the answer does
  /// (S_less < S_more; a tie: within the tolerance); empty when either has no value.
  std::optional<bool> data_agrees;
  std::optional<double> data_ratio;  ///< S_more / S_less without answers (tie: S_b / S_a)
  std::optional<double> ratio;       ///< S_more / S_less in the result; empty unless held
  /// Held with no room: S_more is within 1e-9 of S_less * (1 + margin) (a tie: at its tolerance),
  /// so the demonstrations pull the two closer than the answer allows.
  bool binding = false;
  std::string note;  ///< why it was left out; empty when held
};

/// \brief The outcome of recover().
struct RecoveryResult {
  std::vector<std::optional<double>> sensitivities;  ///< per object; empty when unidentifiable
  std::vector<int> unidentifiable;                   ///< object indices without a value
  std::vector<int> ranking;  ///< identifiable objects, ascending S (ties: lower index first)
  std::vector<Preference> preferences;  ///< from demonstrations with a known pair
  double objective = 0.0;               ///< at the result
  double start_objective = 0.0;         ///< at the start point
  int evaluations = 0;                  ///< objective evaluations NLopt made
  int nlopt_code = 0;                   ///< nlopt_result
  std::string status;                   ///< e.g. "NLOPT_XTOL_REACHED"; "not run" when no variables
  double normalisation = 0.0;
  std::vector<DemoMargin> margins;  ///< one per input demonstration
  std::vector<std::string> notes;
  std::vector<AnswerOutcome> answers;  ///< one per answer given, in order
  std::vector<int> contradicted;       ///< indices of the answers the demonstrations contradict
  /// Per object, the values without the answers (what recover() returns with none); empty when
  /// no answers were given.
  std::vector<std::optional<double>> data_only;
};

/// Recovers sensitivities from `sets` (one per demonstration). `pairs`, when not empty, gives
/// each demonstration's task pair (object indices, -1 when unknown) for the preferences.
/// `answers` (object indices in [0, object_count), two different objects each) are constraints,
/// see above. Throws std::invalid_argument for bad settings (bounds, unknown algorithm), bad
/// features or a bad answer.
RecoveryResult recover(const std::vector<FeatureSet>& sets, std::size_t object_count,
                       const RecoverySettings& settings,
                       const std::vector<std::pair<int, int>>& pairs = {},
                       const std::vector<Answer>& answers = {});

}  // namespace sensei::learning
