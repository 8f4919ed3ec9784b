#pragma once
// The state of SoftBodySimulation (internal to soft_body_simulation.cpp, its only includer): the
// Bullet soft bodies with their solver scratch, the probe, the collision planes, and the contact
// projections of probe, elements and rigid obstacles.

#include <tbb/parallel_for.h>

#include <BulletSoftBody/btSoftBody.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <sstream>
#include <unordered_set>

#include "sensei/engine/distance_transform.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/probe_rasterizer.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "tet_geometry.hpp"

namespace sensei::engine {
namespace {

using detail::point_triangle_distance;
using detail::tet_contains;

btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
Eigen::Vector3d to_eigen(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

// The velocity `v` of a node the probe pushed along `normal` (unit): its component along the
// push becomes the probe's (`probe_velocity`), its tangential one stays (m/s).
inline btVector3 pushed_velocity(const btVector3& v, const Eigen::Vector3d& normal,
                                 const Eigen::Vector3d& probe_velocity) {
  const Eigen::Vector3d u = to_eigen(v);
  return to_bt(u - u.dot(normal) * normal + probe_velocity.dot(normal) * normal);
}

}  // namespace

// What a simulation never changes (SoftBodyModel, public as an opaque type): the scene and its
// settings, the probe's shape, the rigid obstacles' SDF, and per deformable object its rest mesh,
// rest volumes, lumped node masses and links. Shared read-only by every simulation built on it.
struct SoftBodyModel {
  struct Body {
    TetMesh mesh;
    std::vector<double> rest_volumes;
    std::vector<btScalar> masses;  // lumped, per node; 0 for pinned nodes
    Eigen::AlignedBox3d rest_bounds;
    std::vector<std::pair<int, int>> edges;  // the unique edges of the tets: Bullet's links
    // Its fixed surface: the boundary faces all of whose nodes are pinned (they never move), and
    // their box.
    std::vector<int> fixed_faces;
    Eigen::AlignedBox3d fixed_bounds;
  };
  Scene scene;
  SimulationSettings settings;
  bool cylinder = true;
  double radius = 0, half_length = 0;
  std::vector<Eigen::Vector2d> polygon;
  double probe_reach = 0;  // bounding radius of the probe about its pose
  bool has_rigid = false;
  Grid3<float> rigid_sdf;  // SDF of the rigid obstacles (m), when there are any
  std::vector<Body> bodies;
  // Soft-soft contact: the pairs of bodies whose rest boxes come within a lattice spacing, each
  // with what of either side can take part: per side, its boundary nodes that lie (at rest) in
  // the other's rest box grown by two lattice spacings, and its tetrahedra and boundary faces
  // whose rest boxes meet the other's grown box. Contact further from the other body's rest
  // place than that is not looked for.
  struct ContactSide {
    std::vector<int> nodes, tets, faces;
  };
  struct ContactPair {
    int a = 0, b = 0;
    ContactSide side[2];  // of a, of b
  };
  std::vector<ContactPair> contact_pairs;
  // Displaced material (the simulated feature): the scene's voxel grid and the probe grown by the
  // contact margin, as the contact sees it (a cylinder: radius + margin, its end's apex margin
  // ahead of the tip, so the grown cylinder's centre lies margin / 2 ahead of the pose's).
  GridGeometry feature_grid;
  std::optional<ProbeRasterizer> grown_probe;
  std::vector<std::vector<std::uint32_t>> rest_cells;  // per body: its cells at rest, ascending
};

struct SoftBodySimulation::Impl {
  explicit Impl(std::shared_ptr<const SoftBodyModel> shared) : model(std::move(shared)) {}

  struct Body {
    explicit Body(const SoftBodyModel::Body& rest)
        : mesh(rest.mesh), rest_volumes(rest.rest_volumes), rest_bounds(rest.rest_bounds) {}
    const TetMesh& mesh;  // of the model
    std::unique_ptr<btSoftBody> soft;
    const std::vector<double>& rest_volumes;  // of the model
    const Eigen::AlignedBox3d& rest_bounds;   // of the model
    Eigen::AlignedBox3d bounds;  // of the current node positions (refreshed after each step)
    bool awake = false;
    bool touched = false;  // moved by another body's contact: stepped next step
    bool frozen = false;   // after a blow-up
    // Node positions after the last step (refresh_geometry), and a cache of the tetrahedra's
    // boxes at them: current_tet_boxes recomputes those of tetrahedra whose nodes moved since.
    std::vector<Eigen::Vector3d> positions;
    mutable std::vector<Eigen::AlignedBox3d> tet_boxes;
    mutable bool all_tet_boxes_stale = true;
    mutable std::vector<char> tet_box_stale;
    mutable std::vector<int> stale_tets;
    // The active region (simulation.active_radius > 0, soft_body_active.cpp): per node whether it
    // moves this step; a held node has inverse mass 0 and no velocity. `own_im` are the nodes'
    // own inverse masses; `kicked` marks nodes another body's contact moved since the last step.
    bool region_limited = false;
    bool region_lists_stale = true;
    std::vector<char> active, kicked;
    std::vector<btScalar> own_im;
    std::vector<int> active_nodes;         // the moving nodes, ascending
    std::vector<int> active_links;         // solver link indices with a moving end, in solver order
    std::vector<int> active_tets;          // tetrahedra with a moving node
    std::vector<int> active_tet_nodes;     // the nodes of those tetrahedra, ascending
    std::vector<int> active_faces;         // boundary faces with a moving node, ascending
    std::vector<int> axis_candidates;      // scratch for push_tets_off_axis
    std::vector<unsigned char> axis_side;  // scratch for push_tets_off_axis
    // The link solver's compact copy of Bullet's links (filled after Bullet's first
    // predictMotion has set the rest lengths): end nodes, c0 = (im_a + im_b) / kLST, c1 = rest
    // length squared, and per node the links that end on it (CSR).
    bool solver_ready = false;
    std::vector<int> link_a, link_b;
    std::vector<double> link_c0, link_c1, link_klst;
    std::vector<int> node_link_start, node_links;
    std::vector<double> x, im;  // scratch: node positions (3 per node) and inverse masses
    // Whether x and im hold every node (the held ones too) as it is: after a copy of all nodes,
    // until the active lists change. Then the solver copies in only the moving nodes.
    bool compact_synced = false;
    // The box of the held and pinned nodes (which do not move), set when the active lists are
    // rebuilt: refresh_geometry then reads only the moving nodes.
    Eigen::AlignedBox3d held_bounds;
    // Scratch for the contact of one substep.
    std::vector<int> contact;
    std::vector<btScalar> contact_im;
    std::vector<Eigen::Vector3d> contact_normal;
    std::vector<int> contact_kind;
    // Boundary faces the probe may touch in this substep (collect_probe_faces).
    std::vector<int> probe_faces;
    // Nodes the probe pushed inside the solver's iterations, with the push's direction.
    std::vector<int> pushed;
    std::vector<Eigen::Vector3d> pushed_normal;
  };

  // The link solver (soft_body_solver.cpp). With an active region whose lists are current
  // (`restricted` below), the loops over nodes run over the moving nodes only: a held node has
  // inverse mass 0, no velocity and no force, so Bullet's arithmetic leaves it as it is, and
  // nothing else moves it while it is held. The results are bit for bit those of every node.
  static bool restricted(const Body& body) {
    return body.region_limited && !body.region_lists_stale;
  }
  // Bullet's btSoftBody::predictMotion (3.24) without what Sensei's manual stepping never reads:
  // bounds, node DBVT, clusters, pose, aerodynamics (kLF = kDG = 0: no force). The arithmetic on
  // m_q, m_v and m_x is Bullet's, in Bullet's order, so node states are bit-identical. The first
  // call goes to Bullet itself, which also sets the runtime constants (rest lengths, c0). A held
  // node's m_q is left as it was: only the solve reads it, for the moving nodes.
  static void predict_motion(Body& body, btScalar dt);
  // The compact copy of the links (solver order: waves of links that share no node) once
  // Bullet's first prediction has set their rest lengths and constants.
  static void prepare_solver(Body& body);
  // updateLinkConstants for the links ending on `nodes` only (the others' c0 cannot change).
  static void update_link_constants(Body& body, const std::vector<int>& nodes);
  // Bullet's btSoftBody::solveConstraints (3.24) for a body with links only (no clusters,
  // anchors, contacts, velocity or drift iterations): piterations x PSolve_Links, then
  // v = (x - q) / dt * (1 - kDP). Same arithmetic in the same order, on compact arrays; after
  // each iteration's sweep, `contact(x, im)` projects what it must out of the probe on the
  // compact positions x (3 per node) with inverse masses im (position-based contact, as a
  // constraint of the iterations: the links and the probe settle together within the substep).
  // With `finer` > 1 (a step retaken with `finer` times its substeps), the links' stiffness and
  // the damping per substep are those whose `finer`-fold application equals one of the step's
  // own substeps: k' = 1 - (1 - k)^(1 / finer) (Mueller et al., position-based dynamics, 3.3).
  static void solve_constraints(Body& body,
                                const std::function<void(double* x, const double* im)>& contact,
                                int finer = 1);

  // The undo journal of the current step (soft_body_undo.cpp): what a refused step puts back.
  // begin_undo() saves the small state (probe, step count, every body's flags, the probe's
  // cells); save_body(b) the node state of body b before the step first changes it (called
  // once a step may move it); cells the step adds to a body's displaced material are listed.
  struct SavedBody {
    bool taken = false;
    std::vector<btVector3> x, v;
    std::vector<btScalar> im;
    bool update_constants = false, solver_ready = false;
    Eigen::AlignedBox3d bounds;
    std::vector<Eigen::Vector3d> positions;
    bool region_limited = false, region_lists_stale = true;
    std::vector<char> active, kicked;
    std::vector<btScalar> own_im;
    std::vector<double> link_c0;
  };
  struct SavedFlags {
    bool awake = false, touched = false, frozen = false;
  };
  std::vector<SavedBody> saved_bodies;
  std::vector<SavedFlags> saved_flags;
  std::vector<std::pair<std::size_t, std::size_t>> added_cells;  // (body, cell) this step
  std::vector<std::size_t> saved_probe_cells, saved_held_cells;
  Pose saved_probe;
  int saved_steps = 0;
  void begin_undo();
  void save_body(std::size_t b);
  void undo();
  // Every node at rest (no velocity): the material stopped.
  void stop_material();

  // The model, and references into it under the names the stepping code uses.
  std::shared_ptr<const SoftBodyModel> model;
  const Scene& scene = model->scene;
  const SimulationSettings& settings = model->settings;
  const bool& cylinder = model->cylinder;
  const double& radius = model->radius;
  const double& half_length = model->half_length;
  const std::vector<Eigen::Vector2d>& polygon = model->polygon;
  const double& probe_reach = model->probe_reach;
  const bool& has_rigid = model->has_rigid;
  const Grid3<float>& rigid_sdf = model->rigid_sdf;
  // The state.
  btSoftBodyWorldInfo info;
  std::vector<Body> bodies;
  Pose start;  // where the probe starts (and returns to on reset)
  Pose probe;
  int steps = 0;
  std::vector<CollisionPlane> planes;
  // Displaced material: the cells inside the grown probe now (ascending), and per body the cells
  // it held when the probe entered them.
  std::vector<std::size_t> probe_cells;
  std::vector<std::unordered_set<std::size_t>> displaced_cells;
  std::vector<std::size_t> held_cells;  // per body: how many of its cells its material held

  // The nodes a substep's contact looks at, ascending: with an active region its moving nodes
  // (the held ones have inverse mass 0 and are skipped anyway), else all.
  static int free_node_count(const Body& body) {
    return restricted(body) ? static_cast<int>(body.active_nodes.size())
                            : body.soft->m_nodes.size();
  }
  static int free_node(const Body& body, int k) {
    return restricted(body) ? body.active_nodes[k] : k;
  }

  // Defined in soft_body_active.cpp.
  // Chooses the nodes of an awake `body` that move in the step of the probe from `from` to `to`:
  // those within simulation.active_radius of the probe's axis at either pose, those still moving
  // and those another body's contact moved; the others are held for the step.
  void select_active(Body& body, const Pose& from, const Pose& to) const;
  // Every node of `body` free again (a body going to sleep).
  static void release_all(Body& body);
  // A blow-up of body `b` (a node not finite, or 1 m from its rest bounds), or empty.
  std::string blow_up(std::size_t b) const;
  // The solver's active links and the active tetrahedra, after the active nodes changed.
  static void rebuild_active_lists(Body& body);

  // Defined in soft_body_face_contact.cpp.
  // The boundary faces of `body` with a free node near the probe's core at `pose` (the segment
  // from its tail to its rounded end's centre), into body.probe_faces.
  void collect_probe_faces(Body& body, const Pose& pose, const Eigen::Vector3d& axis) const;
  // Face contact on the compact positions `x` (3 per node) with inverse masses `im`: every face
  // of body.probe_faces closer to the probe's core than radius + margin is moved off it along the
  // shortest way (its nodes by their barycentric share and inverse mass), and a face the core
  // crosses is moved along its inward normal past it. Nodes moved are appended to body.pushed
  // with the push's direction in body.pushed_normal.
  void push_faces_off_probe(Body& body, double* x, const double* im, const Pose& pose,
                            const Eigen::Vector3d& axis, double margin) const;

  // Defined in soft_body_contact.cpp.
  // Copies `body`'s node positions and its bounds from Bullet's nodes (after nodes moved: with
  // an active region only its tetrahedra can have moved).
  static void refresh_geometry(Body& body);
  // The boxes of `body`'s tetrahedra at its positions.
  static const std::vector<Eigen::AlignedBox3d>& current_tet_boxes(const Body& body);
  // The cells of the feature grid inside the grown probe at `pose`, ascending.
  std::vector<std::size_t> grown_probe_cells(const Pose& pose) const;
  // Moves the probe's cells to those at `pose` (before the bodies move to it): each cell it
  // enters is displaced material of every body whose material holds the cell's centre now, and a
  // cell no material holds is displaced material of the body that held it at rest.
  void count_displaced(const Pose& pose);
  // Soft-soft contact after a step, the probe at `pose`: nodes of one body inside
  // another are moved out to its surface (the correction shared with the face's nodes by inverse
  // mass); then the probe and the obstacles, which do not yield, push the bodies moved off them
  // again; in rounds until nothing moves, at most kContactRounds. Bodies moved are stepped at the
  // next step.
  static constexpr int kContactRounds = 4;
  void resolve_body_contacts(const Pose& pose, double margin,
                             const Eigen::Vector3d& probe_velocity);
  // One body of a contact pair and its side of the pair's contact.
  struct ContactParty {
    Body& body;
    const SoftBodyModel::ContactSide& side;
  };
  // What `from`'s nodes may touch of `into` within `region`: from's free nodes there (and their
  // box); into's tetrahedra whose boxes meet it, flat ones too (none when there are no nodes).
  struct ContactCandidates {
    std::vector<int> nodes;
    Eigen::AlignedBox3d node_box;
    std::vector<int> tets;
    std::vector<Eigen::AlignedBox3d> tet_boxes;
  };
  ContactCandidates contact_candidates(const ContactParty& from, const ContactParty& into,
                                       const Eigen::AlignedBox3d& region) const;
  // into's boundary faces (of its side) within a spacing of `node_box`: nodes' nearest surface.
  std::vector<int> contact_faces(const ContactParty& into,
                                 const Eigen::AlignedBox3d& node_box) const;
  // One body's share of a step: the probe from `from` to `to` in `substeps` substeps of `h`
  // seconds, `reach` the box of its two poses.
  struct BodyStep {
    const Pose& from;
    const Pose& to;
    const Eigen::AlignedBox3d& reach;
    int substeps;
    int finer;  // the factor by which the substeps were multiplied (1: the step's own)
    double h, margin;
    const Eigen::Vector3d& probe_velocity;
  };
  // Steps body `b` (awake when the probe is near or it still moves; asleep, it does not move);
  // returns its blow-up problem, empty when none (defined in soft_body_simulation.cpp).
  std::string step_body(std::size_t b, const BodyStep& step);
  // Nodes of `from` (among its side's) inside `into` (among its side's tetrahedra and faces)
  // within `region`, the probe at `pose` (axis its z); returns whether any node moved.
  bool push_nodes_out(const ContactParty& from, const ContactParty& into,
                      const Eigen::AlignedBox3d& region, const Pose& pose,
                      const Eigen::Vector3d& axis);

  // Trilinear interpolation of the rigid SDF between cell centres, and its gradient.
  double rigid_distance(const Eigen::Vector3d& x, Eigen::Vector3d* gradient) const {
    const GridGeometry& g = rigid_sdf.geometry();
    const Eigen::Vector3d f = (x - g.origin()) / g.resolution() - Eigen::Vector3d::Constant(0.5);
    Eigen::Vector3i c;
    Eigen::Vector3d w;
    for (int a = 0; a < 3; ++a) {
      const int n = g.dims()[a];
      const double clamped = std::clamp(f[a], 0.0, std::max(0.0, n - 1.000001));
      c[a] = std::min(static_cast<int>(std::floor(clamped)), std::max(0, n - 2));
      w[a] = n == 1 ? 0.0 : clamped - c[a];
    }
    auto value = [&](int dx, int dy, int dz) {
      const Eigen::Vector3i q =
          (c + Eigen::Vector3i(dx, dy, dz)).cwiseMin(g.dims() - Eigen::Vector3i::Ones());
      return static_cast<double>(rigid_sdf.at(q));
    };
    double v[2][2][2];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) v[i][j][k] = value(i, j, k);
    auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
    auto sample = [&](double tx, double ty, double tz) {
      return lerp(lerp(lerp(v[0][0][0], v[1][0][0], tx), lerp(v[0][1][0], v[1][1][0], tx), ty),
                  lerp(lerp(v[0][0][1], v[1][0][1], tx), lerp(v[0][1][1], v[1][1][1], tx), ty), tz);
    };
    if (gradient != nullptr) {
      const double h = 1e-3;
      *gradient =
          Eigen::Vector3d(sample(w.x() + h, w.y(), w.z()) - sample(w.x() - h, w.y(), w.z()),
                          sample(w.x(), w.y() + h, w.z()) - sample(w.x(), w.y() - h, w.z()),
                          sample(w.x(), w.y(), w.z() + h) - sample(w.x(), w.y(), w.z() - h));
    }
    return sample(w.x(), w.y(), w.z());
  }

  // Pushes the free nodes of `soft` that entered a rigid obstacle back to its surface and stops
  // their motion into it.
  void push_out_of_obstacles(btSoftBody& soft) const {
    for (int n = 0; n < soft.m_nodes.size(); ++n) {
      btSoftBody::Node& node = soft.m_nodes[n];
      if (node.m_im == 0) continue;
      const Eigen::Vector3d x = to_eigen(node.m_x);
      Eigen::Vector3d grad;
      const double dist = rigid_distance(x, &grad);
      if (dist >= 0 || grad.norm() < 1e-12) continue;
      const Eigen::Vector3d nrm = grad.normalized();
      node.m_x = to_bt(x - dist * nrm);
      const Eigen::Vector3d v = to_eigen(node.m_v);
      if (v.dot(nrm) < 0) node.m_v = to_bt(v - v.dot(nrm) * nrm);
    }
  }

  Eigen::AlignedBox3d probe_bounds(const Pose& pose) const {
    Eigen::AlignedBox3d box;
    if (cylinder) {
      const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
      box.extend(pose.position + d * half_length);
      box.extend(pose.position - d * half_length);
      box.min().array() -= radius;
      box.max().array() += radius;
    } else {
      box.extend(pose.position - Eigen::Vector3d::Constant(probe_reach));
      box.extend(pose.position + Eigen::Vector3d::Constant(probe_reach));
      box.min().z() = -1e300;
      box.max().z() = 1e300;
    }
    return box;
  }

  // Contact of a node with the probe at `pose`: none, at the tip (carried) or at the side (it
  // slides). The cylinder's end is rounded, a hemisphere of the probe's radius whose apex is the
  // tip: material in front of the probe is pushed along the sphere's normal, so what lies off
  // the axis slides off to the side as the probe goes on (at a face it dents the face; at a
  // mitred edge it parts the two faces) instead of riding on a flat end for the whole insertion.
  // A node inside the probe grown by `margin` is moved out the shortest way; a node within a
  // second `margin` of it is in contact but stays where it is (so contact does not flicker from
  // substep to substep). `normal` is the push direction.
  enum class Contact { kNone, kTip, kSide };
  static constexpr double kCarryCosine = 0.995;  // within about 6 degrees of the apex
  Contact project(Eigen::Vector3d& x, const Pose& pose, double margin,
                  Eigen::Vector3d& normal) const {
    return project(x, pose, pose.rotation * Eigen::Vector3d::UnitZ(), margin, normal);
  }
  // The same with the probe's axis direction `d` (= pose.rotation * z) computed once by the caller.
  Contact project(Eigen::Vector3d& x, const Pose& pose, const Eigen::Vector3d& d, double margin,
                  Eigen::Vector3d& normal) const {
    if (cylinder) {
      const Eigen::Vector3d w = x - pose.position;
      const double t = w.dot(d);
      const double outer = radius + margin;
      if (t < -half_length || t > half_length + 2 * margin) return Contact::kNone;
      Eigen::Vector3d q = w - t * d;
      const double rho = q.norm();
      if (rho >= outer + margin) return Contact::kNone;
      const double cap = half_length - radius;  // the rounded end's centre, on the axis
      if (t > cap) {
        const Eigen::Vector3d c = pose.position + cap * d;
        const Eigen::Vector3d from_centre = x - c;
        const double distance = from_centre.norm();
        if (distance >= outer + margin) return Contact::kNone;
        normal = distance < 1e-12 ? d : Eigen::Vector3d(from_centre / distance);
        if (distance < outer) x = c + outer * normal;
        // Right ahead of the apex the probe carries the node; elsewhere on the end it slides.
        return normal.dot(d) > kCarryCosine ? Contact::kTip : Contact::kSide;
      }
      const double radial = outer - rho;
      q = rho < 1e-12 ? d.unitOrthogonal() : Eigen::Vector3d(q / rho);  // fixed choice on the axis
      normal = q;
      if (radial > 0) x = pose.position + t * d + outer * q;
      return Contact::kSide;
    }
    return project_planar(x, pose, margin, normal) ? Contact::kSide : Contact::kNone;
  }

  // Defined in soft_body_face_contact.cpp. Moves every tetrahedron of `body` that the probe axis at
  // `pose` passes through off the axis: sideways (away from the axis, towards the tetrahedron's
  // centroid) or, for one ahead of the tip, forwards, by just enough that all its nodes clear the
  // axis by `margin`. Pinned nodes stay. A few passes, since moving one tetrahedron moves its
  // neighbours' shared nodes.
  void push_tets_off_axis(Body& body, const Pose& pose, double margin,
                          const Eigen::Vector3d& probe_velocity) const;

  bool project_planar(Eigen::Vector3d& x, const Pose& pose, double margin,
                      Eigen::Vector3d& normal) const {
    // Planar probe: push out of the polygon in its plane, to the nearest edge.
    const Eigen::Vector3d local3 = pose.inverse_apply(x);
    const Eigen::Vector2d local = local3.head<2>();
    if (!polygon_contains(polygon, local)) return false;
    double best = 1e300;
    Eigen::Vector2d target = local;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Eigen::Vector2d a = polygon[j], b = polygon[i], ab = b - a;
      const double s = std::clamp((local - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector2d c = a + s * ab;
      const double dist = (local - c).norm();
      if (dist < best) {
        best = dist;
        const Eigen::Vector2d out = (c - local).norm() > 1e-12
                                        ? Eigen::Vector2d((c - local).normalized())
                                        : Eigen::Vector2d(-ab.y(), ab.x()).normalized();
        target = c + margin * out;
        normal = pose.rotation * Eigen::Vector3d(out.x(), out.y(), 0.0);
      }
    }
    x = pose.apply(Eigen::Vector3d(target.x(), target.y(), local3.z()));
    return true;
  }
  // The probe's node and element contact after the solve, then the rigid obstacles' (defined in
  // soft_body_simulation.cpp, as is substep).
  void push_off_probe_and_obstacles(Body& body, const Pose& pose, const Eigen::Vector3d& axis,
                                    double margin, const Eigen::Vector3d& probe_velocity);
  // The first object whose fixed surface (SoftBodyModel::Body::fixed_faces) the probe's axis,
  // from its tail to its tip, crosses at `pose`; -1 when none (defined in soft_body_queries.cpp).
  int fixed_surface_crossed(const Pose& pose) const;
  // One substep of an awake body at `pose` (axis its z), with the step's substep length, margin,
  // probe velocity and retake factor.
  void substep(Body& body, const Pose& pose, const Eigen::Vector3d& axis, const BodyStep& step);
};

}  // namespace sensei::engine
