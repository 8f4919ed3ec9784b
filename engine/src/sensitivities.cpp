#include "sensei/engine/sensitivities.hpp"

#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::engine {

SensitivityTable read_sensitivities(const std::string& file) {
  const nlohmann::json document = JsonReader::parse_file(file);
  const JsonReader root(document, file);
  root.expect_format("sensei-sensitivities", SensitivityTable::kFormatVersion);
  SensitivityTable table;
  table.source_file = file;
  const auto values = root.at("sensitivities");
  if (!values.json().is_object())
    values.fail("expected an object of name -> number, got " + values.describe());
  for (auto it = values.json().begin(); it != values.json().end(); ++it) {
    table.values[it.key()] = values.at(it.key()).positive_number();
  }
  return table;
}

std::vector<std::optional<double>> sensitivities_for_scene(const SensitivityTable& table,
                                                           const Scene& scene) {
  std::vector<std::optional<double>> out(scene.objects.size());
  for (const auto& [name, value] : table.values) {
    const int index = scene.object_index(name);
    if (index < 0) {
      throw InputError(table.source_file, "sensitivities." + name,
                       "scene \"" + scene.name + "\" has no deformable object of that name");
    }
    out[index] = value;
  }
  return out;
}

std::vector<std::optional<double>> ground_truth_sensitivities(const Scene& scene) {
  std::vector<std::optional<double>> out;
  for (const auto& o : scene.objects) out.push_back(o.sensitivity);
  return out;
}

}  // namespace sensei::engine
