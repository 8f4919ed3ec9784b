#include "sensei/engine/soft_body_simulation.hpp"

#include "sensei/engine/voxelizer.hpp"
#include "soft_body_impl.hpp"

namespace sensei::engine {

// One substep of an awake body with the probe at `pose` (axis its z): Bullet's prediction, probe
// contact before and after the constraint solve, element contact and rigid obstacles.
void SoftBodySimulation::Impl::substep(Body& body, const Pose& pose, const Eigen::Vector3d& axis,
                                       const BodyStep& step) {
  const double h = step.h, margin = step.margin;
  const Eigen::Vector3d& probe_velocity = step.probe_velocity;
  btSoftBody& soft = *body.soft;
  const btVector3 node_velocity = to_bt(probe_velocity);
  std::vector<int>& contact = body.contact;             // nodes held by the probe during the solve
  std::vector<btScalar>& contact_im = body.contact_im;  // their inverse masses, restored after
  std::vector<Eigen::Vector3d>& contact_normal = body.contact_normal;
  std::vector<int>& contact_kind = body.contact_kind;
  Eigen::Vector3d normal;
  predict_motion(body, static_cast<btScalar>(h));
  if (!body.solver_ready) prepare_solver(body);
  if (body.region_limited && body.region_lists_stale) rebuild_active_lists(body);
  // Contact before the solve: nodes in contact go to the probe's surface and are held there
  // (inverse mass 0) while the links relax around them, so the solver cannot pull them back
  // into the probe.
  contact.clear();
  contact_im.clear();
  contact_normal.clear();
  contact_kind.clear();
  const int free_nodes = free_node_count(body);
  for (int k = 0; k < free_nodes; ++k) {
    const int n = free_node(body, k);
    btSoftBody::Node& node = soft.m_nodes[n];
    if (node.m_im == 0) continue;  // pinned or held
    Eigen::Vector3d x = to_eigen(node.m_x);
    const Contact kind = project(x, pose, axis, margin, normal);
    if (kind == Contact::kNone) continue;
    node.m_x = to_bt(x);
    contact.push_back(n);
    contact_im.push_back(node.m_im);
    contact_normal.push_back(normal);
    contact_kind.push_back(static_cast<int>(kind));
    node.m_im = 0;
  }
  // Only the links ending on contact nodes change their constants (Bullet's
  // updateLinkConstants recomputes all, to the same values for the others).
  if (!contact.empty()) update_link_constants(body, contact);
  // Contact inside the iterations: a free node a link sweep pulled into the probe goes back to
  // its surface before the next sweep. Pushed only after the solve, such nodes left their links
  // stretched, and the next solve pulled them back in, faster each substep: on a 2.5 cm lattice
  // links reached 12 rest lengths and nodes 59 m/s, and the coarse 5 cm lattice let the seam's
  // neighbour follow the probe (its feature 85 % above the fine lattices').
  std::vector<int>& pushed = body.pushed;
  std::vector<Eigen::Vector3d>& pushed_normal = body.pushed_normal;
  pushed.clear();
  pushed_normal.clear();
  collect_probe_faces(body, pose, axis);
  solve_constraints(
      body,
      [&](double* x, const double* im) {
        for (int k = 0; k < free_nodes; ++k) {
          const int n = free_node(body, k);
          if (im[n] == 0) continue;  // pinned, held by the probe, or outside the active region
          double* p = x + 3 * n;
          Eigen::Vector3d position(p[0], p[1], p[2]);
          const Eigen::Vector3d before = position;
          if (project(position, pose, axis, margin, normal) == Contact::kNone || position == before)
            continue;
          p[0] = position.x();
          p[1] = position.y();
          p[2] = position.z();
          pushed.push_back(n);
          pushed_normal.push_back(normal);
        }
        push_faces_off_probe(body, x, im, pose, axis, margin);
      },
      step.finer);
  // A node pushed inside the iterations moves with the probe along the push and slides across
  // it (the last push of a node decides), as at the probe after the solve.
  for (std::size_t c = 0; c < pushed.size(); ++c) {
    btSoftBody::Node& node = soft.m_nodes[pushed[c]];
    node.m_v = pushed_velocity(node.m_v, pushed_normal[c], probe_velocity);
  }
  // The probe carries what its tip pushes; along its side, material slides freely.
  for (std::size_t c = 0; c < contact.size(); ++c) {
    btSoftBody::Node& node = soft.m_nodes[contact[c]];
    node.m_im = contact_im[c];
    if (contact_kind[c] == static_cast<int>(Contact::kTip)) {
      node.m_v = node_velocity;
    } else {
      node.m_v = pushed_velocity(node.m_v, contact_normal[c], probe_velocity);
    }
  }
  if (!contact.empty()) update_link_constants(body, contact);
  // Contact after the solve: neighbours the links pulled in are pushed out as well.
  push_off_probe_and_obstacles(body, pose, axis, margin, probe_velocity);
}

void SoftBodySimulation::Impl::push_off_probe_and_obstacles(Body& body, const Pose& pose,
                                                            const Eigen::Vector3d& axis,
                                                            double margin,
                                                            const Eigen::Vector3d& probe_velocity) {
  btSoftBody& soft = *body.soft;
  Eigen::Vector3d normal;
  const int free_nodes = free_node_count(body);
  for (int k = 0; k < free_nodes; ++k) {
    const int n = free_node(body, k);
    btSoftBody::Node& node = soft.m_nodes[n];
    if (node.m_im == 0) continue;
    Eigen::Vector3d x = to_eigen(node.m_x);
    const Eigen::Vector3d before = x;
    if (project(x, pose, axis, margin, normal) != Contact::kNone && x != before) {
      node.m_x = to_bt(x);
      node.m_v = pushed_velocity(node.m_v, normal, probe_velocity);
    }
  }
  // Face contact on what the node contact left (and on what another body's contact pressed in).
  if (cylinder && body.solver_ready) {
    collect_probe_faces(body, pose, axis);
    if (!body.probe_faces.empty()) {
      double* x = body.x.data();
      double* im = body.im.data();
      for (int f : body.probe_faces) {
        for (int n : body.mesh.boundary_faces[f]) {
          const btSoftBody::Node& node = soft.m_nodes[n];
          x[3 * n] = node.m_x.x();
          x[3 * n + 1] = node.m_x.y();
          x[3 * n + 2] = node.m_x.z();
          im[n] = node.m_im;
        }
      }
      std::vector<int>& pushed = body.pushed;
      std::vector<Eigen::Vector3d>& pushed_normal = body.pushed_normal;
      pushed.clear();
      pushed_normal.clear();
      for (int pass = 0; pass < 2; ++pass) push_faces_off_probe(body, x, im, pose, axis, margin);
      for (std::size_t c = 0; c < pushed.size(); ++c) {
        btSoftBody::Node& node = soft.m_nodes[pushed[c]];
        const int n = pushed[c];
        node.m_x = btVector3(x[3 * n], x[3 * n + 1], x[3 * n + 2]);
        node.m_v = pushed_velocity(node.m_v, pushed_normal[c], probe_velocity);
      }
    }
  }
  // Element contact: nodes alone miss a probe that fits between them, so every tetrahedron
  // the probe's axis still runs through is moved off it.
  if (cylinder) push_tets_off_axis(body, pose, margin, probe_velocity);
  if (has_rigid) push_out_of_obstacles(soft);
}
SoftBodySimulation::SoftBodySimulation(const Scene& scene)
    : SoftBodySimulation(make_soft_body_model(scene)) {}

SoftBodySimulation::SoftBodySimulation(std::shared_ptr<const SoftBodyModel> model)
    : SoftBodySimulation(model, model ? model->scene.start : Pose{}) {}

SoftBodySimulation::SoftBodySimulation(std::shared_ptr<const SoftBodyModel> model,
                                       const Pose& start) {
  if (model == nullptr) throw std::invalid_argument("SoftBodySimulation: no model");
  impl_ = std::make_unique<Impl>(std::move(model));
  impl_->start = start;
  build_state();
}

// The state of a fresh simulation: every body at rest as a Bullet soft body, the probe at the
// scene's start, no step taken.
void SoftBodySimulation::build_state() {
  Impl& m = *impl_;
  m.info.m_gravity.setZero();
  m.info.air_density = 0;
  // A node may move at most this far per substep from forces (a guard against explosions).
  m.info.m_maxDisplacement = 0.05;
  m.probe = m.start;
  for (std::size_t i = 0; i < m.scene.objects.size(); ++i) {
    const DeformableObject& object = m.scene.objects[i];
    const SoftBodyModel::Body& rest = m.model->bodies[i];
    Impl::Body body(rest);
    const TetMesh& mesh = rest.mesh;
    std::vector<btVector3> positions;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) positions.push_back(to_bt(mesh.nodes[n]));
    body.soft = std::make_unique<btSoftBody>(&m.info, static_cast<int>(positions.size()),
                                             positions.data(), rest.masses.data());
    btSoftBody& soft = *body.soft;
    btSoftBody::Material* material = soft.m_materials[0];
    material->m_kLST = m.settings.stiffness * object.deformability;
    for (const auto& [a, b] : rest.edges) soft.appendLink(a, b, material, false);
    for (const auto& f : mesh.boundary_faces) soft.appendFace(f[0], f[1], f[2], material);
    for (const auto& t : mesh.tets) soft.appendTetra(t[0], t[1], t[2], t[3], material);
    soft.m_cfg.piterations = m.settings.solver_iterations;
    soft.m_cfg.kDP = m.settings.damping;
    soft.m_cfg.collisions = 0;  // Sensei's own probe contact replaces Bullet's
    soft.getCollisionShape()->setMargin(m.settings.contact_margin);
    Impl::refresh_geometry(body);
    m.bodies.push_back(std::move(body));
  }
  // The probe's start: what it holds there is displaced from the outset.
  m.displaced_cells.assign(m.bodies.size(), {});
  m.held_cells.assign(m.bodies.size(), 0);
  m.probe_cells.clear();
  m.count_displaced(m.start);
}

void SoftBodySimulation::reset() {
  reset(impl_->start);
}

// Back to the fresh state in place: every node at its rest position with no velocity or force
// and its own inverse mass (as btSoftBody's constructor sets it), the links' rest lengths and
// constants to be set at the body's first prediction again, the probe at `start`.
void SoftBodySimulation::reset(const Pose& start) {
  Impl& m = *impl_;
  m.start = start;
  m.probe = start;
  m.steps = 0;
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    Impl::Body& body = m.bodies[i];
    const SoftBodyModel::Body& rest = m.model->bodies[i];
    btSoftBody& soft = *body.soft;
    for (int n = 0; n < soft.m_nodes.size(); ++n) {
      btSoftBody::Node& node = soft.m_nodes[n];
      node.m_x = to_bt(rest.mesh.nodes[n]);
      node.m_q = node.m_x;
      node.m_v.setZero();
      node.m_f.setZero();
      node.m_im = rest.masses[n] > 0 ? 1 / rest.masses[n] : 0;
    }
    // As in a fresh state, the body's first prediction sets the links' rest lengths and constants
    // from the nodes as they are then (Bullet's updateConstants), and the solver is set up again
    // from them: a body moved by another's contact before its first step has other rest lengths
    // than one stepped from rest, so keeping the last path's would make a path's result depend on
    // the paths simulated before it.
    soft.m_bUpdateRtCst = true;
    body.solver_ready = false;
    body.compact_synced = false;
    body.awake = body.touched = body.frozen = false;
    body.region_limited = false;
    body.region_lists_stale = true;
    std::fill(body.active.begin(), body.active.end(), 1);
    std::fill(body.kicked.begin(), body.kicked.end(), 0);
    Impl::refresh_geometry(body);
    body.all_tet_boxes_stale = true;
  }
  for (auto& cells : m.displaced_cells) cells.clear();
  std::fill(m.held_cells.begin(), m.held_cells.end(), 0);
  m.probe_cells.clear();
  m.count_displaced(m.start);
}

const std::shared_ptr<const SoftBodyModel>& SoftBodySimulation::model() const {
  return impl_->model;
}

SoftBodySimulation::~SoftBodySimulation() = default;

const Scene& SoftBodySimulation::scene() const {
  return impl_->scene;
}
double SoftBodySimulation::time() const {
  return impl_->steps * impl_->settings.time_step;
}
int SoftBodySimulation::steps() const {
  return impl_->steps;
}
const TetMesh& SoftBodySimulation::rest_mesh(int i) const {
  return impl_->bodies[i].mesh;
}
void SoftBodySimulation::set_collision_planes(std::vector<CollisionPlane> planes) {
  impl_->planes = std::move(planes);
}
const Pose& SoftBodySimulation::probe_pose() const {
  return impl_->probe;
}
std::size_t SoftBodySimulation::node_count(int i) const {
  return impl_->bodies[i].mesh.nodes.size();
}
bool SoftBodySimulation::awake(int i) const {
  return impl_->bodies[i].awake;
}

std::vector<Eigen::Vector3d> SoftBodySimulation::node_positions(int i) const {
  const btSoftBody& soft = *impl_->bodies[i].soft;
  std::vector<Eigen::Vector3d> out;
  out.reserve(soft.m_nodes.size());
  for (int n = 0; n < soft.m_nodes.size(); ++n) out.push_back(to_eigen(soft.m_nodes[n].m_x));
  return out;
}

// Blow-up: a node of body `b` that is not finite, or has run more than 1 m from the body's rest
// bounds; empty when there is none.
std::string SoftBodySimulation::Impl::blow_up(std::size_t b) const {
  const btSoftBody& soft = *bodies[b].soft;
  Eigen::AlignedBox3d allowed = bodies[b].rest_bounds;
  allowed.min().array() -= 1.0;
  allowed.max().array() += 1.0;
  // A held node has not moved since it was last checked.
  const int count = free_node_count(bodies[b]);
  for (int k = 0; k < count; ++k) {
    const int n = free_node(bodies[b], k);
    const Eigen::Vector3d x = to_eigen(soft.m_nodes[n].m_x);
    const Eigen::Vector3d v = to_eigen(soft.m_nodes[n].m_v);
    const bool finite = x.allFinite() && v.allFinite();
    if (finite && allowed.contains(x)) continue;
    return "blow-up: node " + std::to_string(n) + " of \"" + scene.objects[b].name +
           (finite ? "\" ran more than 1 m from its body" : "\" is not finite");
  }
  return {};
}

// A step is taken only if it leaves the probe's axis outside material (at most a probe radius
// in) and every node near its body. Otherwise it is undone and taken again with more substeps
// (kFinerSubstepFactors: the probe moves less between contact projections, so the material has
// more chances to make way, and a solve that diverged at the coarse substeps may not); failing
// those, the motion is refused: the step is undone and taken again with the probe held where it
// was; if the material's own motion still overruns the probe
// (or the solve still diverges), again with the material stopped; failing that, the step is
// undone for good (time passes, nothing moves). The last state taken satisfied both rules, so
// every step ends in a state that does too.
StepReport SoftBodySimulation::step(const Pose& commanded) {
  Impl& m = *impl_;
  const Pose from = m.probe;
  auto acceptable = [](const StepReport& r) {
    return !r.pass_through && r.through_fixed < 0 && r.problem.empty();
  };
  m.begin_undo();
  StepReport report = advance(commanded);
  if (acceptable(report)) return report;
  const StepReport attempted = report;
  // A fixed surface never moves and the probe ends every retake at the same pose: a step through
  // one is refused at once.
  for (const int factor : kFinerSubstepFactors) {
    if (attempted.through_fixed >= 0) break;
    m.undo();
    m.begin_undo();
    report = advance(commanded, factor);
    if (!acceptable(report)) continue;
    report.finer_substeps = factor;
    return report;
  }
  m.undo();
  m.begin_undo();
  report = advance(from);
  if (!acceptable(report)) {
    m.undo();
    m.stop_material();
    m.begin_undo();
    report = advance(from);
    if (!acceptable(report)) {
      m.undo();
      m.stop_material();
      report = StepReport{};
      report.step = m.steps++;
      report.axis_depth = axis_depth(m.probe, &report.axis_object);
    }
  }
  report.refused = report.blocked = true;
  if (!attempted.problem.empty()) {
    report.problem = attempted.problem + " (the step was undone and the probe held)";
    report.object = attempted.object;
  } else if (attempted.through_fixed >= 0 && !attempted.pass_through) {
    report.refused_through_fixed = true;
    report.refused_object = attempted.through_fixed;
  } else {
    report.refused_depth = attempted.axis_depth;
    report.refused_object = attempted.axis_object;
  }
  return report;
}

std::string SoftBodySimulation::Impl::step_body(std::size_t b, const BodyStep& step) {
  const Pose& from = step.from;
  const Pose& probe_pose = step.to;
  const Eigen::AlignedBox3d& reach = step.reach;
  const int substeps = step.substeps;
  const double margin = step.margin;
  Body& body = bodies[b];
  if (body.frozen) {
    body.awake = false;
    return {};
  }
  btSoftBody& soft = *body.soft;
  // Awake when the probe is near, or while the body still moves. A sleeping body's nodes do
  // not move and have zero velocity, so only an awake one needs its speeds read.
  Eigen::AlignedBox3d bounds = body.bounds;
  double max_speed = 0;
  const bool was_awake = body.awake;
  if (was_awake) {  // held and pinned nodes have no velocity
    for (int k = 0, count = free_node_count(body); k < count; ++k)
      max_speed =
          std::max(max_speed, static_cast<double>(soft.m_nodes[free_node(body, k)].m_v.length2()));
  }
  bounds.min().array() -= margin;
  bounds.max().array() += margin;
  body.awake = body.touched || bounds.intersects(reach) || (was_awake && max_speed > 1e-10);
  body.touched = false;
  if (was_awake || body.awake) save_body(b);
  if (!body.awake) {
    if (was_awake) {
      release_all(body);
      for (int n = 0; n < soft.m_nodes.size(); ++n) soft.m_nodes[n].m_v.setZero();
    }
    return {};
  }
  if (settings.active_radius > 0) select_active(body, from, probe_pose);
  for (int s = 1; s <= substeps; ++s) {
    const Pose pose =
        s == substeps ? probe_pose : interpolate(from, probe_pose, double(s) / substeps);
    const Eigen::Vector3d axis = pose.rotation * Eigen::Vector3d::UnitZ();
    substep(body, pose, axis, step);
    // No integrateMotion: it only updates node and face normals, which nothing here reads
    // (no Bullet collision, aerodynamics, pressure or volume force).
  }
  refresh_geometry(body);
  return blow_up(b);
}

StepReport SoftBodySimulation::advance(const Pose& commanded, int finer) {
  Impl& m = *impl_;
  StepReport report;
  report.step = m.steps;
  // The probe's centre cannot leave the workspace (a planar probe's in x and y): a commanded
  // position beyond it stops at its edge. Nor can the probe cross a collision plane: a commanded
  // pose beyond one is cut short.
  Pose target = commanded;
  const Eigen::AlignedBox3d& workspace = m.scene.workspace;
  for (int axis = 0; axis < (m.scene.probe_kind() == ProbeKind::kPlanar ? 2 : 3); ++axis) {
    double& x = target.position[axis];
    x = std::clamp(x, workspace.min()[axis], workspace.max()[axis]);
  }
  const Pose probe_pose = constrain_motion(m.scene.probe, m.probe, target, m.planes);
  report.blocked = probe_pose.position != commanded.position ||
                   !probe_pose.rotation.isApprox(commanded.rotation, 0.0);
  const double dt = m.settings.time_step;
  // Substeps: as configured, or more when the probe moves far in this step, so that it never
  // moves more than half its radius per substep and cannot tunnel through material.
  const double travel = (target.position - m.probe.position).norm() +
                        m.probe_reach * rotation_distance(m.probe.rotation, target.rotation);
  const double max_move = 0.5 * (m.cylinder ? m.radius : 0.1 * m.probe_reach);
  const int substeps =
      finer * std::max(m.settings.substeps, static_cast<int>(std::ceil(travel / max_move)));
  const double h = dt / substeps;
  const Pose from = m.probe;
  const Eigen::Vector3d probe_velocity = (probe_pose.position - from.position) / dt;
  const double margin = m.settings.contact_margin;
  Eigen::AlignedBox3d reach = m.probe_bounds(from);
  reach.extend(m.probe_bounds(probe_pose));

  // The cells the probe enters at this step are displaced material of the bodies holding them
  // before they move.
  m.count_displaced(probe_pose);
  // Bodies step in parallel (they meet only in the contact pass after the step, in pair order);
  // each body's arithmetic is the same whatever the thread count, and problems are reported in
  // body order.
  std::vector<std::string> problems(m.bodies.size());
  const Impl::BodyStep body_step{from,  probe_pose, reach,  substeps,
                                 finer, h,          margin, probe_velocity};
  tbb::parallel_for(std::size_t{0}, m.bodies.size(),
                    [&](std::size_t b) { problems[b] = m.step_body(b, body_step); });
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    if (problems[b].empty()) continue;
    report.problem = problems[b];
    report.object = static_cast<int>(b);
    m.bodies[b].frozen = true;
    break;
  }
  m.resolve_body_contacts(probe_pose, margin, probe_velocity);
  // The contact between bodies moves nodes too, of sleeping bodies among them: a blow-up it
  // causes is reported at this step, not left for the next step's solve to pull back unseen.
  // Only the bodies it moved (`touched`) need the check again; the others were checked above.
  for (std::size_t b = 0; b < m.bodies.size() && report.problem.empty(); ++b) {
    Impl::Body& body = m.bodies[b];
    if (body.frozen || !body.touched) continue;
    report.problem = m.blow_up(b);
    if (report.problem.empty()) continue;
    report.object = static_cast<int>(b);
    body.frozen = true;
  }
  m.probe = probe_pose;
  ++m.steps;
  // What the step did to the material: the axis inside it, and the fastest node.
  if (m.cylinder) {
    report.axis_depth = axis_depth(probe_pose, &report.axis_object);
    report.pass_through = report.axis_object >= 0 && report.axis_depth > m.radius;
    report.through_fixed = m.fixed_surface_crossed(probe_pose);
  }
  // Only a body the undo journal saved can have moved; its saved positions are those before the
  // step.
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const Impl::SavedBody& saved = m.saved_bodies[b];
    if (!saved.taken) continue;
    const std::vector<Eigen::Vector3d>& now = m.bodies[b].positions;
    double fastest = 0;
    for (std::size_t n = 0; n < now.size(); ++n)
      fastest = std::max(fastest, (now[n] - saved.positions[n]).squaredNorm());
    report.fastest_node = std::max(report.fastest_node, std::sqrt(fastest) / dt);
  }
  return report;
}

}  // namespace sensei::engine
