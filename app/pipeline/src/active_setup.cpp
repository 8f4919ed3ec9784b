#include "active_setup.hpp"

#include "sensei/app/live/input_config.hpp"
#include "sensei/app/live/live_expert.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/person_model.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/feature_extractor.hpp"

namespace sensei::app::pipeline {
using live::LiveOptions;
using live::read_input_config;
using method::Expert;
using method::OracleExpert;
using method::OracleSettings;

PersonModelSettings person_settings(const ActiveOptions& o) {
  PersonModelSettings settings = o.person;
  settings.seed = o.person_seed.value_or(o.seed);
  return settings;
}

// The options run_active_learning checks itself (InputError naming the flag).
void check_active_options(const ActiveOptions& o) {
  if (o.expert != "oracle" && o.expert != "person" && o.expert != "interactive") {
    throw OptionError("active", "expert",
                      "expected oracle, person or interactive, got \"" + o.expert + "\"");
  }
  check_person_options(o.person, "active");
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

// The oracle (planning under the truth), the person model (following the oracle's plan with
// keys) or the interactive expert (a live window).
std::unique_ptr<Expert> make_expert(const ActiveOptions& o, const engine::Scene& scene,
                                    const engine::DeformationCost& cost, const LiveOptions& live,
                                    int max_questions) {
  std::unique_ptr<Expert> expert;
  if (o.expert == "oracle") {
    expert = std::make_unique<OracleExpert>(cost, oracle_settings(o));
  } else if (o.expert == "person") {
    expert = std::make_unique<PersonModelExpert>(cost, oracle_settings(o), person_settings(o));
  } else {
    expert = std::make_unique<live::InteractiveExpert>(scene, o.input, live, max_questions,
                                                       o.accept_short);
  }
  return expert;
}

// The live window's options of an interactive run (empty for the other experts); throws
// OptionError without a display or with a bad --controls, --input-config or --size.
LiveOptions live_options(const ActiveOptions& o) {
  LiveOptions live;
  if (o.expert == "interactive") {
    live::require_display("active", "expert", "the interactive expert");
    live::ControlFrame frame = live::ControlFrame::kProbe;
    if (!live::parse_control_frame(o.controls, frame))
      throw OptionError("active", "controls",
                        "expected probe or world, got \"" + o.controls + "\"");
    live.config = o.input_config.empty() ? live::InputConfig::defaults(frame)
                                         : read_input_config(o.input_config, frame);
    live.camera = o.camera;
    live.size = as_option("active", "size", [&] { return parse_frame_size(o.size, "size"); });
    live.features = o.features;
    live.hide_names = o.hide_names;
  }
  return live;
}

}  // namespace sensei::app::pipeline
