#include "sensei/engine/simulation_settings.hpp"

namespace sensei::engine {

nlohmann::json SimulationSettings::to_json() const {
  return {{"time_step", time_step},
          {"substeps", substeps},
          {"solver_iterations", solver_iterations},
          {"node_spacing", node_spacing},
          {"contact_margin", contact_margin},
          {"stiffness", stiffness},
          {"damping", damping},
          {"density", density},
          {"probe_speed", probe_speed},
          {"active_radius", active_radius}};
}

SimulationSettings read_simulation_settings(const std::optional<JsonReader>& block) {
  SimulationSettings s;
  if (!block) return s;
  block->check_keys({"time_step", "substeps", "solver_iterations", "node_spacing", "contact_margin",
                     "stiffness", "damping", "density", "probe_speed", "active_radius"});
  auto integer_in = [](const JsonReader& r, long lo, long hi) {
    const long v = r.integer();
    if (v < lo || v > hi) {
      r.fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "], got " + r.describe());
    }
    return static_cast<int>(v);
  };
  if (auto v = block->maybe("time_step")) {
    s.time_step = v->positive_number();
    if (s.time_step > 0.1) v->fail("expected at most 0.1 s, got " + v->describe());
  }
  if (auto v = block->maybe("substeps")) s.substeps = integer_in(*v, 1, 64);
  if (auto v = block->maybe("solver_iterations")) s.solver_iterations = integer_in(*v, 1, 100);
  if (auto v = block->maybe("node_spacing")) s.node_spacing = v->positive_number();
  if (auto v = block->maybe("contact_margin")) s.contact_margin = v->number_in(0.0, 1.0);
  if (auto v = block->maybe("stiffness")) {
    s.stiffness = v->number_in(0.0, 1.0);
    if (s.stiffness == 0.0) v->fail("expected a number in (0, 1], got 0");
  }
  if (auto v = block->maybe("damping")) s.damping = v->number_in(0.0, 1.0);
  if (auto v = block->maybe("density")) s.density = v->positive_number();
  if (auto v = block->maybe("probe_speed")) s.probe_speed = v->positive_number();
  if (auto v = block->maybe("active_radius")) s.active_radius = v->number_in(0.0, 100.0);
  return s;
}

}  // namespace sensei::engine
