#include "sensei/engine/soft_body_simulation.hpp"

#include "sensei/engine/voxelizer.hpp"
#include "soft_body_impl.hpp"

namespace sensei::engine {
namespace {

// The probe as the contact sees it, grown by `margin` (docs/design.md, "Displaced material"): a
// cylinder of radius + margin whose length reaches margin past the tip (its rounded end is cut
// by grown_probe_cells); a polygon with every edge moved out by `margin` (mitred corners).
ProbeShape grown_probe_shape(const ProbeShape& probe, double margin) {
  if (const auto* c = std::get_if<CylinderProbe>(&probe)) {
    return CylinderProbe{c->radius + margin, c->length + margin};
  }
  const std::vector<Eigen::Vector2d>& v = std::get<PolygonProbe>(probe).vertices;
  const std::size_t n = v.size();
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = v[i];
    const Eigen::Vector2d& b = v[(i + 1) % n];
    area += a.x() * b.y() - b.x() * a.y();
  }
  const double outward = area >= 0 ? 1.0 : -1.0;  // counter-clockwise: the right-hand normal
  auto normal = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d e = (b - a).normalized();
    return Eigen::Vector2d(outward * e.y(), -outward * e.x());
  };
  PolygonProbe grown;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d n1 = normal(v[(i + n - 1) % n], v[i]);
    const Eigen::Vector2d n2 = normal(v[i], v[(i + 1) % n]);
    const double c = std::max(1.0 + n1.dot(n2), 0.1);  // a needle-sharp corner is capped
    grown.vertices.push_back(v[i] + margin * (n1 + n2) / c);
  }
  return grown;
}

Eigen::AlignedBox3d grown_box(Eigen::AlignedBox3d box, double by) {
  box.min().array() -= by;
  box.max().array() += by;
  return box;
}

// What of `body` can touch a body whose rest box is `other` (SoftBodyModel::ContactPair).
SoftBodyModel::ContactSide contact_side(const SoftBodyModel::Body& body,
                                        const Eigen::AlignedBox3d& other, double reach) {
  SoftBodyModel::ContactSide side;
  const Eigen::AlignedBox3d near = grown_box(other, reach);
  const TetMesh& mesh = body.mesh;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
    if (near.contains(mesh.nodes[n])) side.nodes.push_back(static_cast<int>(n));
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 4; ++k) box.extend(mesh.nodes[mesh.tets[t][k]]);
    if (box.intersects(near)) side.tets.push_back(static_cast<int>(t));
  }
  for (std::size_t f = 0; f < mesh.boundary_faces.size(); ++f) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(mesh.nodes[mesh.boundary_faces[f][k]]);
    if (box.intersects(near)) side.faces.push_back(static_cast<int>(f));
  }
  return side;
}

// Soft-soft contact can only happen between bodies whose rest boxes nearly touch.
void add_contact_pairs(SoftBodyModel& m) {
  const double spacing = m.settings.node_spacing;
  for (std::size_t a = 0; a < m.bodies.size(); ++a) {
    const Eigen::AlignedBox3d grown = grown_box(m.bodies[a].rest_bounds, spacing);
    for (std::size_t b = a + 1; b < m.bodies.size(); ++b) {
      if (!grown.intersects(m.bodies[b].rest_bounds)) continue;
      SoftBodyModel::ContactPair pair;
      pair.a = static_cast<int>(a);
      pair.b = static_cast<int>(b);
      pair.side[0] = contact_side(m.bodies[a], m.bodies[b].rest_bounds, 2 * spacing);
      pair.side[1] = contact_side(m.bodies[b], m.bodies[a].rest_bounds, 2 * spacing);
      m.contact_pairs.push_back(std::move(pair));
    }
  }
}

}  // namespace

// One substep of an awake body with the probe at `pose` (axis its z): Bullet's prediction, probe
// contact before and after the constraint solve, element contact and rigid obstacles.
void SoftBodySimulation::Impl::substep(Body& body, const Pose& pose, const Eigen::Vector3d& axis,
                                       double h, double margin,
                                       const Eigen::Vector3d& probe_velocity) {
  btSoftBody& soft = *body.soft;
  const btVector3 node_velocity = to_bt(probe_velocity);
  std::vector<int>& contact = body.contact;             // nodes held by the probe during the solve
  std::vector<btScalar>& contact_im = body.contact_im;  // their inverse masses, restored after
  std::vector<Eigen::Vector3d>& contact_normal = body.contact_normal;
  std::vector<int>& contact_kind = body.contact_kind;
  Eigen::Vector3d normal;
  predict_motion(soft, static_cast<btScalar>(h));
  if (!body.solver_ready) prepare_solver(body);
  if (body.region_limited && body.region_lists_stale) rebuild_active_lists(body);
  // Contact before the solve: nodes in contact go to the probe's surface and are held there
  // (inverse mass 0) while the links relax around them, so the solver cannot pull them back
  // into the probe.
  contact.clear();
  contact_im.clear();
  contact_normal.clear();
  contact_kind.clear();
  for (int n = 0; n < soft.m_nodes.size(); ++n) {
    btSoftBody::Node& node = soft.m_nodes[n];
    if (node.m_im == 0) continue;  // pinned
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
  solve_constraints(body);
  // The probe carries what its tip pushes; along its side, material slides freely.
  for (std::size_t c = 0; c < contact.size(); ++c) {
    btSoftBody::Node& node = soft.m_nodes[contact[c]];
    node.m_im = contact_im[c];
    if (contact_kind[c] == static_cast<int>(Contact::kTip)) {
      node.m_v = node_velocity;
    } else {
      const Eigen::Vector3d v = to_eigen(node.m_v), nrm = contact_normal[c];
      node.m_v = to_bt(v - v.dot(nrm) * nrm + probe_velocity.dot(nrm) * nrm);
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
  for (int n = 0; n < soft.m_nodes.size(); ++n) {
    btSoftBody::Node& node = soft.m_nodes[n];
    if (node.m_im == 0) continue;
    Eigen::Vector3d x = to_eigen(node.m_x);
    const Eigen::Vector3d before = x;
    if (project(x, pose, axis, margin, normal) != Contact::kNone && x != before) {
      node.m_x = to_bt(x);
      const Eigen::Vector3d v = to_eigen(node.m_v);
      node.m_v = to_bt(v - v.dot(normal) * normal + probe_velocity.dot(normal) * normal);
    }
  }
  // Element contact: nodes alone miss a probe that fits between them, so every tetrahedron
  // the probe's axis still runs through is moved off it.
  if (cylinder) push_tets_off_axis(body, pose, margin, probe_velocity);
  if (has_rigid) push_out_of_obstacles(soft);
}

std::shared_ptr<const SoftBodyModel> make_soft_body_model(const Scene& scene) {
  auto model = std::make_shared<SoftBodyModel>();
  SoftBodyModel& m = *model;
  m.scene = scene;
  m.settings = scene.simulation;
  if (const auto* c = std::get_if<CylinderProbe>(&scene.probe)) {
    m.cylinder = true;
    m.radius = c->radius;
    m.half_length = 0.5 * c->length;
    m.probe_reach = probe_bounding_radius(scene.probe, 0.0);
  } else {
    m.cylinder = false;
    m.polygon = std::get<PolygonProbe>(scene.probe).vertices;
    m.probe_reach = probe_bounding_radius(scene.probe, 0.0);
  }

  if (!scene.obstacles.empty()) {
    const VoxelModel voxels(scene);
    std::vector<std::uint8_t> rigid(voxels.grid().cell_count(), 0);
    for (std::size_t c = 0; c < rigid.size(); ++c) {
      rigid[c] = voxels.material_of_owner(voxels.owners()[c]) == Material::kRigid;
    }
    m.rigid_sdf = signed_distance_field(voxels.grid(), rigid);
    m.has_rigid = true;
  }

  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const DeformableObject& object = scene.objects[i];
    SoftBodyModel::Body body;
    body.mesh = tetrahedralize(object.shape, object.pose, m.settings.node_spacing, object.fixed);
    if (body.mesh.tets.empty()) {
      std::ostringstream s;
      s << "\"" << object.name << "\" holds no lattice cube at simulation.node_spacing "
        << m.settings.node_spacing << " m (use a smaller node_spacing)";
      throw InputError(scene.source_file, "objects[" + std::to_string(i) + "]", s.str());
    }
    const TetMesh& mesh = body.mesh;
    // Lumped masses: a quarter of each tetrahedron's mass to each of its nodes; pinned nodes 0.
    body.masses.assign(mesh.nodes.size(), 0.0);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      const double v = mesh.tet_volume(t, mesh.nodes);
      body.rest_volumes.push_back(v);
      for (int k = 0; k < 4; ++k) body.masses[mesh.tets[t][k]] += 0.25 * v * m.settings.density;
    }
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      body.rest_bounds.extend(mesh.nodes[n]);
      if (mesh.fixed[n]) body.masses[n] = 0;
    }
    // All stiffness in Bullet's classic solver comes from links: the unique edges of the tets.
    for (const auto& tet : mesh.tets) {
      for (int a = 0; a < 4; ++a) {
        for (int b = a + 1; b < 4; ++b)
          body.edges.emplace_back(std::min(tet[a], tet[b]), std::max(tet[a], tet[b]));
      }
    }
    std::sort(body.edges.begin(), body.edges.end());
    body.edges.erase(std::unique(body.edges.begin(), body.edges.end()), body.edges.end());
    for (const auto& f : mesh.boundary_faces)
      body.boundary_nodes.insert(body.boundary_nodes.end(), f.begin(), f.end());
    std::sort(body.boundary_nodes.begin(), body.boundary_nodes.end());
    body.boundary_nodes.erase(std::unique(body.boundary_nodes.begin(), body.boundary_nodes.end()),
                              body.boundary_nodes.end());
    m.bodies.push_back(std::move(body));
  }
  add_contact_pairs(m);
  m.feature_grid = voxel_grid_geometry(scene);
  for (const DeformableObject& object : scene.objects)
    m.rest_cells.push_back(voxelize(object.shape, object.pose, m.feature_grid));
  m.grown_probe.emplace(grown_probe_shape(scene.probe, m.settings.contact_margin), m.feature_grid);
  return model;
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
  std::vector<CollisionPlane> planes = std::move(impl_->planes);
  const Pose start = impl_->start;
  impl_ = std::make_unique<Impl>(impl_->model);
  impl_->start = start;
  impl_->planes = std::move(planes);
  build_state();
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

StepReport SoftBodySimulation::step(const Pose& commanded) {
  Impl& m = *impl_;
  StepReport report;
  report.step = m.steps;
  // The probe cannot cross a collision plane: a commanded pose beyond one is cut short.
  const Pose probe_pose = constrain_motion(m.scene.probe, m.probe, commanded, m.planes);
  report.blocked = probe_pose.position != commanded.position ||
                   !probe_pose.rotation.isApprox(commanded.rotation, 0.0);
  const double dt = m.settings.time_step;
  // Substeps: as configured, or more when the probe moves far in this step, so that it never
  // moves more than half its radius per substep and cannot tunnel through material.
  const double travel = (commanded.position - m.probe.position).norm() +
                        m.probe_reach * rotation_distance(m.probe.rotation, commanded.rotation);
  const double max_move = 0.5 * (m.cylinder ? m.radius : 0.1 * m.probe_reach);
  const int substeps =
      std::max(m.settings.substeps, static_cast<int>(std::ceil(travel / max_move)));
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
  auto step_body = [&](std::size_t b) {
    Impl::Body& body = m.bodies[b];
    if (body.frozen) {
      body.awake = false;
      return;
    }
    btSoftBody& soft = *body.soft;
    // Awake when the probe is near, or while the body still moves. A sleeping body's nodes do
    // not move and have zero velocity, so only an awake one needs its speeds read.
    Eigen::AlignedBox3d bounds = body.bounds;
    double max_speed = 0;
    const bool was_awake = body.awake;
    if (was_awake) {
      for (int n = 0; n < soft.m_nodes.size(); ++n)
        max_speed = std::max(max_speed, static_cast<double>(soft.m_nodes[n].m_v.length2()));
    }
    bounds.min().array() -= margin;
    bounds.max().array() += margin;
    body.awake = body.touched || bounds.intersects(reach) || (was_awake && max_speed > 1e-10);
    body.touched = false;
    if (!body.awake) {
      if (was_awake) {
        Impl::release_all(body);
        for (int n = 0; n < soft.m_nodes.size(); ++n) soft.m_nodes[n].m_v.setZero();
      }
      return;
    }
    if (m.settings.active_radius > 0) m.select_active(body, from, probe_pose);
    for (int s = 1; s <= substeps; ++s) {
      const Pose pose =
          s == substeps ? probe_pose : interpolate(from, probe_pose, double(s) / substeps);
      const Eigen::Vector3d axis = pose.rotation * Eigen::Vector3d::UnitZ();
      m.substep(body, pose, axis, h, margin, probe_velocity);
      // No integrateMotion: it only updates node and face normals, which nothing here reads
      // (no Bullet collision, aerodynamics, pressure or volume force).
    }
    Impl::refresh_geometry(body);
    // Blow-up: a node that is not finite, or has run far from the body's rest bounds.
    Eigen::AlignedBox3d allowed = body.rest_bounds;
    allowed.min().array() -= 1.0;
    allowed.max().array() += 1.0;
    std::string& problem = problems[b];
    for (int n = 0; n < soft.m_nodes.size() && problem.empty(); ++n) {
      const Eigen::Vector3d x = to_eigen(soft.m_nodes[n].m_x);
      const Eigen::Vector3d v = to_eigen(soft.m_nodes[n].m_v);
      if (!x.allFinite() || !v.allFinite()) {
        problem = "blow-up: node " + std::to_string(n) + " of \"" + m.scene.objects[b].name +
                  "\" is not finite";
      } else if (!allowed.contains(x)) {
        problem = "blow-up: node " + std::to_string(n) + " of \"" + m.scene.objects[b].name +
                  "\" ran more than 1 m from its body";
      }
    }
  };
  tbb::parallel_for(std::size_t{0}, m.bodies.size(), step_body);
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    if (problems[b].empty()) continue;
    report.problem = problems[b];
    report.object = static_cast<int>(b);
    m.bodies[b].frozen = true;
    break;
  }
  m.resolve_body_contacts(probe_pose, margin, probe_velocity);
  m.probe = probe_pose;
  ++m.steps;
  return report;
}

double SoftBodySimulation::deformation_volume(int i) const {
  const auto& body = impl_->bodies[i];
  std::vector<Eigen::Vector3d> x;
  x.reserve(body.soft->m_nodes.size());
  for (int n = 0; n < body.soft->m_nodes.size(); ++n)
    x.push_back(to_eigen(body.soft->m_nodes[n].m_x));
  double total = 0;
  for (std::size_t t = 0; t < body.mesh.tets.size(); ++t) {
    total += std::abs(body.mesh.tet_volume(t, x) - body.rest_volumes[t]);
  }
  return total;
}

std::vector<double> SoftBodySimulation::deformation_volumes() const {
  std::vector<double> out;
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i)
    out.push_back(deformation_volume(static_cast<int>(i)));
  return out;
}

double SoftBodySimulation::axis_depth(const Pose& pose, int* object) const {
  const Impl& m = *impl_;
  if (object != nullptr) *object = -1;
  if (!m.cylinder) return 0.0;
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a = pose.position - d * m.half_length,
                        b = pose.position + d * m.half_length;
  Eigen::AlignedBox3d axis_box(a.cwiseMin(b), a.cwiseMax(b));
  const int samples =
      std::max(2, static_cast<int>(std::ceil(2 * m.half_length / (0.25 * m.radius))));
  double deepest = 0.0;
  for (std::size_t bi = 0; bi < m.bodies.size(); ++bi) {
    const auto& body = m.bodies[bi];
    if (!body.bounds.intersects(axis_box)) continue;
    const std::vector<Eigen::Vector3d>& x = body.positions;  // current after every step
    const std::vector<Eigen::AlignedBox3d>& tet_boxes = Impl::current_tet_boxes(body);
    // Tetrahedra whose boxes meet the axis segment's box. A sample can lie in a tetrahedron only
    // inside its box: each box, grown by 1 um against rounding, rules out the rest before the
    // exact test. A flat tetrahedron (some face through the fourth node) passes tet_contains'
    // sign test for more points, so it is always tested.
    std::vector<int> candidates;
    std::vector<Eigen::AlignedBox3d> boxes;
    for (std::size_t t = 0; t < body.mesh.tets.size(); ++t) {
      Eigen::AlignedBox3d tb = tet_boxes[t];
      if (!tb.intersects(axis_box)) continue;
      candidates.push_back(static_cast<int>(t));
      const auto& q = body.mesh.tets[t];
      if (detail::tet_is_flat(x[q[0]], x[q[1]], x[q[2]], x[q[3]])) {
        tb = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1e300),
                                 Eigen::Vector3d::Constant(1e300));
      } else {
        tb.min().array() -= 1e-6;
        tb.max().array() += 1e-6;
      }
      boxes.push_back(tb);
    }
    if (candidates.empty()) continue;
    for (int s = 0; s < samples; ++s) {
      const Eigen::Vector3d p = a + (b - a) * (double(s) / (samples - 1));
      bool inside = false;
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (!boxes[c].contains(p)) continue;
        const auto& q = body.mesh.tets[candidates[c]];
        if (tet_contains(p, x[q[0]], x[q[1]], x[q[2]], x[q[3]])) {
          inside = true;
          break;
        }
      }
      if (!inside) continue;
      double depth = 1e300;
      for (const auto& f : body.mesh.boundary_faces) {
        depth = std::min(depth, point_triangle_distance(p, x[f[0]], x[f[1]], x[f[2]]));
      }
      if (depth > deepest) {
        deepest = depth;
        if (object != nullptr) *object = static_cast<int>(bi);
      }
    }
  }
  return deepest;
}

std::uint64_t SoftBodySimulation::state_hash() const {
  std::uint64_t hash = 1469598103934665603ull;
  for (const auto& body : impl_->bodies) {
    for (int n = 0; n < body.soft->m_nodes.size(); ++n) {
      const btVector3& x = body.soft->m_nodes[n].m_x;
      for (int k = 0; k < 3; ++k) {
        double v = x[k];
        std::uint64_t bits;
        std::memcpy(&bits, &v, sizeof bits);
        for (int byte = 0; byte < 8; ++byte) {
          hash ^= (bits >> (8 * byte)) & 0xff;
          hash *= 1099511628211ull;
        }
      }
    }
  }
  return hash;
}

std::vector<double> SoftBodySimulation::displaced_volumes() const {
  const double cell = impl_->model->feature_grid.cell_volume();
  std::vector<double> out;
  out.reserve(impl_->displaced_cells.size());
  for (const auto& cells : impl_->displaced_cells) out.push_back(cell * cells.size());
  return out;
}

std::vector<double> SoftBodySimulation::held_displaced_volumes() const {
  const double cell = impl_->model->feature_grid.cell_volume();
  std::vector<double> out;
  for (std::size_t held : impl_->held_cells) out.push_back(cell * held);
  return out;
}

void SimulatedFeatureTracker::update(const SoftBodySimulation& sim) {
  features_ = sim.displaced_volumes();
}

SimulatedPath simulate_path(
    const Scene& scene, const std::vector<Pose>& poses,
    const std::function<void(const SoftBodySimulation&, const Pose&)>& on_step) {
  if (poses.empty()) return SimulatedPath{};
  return simulate_path(make_soft_body_model(scene), poses, on_step);
}

SimulatedPath simulate_path(
    const std::shared_ptr<const SoftBodyModel>& model, const std::vector<Pose>& poses,
    const std::function<void(const SoftBodySimulation&, const Pose&)>& on_step) {
  SimulatedPath out;
  if (poses.empty()) return out;
  const Scene& scene = model->scene;
  SoftBodySimulation sim(model, poses.front());
  const std::size_t n = scene.objects.size();
  SimulatedFeatureTracker tracker(n);
  std::vector<bool> warned(n, false);
  const double step_length = scene.simulation.probe_speed * scene.simulation.time_step;
  const double lever = std::holds_alternative<CylinderProbe>(scene.probe)
                           ? 0.5 * std::get<CylinderProbe>(scene.probe).length
                           : probe_bounding_radius(scene.probe, 0.0);
  const double pass_through_depth = std::holds_alternative<CylinderProbe>(scene.probe)
                                        ? std::get<CylinderProbe>(scene.probe).radius
                                        : 1e300;
  auto after_step = [&](const Pose& pose, const StepReport& report) {
    if (!report.problem.empty()) {
      out.warnings.push_back("step " + std::to_string(report.step) + ": " + report.problem);
    }
    tracker.update(sim);
    if (on_step) on_step(sim, pose);
    int object = -1;
    const double depth = sim.axis_depth(pose, &object);
    if (depth > out.max_axis_depth) {
      out.max_axis_depth = depth;
      out.deepest_object = object;
    }
    if (object >= 0 && depth > pass_through_depth && !warned[object]) {
      warned[object] = true;
      std::ostringstream s;
      s << "step " << report.step << ": pass-through: the probe axis is " << depth << " m inside \""
        << scene.objects[object].name << "\" (more than the probe radius)";
      out.warnings.push_back(s.str());
    }
  };
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const Pose& a = poses[k - 1];
    const Pose& b = poses[k];
    const double travel =
        (b.position - a.position).norm() + lever * rotation_distance(a.rotation, b.rotation);
    const int steps = std::max(1, static_cast<int>(std::ceil(travel / step_length)));
    for (int i = 1; i <= steps; ++i) {
      const Pose pose = i == steps ? b : interpolate(a, b, double(i) / steps);
      after_step(pose, sim.step(pose));
    }
  }
  if (poses.size() == 1) after_step(poses.front(), sim.step(poses.front()));
  out.features = tracker.features();
  out.held_features = sim.held_displaced_volumes();
  out.final_deformation = sim.deformation_volumes();
  out.steps = sim.steps();
  out.simulated_seconds = sim.time();
  out.state_hash = sim.state_hash();
  return out;
}

}  // namespace sensei::engine
