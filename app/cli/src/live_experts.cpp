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

pipeline::ExpertFactory::Entry person_entry() {
  pipeline::ExpertFactory::Entry e;
  e.name = "person";
  e.help =
      "follows the oracle's plan with the live keyboard's keys, a reaction delay, tremor and "
      "limited precision";
  e.make = [](const ActiveOptions& o, const engine::Scene& /*scene*/,
              const engine::DeformationCost& cost, int /*max_questions*/) {
    return std::unique_ptr<method::Expert>(std::make_unique<live::PersonModelExpert>(
        cost, pipeline::oracle_settings(o), pipeline::person_settings(o)));
  };
  return e;
}

pipeline::ExpertFactory::Entry interactive_entry() {
  pipeline::ExpertFactory::Entry e;
  e.name = "interactive";
  e.help = "you, in the live window";
  e.needs_window = true;
  e.check = [](const ActiveOptions& o) { live_options(o); };
  e.make = [](const ActiveOptions& o, const engine::Scene& scene,
              const engine::DeformationCost& /*cost*/, int max_questions) {
    return std::unique_ptr<method::Expert>(std::make_unique<live::InteractiveExpert>(
        scene, o.input, live_options(o), max_questions, o.accept_short));
  };
  return e;
}

// The experts of live_expert_factory(), without those that need the window unless asked.
std::vector<pipeline::ExpertFactory::Entry> offered(bool with_window) {
  std::vector<pipeline::ExpertFactory::Entry> out;
  for (const auto& e : live_expert_factory().experts()) {
    if (with_window || !e.needs_window) out.push_back(e);
  }
  return out;
}

}  // namespace

const pipeline::ExpertFactory& live_expert_factory() {
  static const pipeline::ExpertFactory factory(
      {pipeline::oracle_expert_entry(), person_entry(), interactive_entry()});
  return factory;
}

std::vector<std::string> expert_names(bool with_window) {
  std::vector<std::string> names;
  for (const auto& e : offered(with_window)) names.push_back(e.name);
  return names;
}

std::string expert_choices(bool with_window) {
  std::vector<std::string> choices;
  for (const auto& e : offered(with_window)) choices.push_back(e.name + " (" + e.help + ")");
  return engine::join_names(choices, " or ");
}

}  // namespace sensei::app::cli
