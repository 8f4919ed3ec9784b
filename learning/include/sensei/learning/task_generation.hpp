#pragma once
/// \file
/// \brief Active learning, automatic demonstration tasks (seed Sec. 4.2, Algorithm 2, Fig. 3):
/// for two adjacent objects O1, O2, a target point inside the environment behind the seam between
/// them, a start pose outside, and collision planes forming a funnel from the start to the target
/// that keeps the probe away from every other object.
///
/// Geometry comes from the engine's voxel model: the environment SDF (clearance, "inside"), the
/// per-object SDFs (the medial surface between O1 and O2). Cylinder-probe (5DoF) scenes only.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/preference_graph.hpp"

namespace sensei::learning {

/// \brief The "inside" test of Algorithm 2's footnote (seed Sec. 4.2, footnote 1): from a free
/// cell, follow the environment SDF uphill one cell at a time (to the largest of the 26 neighbours
/// while it is strictly larger) until it flattens. A walk that reaches the grid's border leaves the
/// grid: "outside"; one that stops at a local maximum inside the grid: "inside" (e.g. the hollow of
/// cube6, whose 1 cm seams are too thin to lead the walk out).
///
/// Evaluated lazily: each query walks only until it meets a cell already labelled, and labels its
/// whole walk. Memory: one byte per grid cell. Not thread-safe (queries write labels).
class InsideMap {
 public:
  /// \param sdf the environment SDF (m, positive in free space); must outlive the map
  explicit InsideMap(const engine::Grid3<float>& sdf);
  /// True when the free cell `cell` is inside; false for a cell outside the grid, in material, or
  /// outside.
  bool inside(const Eigen::Vector3i& cell);
  /// The same for the cell containing `p` (m).
  bool inside(const Eigen::Vector3d& p) { return inside(sdf_.geometry().cell_of(p)); }

 private:
  const engine::Grid3<float>& sdf_;
  std::vector<std::uint8_t> labels_;  // 0 unknown, 1 inside, 2 outside
};

/// The scene's adjacency graph A (VoxelModel::adjacency()) for Algorithm 1.
AdjacencyGraph adjacency_graph(const engine::VoxelModel& model);

/// \brief Where Algorithm 2 looks for targets.
enum class TargetRule {
  /// Cavity first; when no target passes within max_tries, the free rule with the same seed. On a
  /// scene whose pairs all get cavity targets (cube6) this is exactly the cavity rule.
  kAuto,
  /// Algorithm 2 as written: the target is inside (InsideMap), T_clearance from material.
  kCavity,
  /// No enclosed cavity (e.g. organs side by side): the target lies in free space behind the
  /// seam as seen from the start (the insertion runs start -> seam -> target), need not be
  /// inside, and by default its range and clearance scale with the pair's size (free_* below).
  kFree,
};

/// "auto", "cavity", "free".
const char* target_rule_name(TargetRule rule);
/// The rule named `name`; nothing for another name.
std::optional<TargetRule> target_rule_from_name(const std::string& name);

/// \brief Settings of Algorithm 2. Lengths in metres, angles in degrees.
struct TaskGenerationSettings {
  double range_min = 0.15;          ///< T_range: the target lies this far from the edge point...
  double range_max = 0.30;          ///< ...at most this far
  double clearance = 0.10;          ///< T_clearance: environment SDF at the target >= this
  double tolerance = 0.02;          ///< the task's tolerance: the tip must come this close
  double funnel_half_width = 0.04;  ///< side planes' distance from the insertion axis at the target
  double funnel_half_angle_deg = 10.0;  ///< how fast the funnel widens towards the entrance
  int funnel_sides = 4;                 ///< side planes (>= 3) around the insertion axis
  /// The start tip lies outside, where the environment SDF is >= probe radius + this.
  double start_clearance = 0.03;
  double back_margin = 0.05;  ///< the back plane lies this far behind the start pose's tail
  /// Targets sampled before giving up. On the closed cube about one draw in 500 passes (most fall
  /// outside the grid or too close to material), and a rejected draw costs microseconds.
  int max_tries = 20000;
  /// The straight insertion must displace both objects of the pair, the lesser volume at least
  /// this fraction of the greater (0: no check). A task whose straight path runs through one
  /// object only leaves the expert no choice to show: with closed seams the funnel then forces
  /// the probe through that object whatever its sensitivity.
  double balance = 0.5;
  /// Leaning (0: no check). The straight insertion is shifted sideways by this many probe radii
  /// towards each object of the pair (perpendicular to the axis, along the SDF gradients at the
  /// edge point). Each shift must displace mostly the object it leans into (at least twice the
  /// other's volume), and the two shifts' total volumes must agree within `lean_symmetry`.
  /// Otherwise leaning into one object costs far more material than leaning into the other, and
  /// an expert who avoids the sensitive object may still deform it more (for example a steep
  /// axis that runs along one face and across the other).
  double lean_shift_radii = 1.5;
  double lean_symmetry = 1.25;  ///< >= 1: largest over smallest total volume of the two leans
  /// Lean payoff (0: no check): the least ratio of two objects' sensitivities a task must tell
  /// apart. With either object of the pair taken as the less sensitive (sensitivity 1, the other
  /// lean_ratio), the cheapest of the funnel's straight insertions (cheapest_insertions()) must
  /// displace at least twice as much of it as of the other. Otherwise the best path under the
  /// truth deforms whichever object the contact's shape gives it (at a rounded contact a path
  /// tilted towards the patch's rim displaces less of both), and the expert's answer says nothing
  /// about the two sensitivities.
  double lean_ratio = 2.0;

  TargetRule target_rule = TargetRule::kAuto;
  /// Targets must lie in this box (m) when set (both rules); they are then drawn uniformly in the
  /// box and kept when their distance from the edge point is in T_range.
  std::optional<Eigen::AlignedBox3d> target_region;
  /// Free rule, scaled to the pair: s = the smaller object's size (the mean edge of its voxel
  /// bounding box, m). T_range = [free_range_min, free_range_max] * s and T_clearance =
  /// free_clearance * s, at least free_clearance_radii probe radii and at most `clearance`.
  /// When false the free rule uses range_min, range_max and clearance as given.
  bool free_scaled = true;
  double free_range_min = 0.4;        ///< fraction of s
  double free_range_max = 1.0;        ///< fraction of s, >= free_range_min
  double free_clearance = 0.2;        ///< fraction of s
  double free_clearance_radii = 4.0;  ///< least T_clearance in probe radii
  /// Free rule: straight insertions along the funnel's edges (shifted by the half-width less a
  /// probe radius, tilted by the half-angle about the target) and every straight insertion of the
  /// funnel that ends within the tolerance (for_each_funnel_insertion) must each displace at
  /// least this fraction of the straight insertion's pair volume (0: no check). Without an
  /// enclosure, a free channel beside a rounded contact would let the expert touch neither
  /// object.
  double free_channel_fraction = 0.25;
};

/// \brief A generated task and how it was found.
struct GeneratedTask {
  engine::DemonstrationTask task;
  Eigen::Vector3d edge_point = Eigen::Vector3d::Zero();  ///< P_edge (m)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< insertion axis, unit, edge -> target
  int tries = 0;                                         ///< targets sampled (1..max_tries)
  int edge_candidates = 0;  ///< cells of the medial seam the edge point was drawn from
  /// V_i (m^3, scene object order) of the straight insertion shifted towards the first and the
  /// second object of the pair (empty when the lean check is off).
  engine::Features lean_first, lean_second;
  /// V_i (m^3) of the cheapest straight insertion of the funnel with the first, and with the
  /// second, object of the pair the less sensitive (empty when the lean payoff check is off).
  engine::Features cheapest_first, cheapest_second;
  TargetRule rule = TargetRule::kCavity;  ///< the rule that found the target (cavity or free)
  double range_min = 0, range_max = 0, clearance = 0;  ///< T_range and T_clearance used (m)
};

/// \brief Whether a task is demonstrable: the straight insertion from its start pose along the
/// start axis until the tip reaches the target.
struct TaskCheck {
  bool start_free = false;       ///< the probe at the start overlaps no material
  bool respects_planes = false;  ///< every pose of the straight insertion keeps to the planes
  bool rigid_free = false;       ///< the straight insertion overlaps no rigid voxel
  bool excludes_others = false;  ///< every voxel of every object but the pair lies further
                                 ///< than the probe radius outside some plane
  bool reaches_target = false;   ///< the insertion's end pose has the tip on the target
  engine::Features features;     ///< V_i of the straight insertion (m^3)
  std::string problem;           ///< the first failed check, "" when all pass
  bool ok() const { return problem.empty(); }
};

/// Checks `task` in `model` (its pair names two objects of the scene). Cylinder probes only.
TaskCheck check_task(const engine::VoxelModel& model, const engine::DemonstrationTask& task);

/// True when every voxel of deformable object `object` lies more than `margin` (m) plus half a
/// cell diagonal outside at least one of `planes`: the probe axis, which the planes keep inside
/// their intersection, cannot come within `margin` of it.
bool planes_exclude_object(const engine::VoxelModel& model, int object,
                           const std::vector<engine::CollisionPlane>& planes, double margin);

/// \brief A task's straight insertion shifted sideways towards either object of its pair.
struct Leans {
  engine::Features first;   ///< V_i (m^3, scene object order) leaning into the pair's first object
  engine::Features second;  ///< V_i leaning into the second
};

/// The straight insertion of `task` (start pose to the tip on the target) shifted by `shift` (m)
/// towards each object of its pair: along the difference of the two objects' SDF gradients at
/// `edge_point` (away from the second object, away from the first), made perpendicular to the
/// axis from `edge_point` to the target. Nothing when that direction is undefined or a shifted
/// insertion overlaps a rigid obstacle.
std::optional<Leans> lean_insertions(const engine::VoxelModel& model,
                                     const engine::DemonstrationTask& task,
                                     const Eigen::Vector3d& edge_point, double shift);

/// Whether each lean displaces at least twice as much of the object it leans into as of the other
/// (objects o1, o2: the pair's first and second), and the two leans' total volumes (V_o1 + V_o2)
/// agree within a factor `symmetry` (>= 1).
bool leans_agree(const Leans& leans, int o1, int o2, double symmetry);

/// \brief The cheapest straight insertions of a task for each object of its pair taken as the
/// less sensitive.
struct CheapestInsertions {
  engine::Features first;   ///< V_i (m^3): the first object at sensitivity 1, the second at `ratio`
  engine::Features second;  ///< V_i (m^3): the second object at 1, the first at `ratio`
  int evaluated = 0;  ///< insertions that respect the planes, miss rigid obstacles, pass the filter
};

/// Whether a planner may take the straight motion of the probe from `start` to `end` of a task,
/// beyond the planes and rigid obstacles task generation checks itself (for example planning's
/// puncture and cut checks: planning::straight_motion_check). Empty: every such motion may be
/// taken.
using InsertionFilter = std::function<bool(const engine::Pose& start, const engine::Pose& end)>;

/// The insertions a planner can take through the funnel of `generated`, each a straight line
/// ending with the tip near the target, at the straight insertion's depth: parallel to the
/// straight insertion with its ends shifted on a square lattice of quarter probe radii, up to
/// 1.5 radii each way (and at most the task's tolerance), and tilted about the target by half and
/// all of funnel_half_angle_deg towards 4 * funnel_sides directions around the axis. Those that
/// respect the task's planes, miss every rigid obstacle and pass `filter` are weighed twice: the
/// pair's first object at sensitivity 1 and the second at `ratio` (> 0), then the other way round
/// (every other object at 1); the cheapest of each is returned (empty features when none passed).
/// Cylinder probes only (throws InputError otherwise).
CheapestInsertions cheapest_insertions(const engine::VoxelModel& model,
                                       const GeneratedTask& generated,
                                       const TaskGenerationSettings& settings, double ratio,
                                       const InsertionFilter& filter = {});

/// Whether each of the two cheapest insertions displaces at least twice as much of the object
/// taken as the less sensitive as of the other (o1, o2: the pair's first and second objects).
bool lean_pays_off(const CheapestInsertions& cheapest, int o1, int o2);

/// The cells (one byte each, 1: reached) a probe axis reaches from the grid's border through
/// cells whose SDF (`sdf`, m) is at least `radius` (m), face to face. The cavity rule's targets
/// must be unreached as well as inside: a hollow whose only ways out are narrower than the probe
/// (cube6's 2 mm seams) is enclosed, a plateau of the SDF open to the outside (the hole of a ring
/// of organs) is not.
std::vector<std::uint8_t> probe_reachable(const engine::Grid3<float>& sdf, double radius);

/// The end of the straight insertion from `start`: the start's orientation, the probe's tip at
/// `target` (m).
engine::Pose insertion_end(const engine::Scene& scene, const engine::Pose& start,
                           const Eigen::Vector3d& target);

/// True when the probe keeps to `task`'s planes at every one of 65 evenly spaced poses of the
/// motion from `start` to `end` (engine::interpolate).
bool insertion_respects_planes(const engine::Scene& scene, const engine::DemonstrationTask& task,
                               const engine::Pose& start, const engine::Pose& end);

/// Calls `visit(start, end)` for each straight insertion of `task`'s funnel that ends within its
/// tolerance, until `visit` returns false: the tip on a square lattice of half probe radii
/// (perpendicular to `axis`, unit) within the tolerance of the target, the probe's axis tilted
/// from `axis` by 0, 1/4, 1/2, 3/4 and all of funnel_half_angle_deg (the tilts in
/// 4 * funnel_sides directions), inserted along its own axis over the distance from the start
/// pose's tip to the target; only insertions that keep to the planes throughout
/// (insertion_respects_planes). Nothing for a probe that is not a cylinder.
void for_each_funnel_insertion(
    const engine::Scene& scene, const engine::DemonstrationTask& task, const Eigen::Vector3d& axis,
    const TaskGenerationSettings& settings,
    const std::function<bool(const engine::Pose& start, const engine::Pose& end)>& visit);

/// The free rule's channel check: straight insertions to the task's target along its funnel's
/// edges (the straight insertion shifted parallel by funnel_half_width less the probe radius, and
/// tilted about the target by funnel_half_angle_deg, each in 2 * funnel_sides directions around
/// `generated.direction`), and every straight insertion of the funnel that ends within the
/// task's tolerance (for_each_funnel_insertion), each displace at least free_channel_fraction of
/// the straight insertion's volume of the pair (insertions through a rigid obstacle are not
/// counted). True when the check is off (fraction 0) or the probe is not a cylinder.
bool free_channel_closed(const engine::VoxelModel& model, const GeneratedTask& generated,
                         const TaskGenerationSettings& settings);

/// \brief Algorithm 2 (GENERATEDEMONSTRATIONTASK) on one voxel model. Holds the inside map, so
/// reuse one generator for several tasks of a scene. Not thread-safe.
class TaskGenerator {
 public:
  /// \param model must outlive the generator. \param filter decides which straight insertions a
  /// planner may take for the lean payoff check (empty: all). Throws InputError naming the scene
  /// file when the scene's probe is not a cylinder or a setting is out of range.
  TaskGenerator(const engine::VoxelModel& model, TaskGenerationSettings settings = {},
                InsertionFilter filter = {});

  /// A task for objects o1 != o2 (indices), drawn with `seed` (the same seed gives the same task):
  /// 1. P_edge: a random cell of the medial surface between o1 and o2 (both object SDFs >= -half
  ///    a cell, |d1 - d2| <= one cell, free or of the pair's own material, so that a seam
  ///    narrower than a cell still has cells) among those with the smallest min(d1, d2) (within
  ///    one cell): the seam.
  /// 2. P_target: random points at a distance in [range_min, range_max] from P_edge (uniform
  ///    direction and distance) until one is in the grid, has environment SDF >= clearance and is
  ///    inside (InsideMap) and enclosed (not probe_reachable from the grid's border), the task
  ///    built on it passes check_task(), and its straight insertion displaces both objects within
  ///    `balance` of each other, and shifted sideways towards either object it displaces mostly
  ///    that one, at totals within `lean_symmetry` of each other, and the cheapest insertions of
  ///    the funnel pass lean_pays_off() for `lean_ratio`.
  /// 3. The insertion axis runs from P_edge to P_target; the start tip lies on it outside the
  ///    material, the start pose's axis along it. Collision planes: `funnel_sides` side planes
  ///    around the axis (half-width funnel_half_width at the target, opening by
  ///    funnel_half_angle_deg towards the start), a cap just past the target (tolerance) and a back
  ///    plane behind the start pose.
  /// 4. The task is returned as its own file reads back (format_task then task_from_json, to a
  ///    fixed point), so a recording of it replays bit for bit; candidates without a fixed point
  ///    are drawn again.
  /// With the free rule step 2 drops "inside" and uses the pair's scaled range and clearance,
  /// and the task must pass free_channel_closed();
  /// with a target region targets are drawn in the region. kAuto runs the cavity rule and, when
  /// it finds nothing, the free rule from the same seed.
  /// Throws InputError naming the scene file and both objects when they have no seam (not
  /// adjacent) or no target passed within max_tries (with the count of each rejection, per rule).
  GeneratedTask generate(int o1, int o2, std::uint64_t seed);

  /// T_range and T_clearance (m) the free rule uses for objects o1, o2.
  struct Limits {
    double range_min = 0, range_max = 0, clearance = 0;
  };
  Limits free_limits(int o1, int o2) const;

  const TaskGenerationSettings& settings() const { return settings_; }

 private:
  // Steps 3 and 4 and every check for one drawn edge point, axis (unit) and target: the task, or
  // nothing with the reason counted in `rejected`.
  std::optional<GeneratedTask> candidate(int o1, int o2, const Eigen::Vector3d& edge,
                                         const Eigen::Vector3d& axis, const Eigen::Vector3d& target,
                                         std::map<std::string, int>& rejected);
  // Step 2 and the candidates under one rule: a task, or nothing with the rejections counted.
  std::optional<GeneratedTask> draw(int o1, int o2, const std::vector<std::size_t>& seam,
                                    TargetRule rule, std::uint64_t seed,
                                    std::map<std::string, int>& rejected);

  const engine::VoxelModel& model_;
  TaskGenerationSettings settings_;
  InsertionFilter filter_;
  InsideMap inside_;
  std::vector<std::uint8_t> reachable_;  // probe_reachable(), computed at the first cavity target
};

}  // namespace sensei::learning
