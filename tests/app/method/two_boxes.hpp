#pragma once
// Two boxes of known sensitivities (A 2, B 50) 0.6 m apart, 2 cm voxels: a scene small and quick
// to build for the method's and the experts' tests (in-process, no planning).
#include "../../engine/test_scenes.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::app::testing {

/// The deformation cost of the two boxes (built once; it and its model and scene live on).
inline const engine::DeformationCost& two_box_cost() {
  static const engine::Scene scene = [] {
    nlohmann::json s = engine::testing::minimal_scene_json();
    s["voxel_size"] = 0.02;
    s["objects"] = {engine::testing::box_object("A", {-0.3, 0, 0}, {0.2, 0.2, 0.2}, 2.0),
                    engine::testing::box_object("B", {0.3, 0, 0}, {0.2, 0.2, 0.2}, 50.0)};
    return engine::testing::load_scene_json(s, "two_boxes.json");
  }();
  static const engine::VoxelModel model(scene);
  static const engine::DeformationCost cost(model);
  return cost;
}

}  // namespace sensei::app::testing
