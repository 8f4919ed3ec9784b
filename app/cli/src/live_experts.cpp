#include "live_experts.hpp"

#include <memory>
#include <string>

#include "sensei/app/live/input_config.hpp"
#include "sensei/app/live/live_expert.hpp"
#include "sensei/app/live/person_model.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/name_list.hpp"

namespace sensei::app::cli {
namespace {

using pipeline::ActiveOptions;

// The live window's options of an interactive run; throws OptionError without a display or with
// a bad --controls, --input-config or --size.
live::LiveOptions live_options(const ActiveOptions& o) {
  live::require_display("active", "expert", "the interactive expert");
  live::ControlFrame frame = live::ControlFrame::kProbe;
  if (!live::parse_control_frame(o.controls, frame))
    throw OptionError("active", "controls", "expected probe or world, got \"" + o.controls + "\"");
  live::LiveOptions live;
  live.config = o.input_config.empty() ? live::InputConfig::defaults(frame)
                                       : live::read_input_config(o.input_config, frame);
  live.camera = o.camera;
  live.size = as_option("active", "size", [&] { return parse_frame_size(o.size, "size"); });
  live.features = o.features;
  live.hide_names = o.hide_names;
  return live;
}

class LiveExpertFactory : public pipeline::ExpertFactory {
 public:
  std::vector<Entry> experts() const override {
    std::vector<Entry> all = pipeline::oracle_expert_factory().experts();
    all.push_back({"person",
                   "follows the oracle's plan with the live keyboard's keys, a reaction delay, "
                   "tremor and limited precision"});
    all.push_back({"interactive", "you, in the live window", true});
    return all;
  }
  void check(const ActiveOptions& o) const override {
    pipeline::check_expert_name(*this, o);
    if (o.expert == "interactive") live_options(o);
  }
  std::unique_ptr<method::Expert> make(const ActiveOptions& o, const engine::Scene& scene,
                                       const engine::DeformationCost& cost,
                                       int max_questions) const override {
    pipeline::check_expert_name(*this, o);
    if (o.expert == "person") {
      return std::make_unique<live::PersonModelExpert>(cost, pipeline::oracle_settings(o),
                                                       pipeline::person_settings(o));
    }
    if (o.expert == "interactive") {
      return std::make_unique<live::InteractiveExpert>(scene, o.input, live_options(o),
                                                       max_questions, o.accept_short);
    }
    return pipeline::oracle_expert_factory().make(o, scene, cost, max_questions);
  }
};

}  // namespace

const pipeline::ExpertFactory& live_expert_factory() {
  static const LiveExpertFactory factory;
  return factory;
}

std::vector<std::string> expert_names(bool with_window) {
  std::vector<std::string> names;
  for (const auto& e : live_expert_factory().experts()) {
    if (with_window || !e.needs_window) names.push_back(e.name);
  }
  return names;
}

std::string expert_choices(bool with_window) {
  std::vector<std::string> choices;
  for (const auto& e : live_expert_factory().experts()) {
    if (with_window || !e.needs_window) choices.push_back(e.name + " (" + e.help + ")");
  }
  return engine::join_names(choices, " or ");
}

}  // namespace sensei::app::cli
