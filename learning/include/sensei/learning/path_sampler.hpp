#pragma once
/// \file
/// \brief Smooth noisy probe paths around a demonstration (seed Sec. 4.3, 5.1: "100 sample paths
/// around each demonstration ... smooth noisy path samples around an initial path", STOMP noise
/// from smooth_noise.hpp).
///
/// A demonstration's recorded poses are resampled to N waypoints evenly spaced in path length;
/// a sample adds independent smooth noise (SmoothNoise) to every degree of freedom of the inner
/// waypoints, so the start and the end (the target) stay where they were. Samples that leave the
/// workspace, cross one of the task's collision planes or touch a rigid obstacle are redrawn.

#include <cstdint>
#include <string>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/smooth_noise.hpp"

namespace sensei::learning {

/// \brief How samples are drawn.
struct SamplerSettings {
  int samples = 100;   ///< K samples per demonstration (>= 1)
  int waypoints = 30;  ///< N waypoints per path, start and end included (>= 3)
  std::uint64_t seed = 1;
  /// Largest per-waypoint standard deviation of every degree of freedom (units: m for
  /// positions, rad for angles). 5DoF probes: x, y, z, then rotations about the probe's local x
  /// and y axes (its axis tilts; the roll about the axis is meaningless). Planar probes: x, y,
  /// theta. Empty: defaults_for(kind).
  std::vector<double> stddev;
  int max_redraws = 1000;  ///< per sample; past this the sample is given up (counted as failed)

  /// The default noise: 3 cm in position, 0.05 rad in angle.
  static std::vector<double> defaults_for(engine::ProbeKind kind);
  /// Names of the degrees of freedom, in stddev order ("x", "y", "z", "rx", "ry" or "x", "y",
  /// "theta").
  static std::vector<std::string> dof_names(engine::ProbeKind kind);
};

/// The seed of sample `sample` of demonstration `demo` in optimizer round `round`: a SplitMix64
/// mix of all four, so a sample's noise depends on nothing else (not on the thread that draws it
/// nor on the other samples).
std::uint64_t sample_seed(std::uint64_t seed, std::uint64_t demo, std::uint64_t round,
                          std::uint64_t sample);

/// `poses` resampled to `waypoints` poses evenly spaced in path length (position distance plus
/// the probe's half length times the rotation angle, so pure rotations count), the first and last
/// pose kept exactly. A path without length gives `waypoints` copies of its first pose.
/// \param poses at least one pose
/// \param waypoints >= 2
std::vector<engine::Pose> resample_path(const std::vector<engine::Pose>& poses, int waypoints,
                                        double half_length);

/// \brief One drawn sample.
struct SampledPath {
  std::vector<engine::Pose> poses;  ///< N waypoints; empty when `failed`
  int redraws = 0;                  ///< rejected draws before this one
  bool failed = false;              ///< every one of max_redraws + 1 draws was rejected
  std::string last_rejection;       ///< why the last rejected draw was rejected ("" when none)
};

/// \brief Draws samples around demonstrations of one scene. Const and thread-safe.
class PathSampler {
 public:
  /// \param scene the workspace and probe to respect; copied
  /// \param rigid when given (and the scene has rigid obstacles), samples whose voxel path
  ///        touches rigid material are redrawn; must outlive the sampler
  /// Throws std::invalid_argument for settings out of range (samples < 1, waypoints < 3,
  /// wrong stddev size, negative stddev, max_redraws < 0).
  PathSampler(const engine::Scene& scene, SamplerSettings settings,
              const engine::VoxelModel* rigid = nullptr);

  const SamplerSettings& settings() const { return settings_; }
  /// The per-DOF stddev used (settings' or the defaults).
  const std::vector<double>& stddev() const { return stddev_; }

  /// Why `poses` (a path whose segments are interpolate()d) is not a valid sample under
  /// `planes`, or "" when it is: a probe centre outside the workspace, a pose on the wrong side of
  /// a collision plane (checked every 5 mm along each segment), a rigid overlap.
  std::string rejection(const std::vector<engine::Pose>& poses,
                        const std::vector<engine::CollisionPlane>& planes) const;

  /// Sample `sample` around `waypoints` (N poses, e.g. from resample_path) under `planes`:
  /// deterministic in (settings.seed, demo, round, sample).
  SampledPath sample(const std::vector<engine::Pose>& waypoints,
                     const std::vector<engine::CollisionPlane>& planes, std::uint64_t demo,
                     std::uint64_t round, std::uint64_t sample) const;

 private:
  engine::Scene scene_;
  SamplerSettings settings_;
  std::vector<double> stddev_;
  const engine::VoxelModel* rigid_;
  SmoothNoise noise_;
};

}  // namespace sensei::learning
