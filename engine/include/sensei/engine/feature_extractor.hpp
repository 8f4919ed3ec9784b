#pragma once
/// \file
/// \brief One interface for the per-object feature vector V_i(path) (seed Sec. 3, 4.1), with
/// implementations chosen by name. "voxel" is the planner's deformation cost model; "sim" (the
/// soft-body simulation's volume change) executes the path in the simulator.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "sensei/engine/deformation_cost.hpp"

namespace sensei::engine {

/// \brief Per-object features of one probe path as one extractor measured them.
struct PathFeatures {
  std::string extractor;              ///< the extractor's name
  Features features;                  ///< one value per scene object (units: see extractor)
  bool valid = true;                  ///< false when the path overlaps rigid material
  std::vector<std::string> warnings;  ///< problems met on the way (one line each)
};

/// \brief Computes the features of probe paths in one scene. Implementations are const and
/// thread-safe: one extractor may serve several threads.
class FeatureExtractor {
 public:
  virtual ~FeatureExtractor() = default;
  /// The name it is chosen by.
  virtual std::string name() const = 0;
  /// Features of the path through `poses` (at least one pose).
  virtual PathFeatures extract(const std::vector<Pose>& poses) const = 0;
};

/// \brief The voxel extractor: V_i = D-weighted displaced volume (m^3), each voxel once
/// (DeformationCost::path).
class VoxelFeatureExtractor : public FeatureExtractor {
 public:
  /// \param model must outlive the extractor
  explicit VoxelFeatureExtractor(const VoxelModel& model) : cost_(model) {}
  std::string name() const override { return "voxel"; }
  PathFeatures extract(const std::vector<Pose>& poses) const override;

 private:
  DeformationCost cost_;
};

struct SoftBodyModel;      // soft_body_simulation.hpp
class SoftBodySimulation;  // soft_body_simulation.hpp

/// \brief The simulated extractor: executes the path in the soft-body simulation
/// (simulate_path) and returns each object's simulated feature (m^3, docs/design.md).
class SimulatedFeatureExtractor : public FeatureExtractor {
 public:
  /// Builds the scene's simulation model once (make_soft_body_model, whose InputError it passes
  /// on); every path then runs in a state over it, reset for the path (states are kept for
  /// reuse, at most one per concurrent call). Thread-safe.
  explicit SimulatedFeatureExtractor(const Scene& scene);
  ~SimulatedFeatureExtractor() override;
  std::string name() const override { return "sim"; }
  PathFeatures extract(const std::vector<Pose>& poses) const override;

 private:
  std::shared_ptr<const SoftBodyModel> model_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<SoftBodySimulation>> idle_;  // states not in use
};

/// \brief A feature extractor as commands list it (`--features NAME`).
struct FeatureExtractorInfo {
  std::string name;  ///< e.g. "voxel"; a recording stores each extractor's features by its name
  std::string help;  ///< one line for a command's help
};

/// Every extractor this build provides, in the order commands list them ("voxel", the default,
/// then "sim"). Commands and option checks take their choices from this list.
const std::vector<FeatureExtractorInfo>& feature_extractors();

/// The extractor names this build provides, in feature_extractors() order.
std::vector<std::string> feature_extractor_names();

/// True when `name` is one of feature_extractors().
bool is_feature_extractor(const std::string& name);

/// "unknown feature extractor \"x\" (this build has: voxel, sim)": the problem an option check
/// reports for a name that is not an extractor.
std::string unknown_feature_extractor(const std::string& name);

/// The extractor called `name` for `model`'s scene. Throws InputError (naming `flag`, the option
/// the name came from) for an unknown name.
std::unique_ptr<FeatureExtractor> make_feature_extractor(const std::string& name,
                                                         const VoxelModel& model,
                                                         const std::string& flag = "--features");

}  // namespace sensei::engine
