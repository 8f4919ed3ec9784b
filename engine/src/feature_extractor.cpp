#include "sensei/engine/feature_extractor.hpp"

#include "sensei/engine/error.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace sensei::engine {

PathFeatures VoxelFeatureExtractor::extract(const std::vector<Pose>& poses) const {
  const CostEvaluation result = cost_.path(poses);
  PathFeatures out;
  out.extractor = name();
  out.features = result.features;
  out.valid = result.valid;
  if (!result.valid) {
    out.warnings.push_back("the path overlaps rigid obstacle \"" +
                           cost_.model().scene().obstacles[result.rigid_obstacle].name + "\"");
  }
  return out;
}

SimulatedFeatureExtractor::SimulatedFeatureExtractor(const Scene& scene)
    : model_(make_soft_body_model(scene)) {}

SimulatedFeatureExtractor::~SimulatedFeatureExtractor() = default;

PathFeatures SimulatedFeatureExtractor::extract(const std::vector<Pose>& poses) const {
  if (poses.empty()) {
    PathFeatures out;
    out.extractor = name();
    return out;
  }
  std::unique_ptr<SoftBodySimulation> sim;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!idle_.empty()) {
      sim = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  if (!sim) sim = std::make_unique<SoftBodySimulation>(model_, poses.front());
  const SimulatedPath result = simulate_path(*sim, poses);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(sim));
  }
  PathFeatures out;
  out.extractor = name();
  out.features = result.features;
  out.warnings = result.warnings;
  return out;
}

const std::vector<FeatureExtractorInfo>& feature_extractors() {
  static const std::vector<FeatureExtractorInfo> table = {
      {"voxel", "the voxel model's displaced volume, the planner's deformation cost"},
      {"sim", "the soft-body simulation's displaced material, the seed's choice, slower"},
  };
  return table;
}

std::vector<std::string> feature_extractor_names() {
  std::vector<std::string> names;
  for (const auto& e : feature_extractors()) names.push_back(e.name);
  return names;
}

bool is_feature_extractor(const std::string& name) {
  for (const auto& e : feature_extractors())
    if (e.name == name) return true;
  return false;
}

std::string unknown_feature_extractor(const std::string& name) {
  std::string known;
  for (const auto& n : feature_extractor_names()) known += (known.empty() ? "" : ", ") + n;
  return "unknown feature extractor \"" + name + "\" (this build has: " + known + ")";
}

std::unique_ptr<FeatureExtractor> make_feature_extractor(const std::string& name,
                                                         const VoxelModel& model,
                                                         const std::string& flag) {
  if (name == "voxel") return std::make_unique<VoxelFeatureExtractor>(model);
  if (name == "sim") return std::make_unique<SimulatedFeatureExtractor>(model.scene());
  throw InputError(flag, "", unknown_feature_extractor(name));
}

}  // namespace sensei::engine
