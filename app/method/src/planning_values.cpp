#include "sensei/app/method/planning_values.hpp"

#include <optional>

#include "sensei/engine/error.hpp"
#include "sensei/engine/sensitivities.hpp"

namespace sensei::app::method {

std::vector<double> planning_sensitivities(const std::string& argument,
                                           const engine::Scene& scene) {
  std::vector<std::optional<double>> values;
  std::string origin = argument;
  if (argument == "truth") {
    values = engine::ground_truth_sensitivities(scene);
    origin = scene.source_file;
  } else {
    values = engine::sensitivities_for_scene(engine::read_sensitivities(argument), scene);
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) {
      throw engine::InputError(origin, "sensitivities." + scene.objects[i].name,
                               "no sensitivity for this object; planning needs one per object");
    }
    out.push_back(*values[i]);
  }
  return out;
}

}  // namespace sensei::app::method
