#include "active_setup.hpp"

#include <memory>

#include "sensei/app/option_error.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/name_list.hpp"

namespace sensei::app::pipeline {
using method::Expert;
using method::OracleExpert;
using method::OracleSettings;

method::PersonModelSettings person_settings(const ActiveOptions& o) {
  method::PersonModelSettings settings = o.person;
  settings.seed = o.person_seed.value_or(o.seed);
  return settings;
}

// The options run_active_learning checks itself (InputError naming the flag).
void check_active_options(const ActiveOptions& o) {
  method::check_person_options(o.person, "active");
  if (!engine::is_feature_extractor(o.features)) {
    throw OptionError("active", "features", engine::unknown_feature_extractor(o.features));
  }
  if (o.samples < 1) throw OptionError("active", "samples", "expected at least 1");
  if (!(o.relative_tie >= 0 && o.relative_tie < 1)) {
    throw OptionError("active", "relative_tie", "expected a fraction in [0, 1)");
  }
  if (!(o.absolute_tie >= 0)) throw OptionError("active", "absolute_tie", "expected m^3 >= 0");
  if (o.tie_tries < 1) throw OptionError("active", "tie_tries", "expected at least 1");
  if (o.selector != "heuristic" && o.selector != "information") {
    throw OptionError("active", "selector",
                      "expected heuristic or information, got \"" + o.selector + "\"");
  }
  if (o.bootstrap < 0 || o.bootstrap == 1) {
    throw OptionError("active", "bootstrap", "expected 0 (no intervals) or at least 2 draws");
  }
}

OracleSettings oracle_settings(const ActiveOptions& o) {
  OracleSettings settings;
  settings.time_limit = o.plan_time;
  settings.max_iterations = o.plan_iterations;
  settings.plateau_iterations = o.plan_plateau;
  settings.restarts = o.oracle_restarts;
  settings.refine_iterations = o.refine;
  settings.seed = o.seed;
  settings.noise = o.oracle_noise;
  settings.margin = o.oracle_margin;
  return settings;
}

ExpertFactory::ExpertFactory(std::vector<Entry> entries, std::string refusal)
    : entries_(std::move(entries)), refusal_(std::move(refusal)) {}

const ExpertFactory::Entry& ExpertFactory::entry_of(const ActiveOptions& o) const {
  std::vector<std::string> names;
  for (const Entry& e : entries_) {
    if (e.name == o.expert) return e;
    names.push_back(e.name);
  }
  throw OptionError("active", "expert",
                    "expected " + engine::join_names(names, " or ") + ", got \"" + o.expert + "\"" +
                        (refusal_.empty() ? "" : " (" + refusal_ + ")"));
}

void ExpertFactory::check(const ActiveOptions& o) const {
  const Entry& e = entry_of(o);
  if (e.check) e.check(o);
}

std::unique_ptr<Expert> ExpertFactory::make(const ActiveOptions& o, const engine::Scene& scene,
                                            const engine::DeformationCost& cost,
                                            int max_questions) const {
  return entry_of(o).make(o, scene, cost, max_questions);
}

ExpertFactory::Entry oracle_expert_entry() {
  ExpertFactory::Entry e;
  e.name = "oracle";
  e.help = "plans under the scene's truth and plays its plan exactly";
  e.make = [](const ActiveOptions& o, const engine::Scene& /*scene*/,
              const engine::DeformationCost& cost, int /*max_questions*/) {
    return std::unique_ptr<Expert>(std::make_unique<OracleExpert>(cost, oracle_settings(o)));
  };
  return e;
}

// The oracle alone: the experts of the live window (the person model, the interactive expert)
// come from a factory that links the window's library.
const ExpertFactory& oracle_expert_factory() {
  static const ExpertFactory factory({oracle_expert_entry()},
                                     "this program does not link the live window's library, "
                                     "which makes the other experts: it offers the oracle alone");
  return factory;
}

}  // namespace sensei::app::pipeline
