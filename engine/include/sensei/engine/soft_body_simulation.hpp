#pragma once
/// \file
/// \brief The deformable simulation of the capture application (seed Sec. 4.1, 5.1): every
/// deformable object a Bullet 3.24 tetrahedral soft body (double precision), the probe kinematic,
/// and Sensei's own probe contact on top of Bullet (its own contact does not hold,
/// docs/bullet-notes.md).
///
/// Stepping: each step moves the kinematic probe to the next pose; each of `substeps` substeps runs
/// Bullet's position solver on every awake body, then projects the body's nodes that lie inside
/// the probe (plus `contact_margin`) to its surface the shortest way (radially out, or ahead of the
/// tip) and gives them the probe's velocity, and pushes the boundary faces nearer than the probe's
/// radius and margin to its core (the axis from the tail to the rounded end's centre) off it, so
/// that a probe thinner than the lattice cannot slip between nodes. Pinned nodes (the scene's
/// `fixed` boxes) never move.
/// A body is awake while the probe is near it or any of its nodes still moves. Then every
/// tetrahedron the probe's axis still runs through is moved off it (nodes alone miss a probe that
/// fits between them). Nodes that enter a rigid obstacle are pushed back out along the obstacles'
/// SDF. The probe never crosses the task's collision planes: a commanded pose beyond one is cut
/// short; nor does its centre leave the scene's workspace (a planar probe's in x and y): a
/// commanded position beyond it stops at its edge.
///
/// Bullet's prediction and position solve are re-done here with Bullet's arithmetic in Bullet's
/// order (docs/bullet-notes.md, section 6): node states are bit-identical to stepping through
/// btSoftBody::predictMotion / solveConstraints / integrateMotion, only cheaper.
///
/// After each step, nodes of a body that lie inside another body are moved out to its
/// surface, the correction shared with that surface's nodes by inverse mass (soft-soft contact).
///
/// A step that leaves the probe's axis more than a radius inside material (a pass-through) or a
/// node running away (a blow-up) is refused: undone, and taken again with the probe held (step()).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/tet_mesh.hpp"

namespace sensei::engine {

/// The version of the physics: raised whenever a change of the simulation changes any bit of a
/// simulated state (a different contact, solver or integration). Recordings carry it, so that a
/// replay never runs a recording through other physics than the one it was made with.
/// Version 2: soft-soft contact, and the feature is the displaced material (version 1: no contact
/// between bodies, the feature the increase of the tetrahedra's volume change). Version 3: the
/// default step is 1/60 s (version 2: 1/240 s), so a path takes a quarter of the steps.
/// Version 4: the probe's node contact also runs inside the link solver's iterations.
/// Version 5: the probe's core (its axis grown by radius and margin) pushes the bodies' boundary
/// faces off it, inside the solver's iterations and after them; a step that would leave the axis
/// more than a radius inside material, or that diverges, is refused (undone and taken again with
/// the probe held, see step()). Version 6: before a step is refused, it is taken again with 4,
/// 16 and then 64 times the substeps (the links' and the damping's per-substep coefficients
/// scaled so that the material is the same over the step), and kept if one of them passes.
inline constexpr int kSimulatorVersion = 6;

/// The factors by which a step that would be refused is retaken with more substeps, in order,
/// before the probe is held (SoftBodySimulation::step).
inline constexpr int kFinerSubstepFactors[] = {4, 16, 64};

/// \brief What one step found wrong (empty `problem` when all is well).
struct StepReport {
  int step = 0;         ///< index of the step (0-based)
  int object = -1;      ///< object concerned, -1 when none
  std::string problem;  ///< e.g. "blow-up: node 12 is not finite"; empty when fine
  /// the commanded pose crossed a collision plane or left the workspace; the probe stopped short
  bool blocked = false;
  /// The deepest point of the probe's axis inside deformed material after the step (m, 0 in free
  /// space; SoftBodySimulation::axis_depth) and the object holding it (-1 when none). Deeper than
  /// the probe's radius is a pass-through: the material did not make way for the probe.
  double axis_depth = 0.0;
  int axis_object = -1;
  bool pass_through = false;
  /// The fastest node in the step: its displacement over the step divided by the time step (m/s).
  double fastest_node = 0.0;
  /// The commanded motion was refused: taken, it would have left the probe's axis deeper than
  /// the probe's radius inside `refused_object` (`refused_depth`, m), so the step was undone and
  /// taken again with the probe held where it was. `blocked` is then set too.
  bool refused = false;
  double refused_depth = 0.0;
  int refused_object = -1;
  /// The probe's axis (tail to tip) crosses the fixed surface of `through_fixed` (the boundary
  /// faces all of whose nodes are pinned: they cannot make way), -1 when none. A step that would
  /// end so is refused like a pass-through, `refused_object` naming the object.
  int through_fixed = -1;
  bool refused_through_fixed = false;
  /// 1 when the step was taken at its own substeps; otherwise the factor of
  /// kFinerSubstepFactors by which it was retaken with more substeps (it would have been refused,
  /// or diverged, at its own; with these it passed). Not a warning: the step went as commanded.
  int finer_substeps = 1;
};

/// \brief What a simulation of one scene never changes: the scene and its simulation settings,
/// the probe's shape, every deformable object's rest mesh at `simulation.node_spacing` (with its
/// rest volumes, lumped node masses and links), and the rigid obstacles' SDF. Immutable once
/// built, so any number of simulations (on any threads) share one (the model/data split of
/// MuJoCo's mjModel and mjData). Opaque: made by make_soft_body_model().
struct SoftBodyModel;

/// Builds the model of `scene` (the expensive part of a simulation: meshing, and a voxel model
/// and SDF when the scene has rigid obstacles). Throws InputError (naming the scene file and the
/// object) when an object is too small for one lattice cube.
std::shared_ptr<const SoftBodyModel> make_soft_body_model(const Scene& scene);

/// \brief A running soft-body simulation of one scene: the state (node positions and velocities,
/// the probe, the time) over a shared immutable SoftBodyModel. Not thread-safe; one per thread.
class SoftBodySimulation {
 public:
  /// A fresh simulation: every body at rest, probe at the scene's start pose, time 0. Builds the
  /// scene's model (make_soft_body_model, whose InputError it passes on).
  explicit SoftBodySimulation(const Scene& scene);
  /// A fresh simulation over a model already built (never null; std::invalid_argument if it is),
  /// bit for bit the same as one built from the model's scene.
  explicit SoftBodySimulation(std::shared_ptr<const SoftBodyModel> model);
  /// The same with the probe starting at `start` instead of the scene's start pose (scene() still
  /// returns the model's scene). Bit for bit a simulation of the scene with that start pose.
  SoftBodySimulation(std::shared_ptr<const SoftBodyModel> model, const Pose& start);
  ~SoftBodySimulation();
  SoftBodySimulation(const SoftBodySimulation&) = delete;
  SoftBodySimulation& operator=(const SoftBodySimulation&) = delete;

  /// Back to the fresh state (time 0, probe at its start pose, bodies at rest), keeping the model
  /// and the collision planes: the steps that follow are bit-identical to those of a new
  /// simulation. Cheap (no Bullet body is rebuilt).
  void reset();
  /// The same with the probe starting at `start` from now on: bit for bit a new simulation over
  /// the model with that start pose.
  void reset(const Pose& start);
  /// The model this simulation runs on (shareable with other simulations).
  const std::shared_ptr<const SoftBodyModel>& model() const;

  const Scene& scene() const;
  /// Simulated time (s) and steps so far.
  double time() const;
  int steps() const;

  /// The task's collision planes (empty: none). The probe's current pose must respect them.
  void set_collision_planes(std::vector<CollisionPlane> planes);
  /// Where the probe is now.
  const Pose& probe_pose() const;

  /// Moves the probe to `pose` over one time step and advances the bodies. The probe never ends a
  /// step with its axis more than its radius inside material, and no step ends with a runaway
  /// node: a step that would do either is undone and taken again with more substeps (the factors
  /// of kFinerSubstepFactors, `finer_substeps` in the report); if none passes, with the probe
  /// held where it was (then also with the material stopped; failing both, nothing moves for the
  /// step), and the report says so (`refused`, `blocked`; a divergence in `problem`). A
  /// pass-through left in the report means the probe started inside material.
  StepReport step(const Pose& probe_pose);

  /// The rest mesh of object `i` (node order = Bullet node order).
  const TetMesh& rest_mesh(int i) const;
  /// Current node positions of object `i` (m).
  std::vector<Eigen::Vector3d> node_positions(int i) const;
  /// Per object: its displaced material since the start (m^3), the simulated feature. When the
  /// probe, grown by `contact_margin` as its contact is, enters a cell of the scene's voxel grid,
  /// the cell is displaced material of every object whose material (its deformed tetrahedra)
  /// holds the cell's centre; a cell no material holds is displaced material of the object that
  /// held it at rest (its material was moved off it). Each cell counts once per object. The
  /// probe's cells at its start pose count as entered at the start.
  std::vector<double> displaced_volumes() const;
  /// The part of displaced_volumes() in cells the object's deformed material held (the rest was
  /// counted for the object that held the cell at rest), m^3.
  std::vector<double> held_displaced_volumes() const;
  /// Per object: sum over its tetrahedra of |current volume - rest volume| (m^3), a measure of
  /// strain (the HUD's bars), not the feature.
  std::vector<double> deformation_volumes() const;
  /// The same for object `i` alone.
  double deformation_volume(int i) const;
  /// Number of nodes of object `i`, and how many of them are pinned.
  std::size_t node_count(int i) const;
  /// Whether object `i` was stepped in the last step.
  bool awake(int i) const;

  /// The deepest point of the probe axis (at `pose`) inside deformed material: its distance (m)
  /// to the nearest boundary face of the body containing it; 0 when the axis is in free space.
  /// Also names the object (or -1).
  double axis_depth(const Pose& pose, int* object = nullptr) const;

  /// FNV-1a hash of the bits of every node position: equal hashes mean bit-identical states.
  std::uint64_t state_hash() const;

 private:
  void build_state();
  // The step to `commanded` without the refusal (the probe cut short at the collision planes),
  // with `finer` times its substeps (the material's per-substep coefficients scaled to match).
  StepReport advance(const Pose& commanded, int finer = 1);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Follows the simulated feature of every object as a simulation runs: its displaced
/// material (SoftBodySimulation::displaced_volumes, docs/design.md).
class SimulatedFeatureTracker {
 public:
  explicit SimulatedFeatureTracker(std::size_t objects) : features_(objects, 0.0) {}
  /// Call after every step.
  void update(const SoftBodySimulation& sim);
  /// Per object (scene order), m^3.
  const std::vector<double>& features() const { return features_; }

 private:
  std::vector<double> features_;
};

/// \brief What the steps of one run reported wrong, one line each ("step K: ..."): every
/// blow-up, the first refused motion and the first pass-through of each object
/// (StepReport::refused, StepReport::pass_through).
class StepWarnings {
 public:
  explicit StepWarnings(const Scene& scene)
      : scene_(&scene), warned_(scene.objects.size(), 0), refused_(scene.objects.size(), 0) {}
  /// Call with every step's report.
  void add(const StepReport& report);
  const std::vector<std::string>& lines() const { return lines_; }
  /// Steps whose report said pass_through, over all objects.
  int pass_through_steps() const { return pass_through_steps_; }
  /// Steps whose motion was refused (StepReport::refused).
  int refused_steps() const { return refused_steps_; }
  /// Steps retaken with more substeps (StepReport::finer_substeps > 1): not warnings.
  int finer_steps() const { return finer_steps_; }

 private:
  const Scene* scene_;
  std::vector<char> warned_, refused_;
  std::vector<std::string> lines_;
  int pass_through_steps_ = 0, refused_steps_ = 0, finer_steps_ = 0;
};

/// \brief The outcome of executing a probe path in the simulation.
struct SimulatedPath {
  std::vector<double> features;  ///< per object: the displaced material (docs/design.md), m^3
  /// per object: the part of `features` in cells its deformed material held, m^3
  /// (SoftBodySimulation::held_displaced_volumes)
  std::vector<double> held_features;
  std::vector<double> final_deformation;  ///< per object: deformation volume at the end, m^3
  double max_axis_depth = 0.0;            ///< deepest the probe axis went inside material, m
  int deepest_object = -1;                ///< where that was
  int steps = 0;                          ///< simulation steps taken
  int pass_through_steps = 0;             ///< steps whose report says pass_through
  int refused_steps = 0;                  ///< steps whose motion was refused (StepReport::refused)
  int finer_steps = 0;  ///< steps retaken with more substeps (StepReport::finer_substeps > 1)
  double fastest_node = 0.0;              ///< the fastest node over all steps (m/s)
  double simulated_seconds = 0.0;
  std::vector<std::string> warnings;  ///< blow-ups and pass-throughs, with step and object
  std::uint64_t state_hash = 0;       ///< of the final node positions
};

/// Executes `poses` in a fresh simulation of `scene` (of `model`, in the overload below): the probe
/// moves along the path at `simulation.probe_speed` (linear position, slerped orientation; rotation
/// counted at the probe's half length), one pose per time step, ending exactly on the last pose.
/// The simulated feature of object i is its displaced material at the end
/// (SoftBodySimulation::displaced_volumes). `on_step`, when given, is called after every step with
/// the simulation and the probe's pose.
SimulatedPath simulate_path(
    const Scene& scene, const std::vector<Pose>& poses,
    const std::function<void(const SoftBodySimulation&, const Pose&)>& on_step = nullptr);
/// The same on a model built once (make_soft_body_model), which many paths, on any threads, may
/// share: the result is bit for bit that of the overload above on the model's scene.
SimulatedPath simulate_path(
    const std::shared_ptr<const SoftBodyModel>& model, const std::vector<Pose>& poses,
    const std::function<void(const SoftBodySimulation&, const Pose&)>& on_step = nullptr);
/// The same in `sim`, reset to start at the path's first pose (its collision planes are kept;
/// pass a simulation without planes for the overloads' result): a simulation reused path after
/// path gives each path's result bit for bit.
SimulatedPath simulate_path(
    SoftBodySimulation& sim, const std::vector<Pose>& poses,
    const std::function<void(const SoftBodySimulation&, const Pose&)>& on_step = nullptr);

}  // namespace sensei::engine
