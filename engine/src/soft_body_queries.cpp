// What a SoftBodySimulation reports about its state, and simulate_path.

#include "sensei/engine/soft_body_simulation.hpp"

#include "sensei/engine/voxelizer.hpp"
#include "soft_body_impl.hpp"

namespace sensei::engine {
namespace {

// The samples s = first..last of p(s) = a + (b - a) * (s / (samples - 1)) that may lie in `box`
// (first > last: none). The exact interval of the segment's parameter in the box, widened by
// 1e-9 of the segment against rounding; whether a sample lies in the box is still tested.
std::pair<int, int> samples_in_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int samples,
                                   const Eigen::AlignedBox3d& box) {
  double lo = 0, hi = 1;
  for (int i = 0; i < 3; ++i) {
    const double d = b[i] - a[i];
    if (d == 0) {  // the samples' coordinate is a's
      if (a[i] < box.min()[i] || a[i] > box.max()[i]) return {1, 0};
      continue;
    }
    double t0 = (box.min()[i] - a[i]) / d, t1 = (box.max()[i] - a[i]) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);  // a NaN bound leaves the interval as it is
    hi = std::min(hi, t1);
  }
  lo -= 1e-9;
  hi += 1e-9;
  if (!(lo <= hi)) return {1, 0};
  const double last = samples - 1;
  return {static_cast<int>(std::floor(std::max(0.0, lo) * last)),
          static_cast<int>(std::ceil(std::min(1.0, hi) * last))};
}

}  // namespace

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

int SoftBodySimulation::Impl::fixed_surface_crossed(const Pose& pose) const {
  if (!cylinder) return -1;
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tail = pose.position - half_length * d;
  const Eigen::Vector3d tip = pose.position + half_length * d;
  Eigen::AlignedBox3d axis_box(tail);
  axis_box.extend(tip);
  for (std::size_t b = 0; b < model->bodies.size(); ++b) {
    const SoftBodyModel::Body& body = model->bodies[b];
    if (body.fixed_faces.empty() || !body.fixed_bounds.intersects(axis_box)) continue;
    const std::vector<Eigen::Vector3d>& x = body.mesh.nodes;  // fixed nodes never move
    for (int f : body.fixed_faces) {
      const auto& tri = body.mesh.boundary_faces[f];
      if (detail::segment_crosses_triangle(tail, tip, x[tri[0]], x[tri[1]], x[tri[2]]))
        return static_cast<int>(b);
    }
  }
  return -1;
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
    // At the probe's own pose, with an active region at least two lattice spacings wide, a
    // tetrahedron holding a point of the axis has a moving node (its nodes lie within a spacing
    // or so of the point): only those need looking at.
    const bool only_active = body.region_limited && !body.region_lists_stale &&
                             m.settings.active_radius >= 2 * m.settings.node_spacing &&
                             pose.position == m.probe.position &&
                             pose.rotation.coeffs() == m.probe.rotation.coeffs();
    const std::size_t count = only_active ? body.active_tets.size() : body.mesh.tets.size();
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t t = only_active ? static_cast<std::size_t>(body.active_tets[k]) : k;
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
    // The boundary faces' boxes, once a sample lies inside: the nearest-face search skips a face
    // whose box lies no nearer than the nearest face so far (the same minimum). It starts from
    // the face nearest to the previous inside sample.
    std::vector<Eigen::AlignedBox3d> face_boxes;
    std::size_t previous_nearest = 0;
    // Which samples lie in material: each candidate tests only the samples its box may hold.
    std::vector<Eigen::Vector3d> points(samples);
    for (int s = 0; s < samples; ++s) points[s] = a + (b - a) * (double(s) / (samples - 1));
    std::vector<char> inside(samples, 0);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const auto [first, last] = samples_in_box(a, b, samples, boxes[c]);
      const auto& q = body.mesh.tets[candidates[c]];
      for (int s = first; s <= last; ++s) {
        if (inside[s] || !boxes[c].contains(points[s])) continue;
        if (tet_contains(points[s], x[q[0]], x[q[1]], x[q[2]], x[q[3]])) inside[s] = 1;
      }
    }
    for (int s = 0; s < samples; ++s) {
      if (!inside[s]) continue;
      const Eigen::Vector3d& p = points[s];
      const auto& faces = body.mesh.boundary_faces;
      if (face_boxes.empty()) {
        face_boxes.reserve(faces.size());
        for (const auto& f : faces)
          face_boxes.push_back(detail::triangle_search_box(x[f[0]], x[f[1]], x[f[2]]));
      }
      double depth = 1e300;
      if (!faces.empty()) {
        const auto& first = faces[previous_nearest];
        depth = point_triangle_distance(p, x[first[0]], x[first[1]], x[first[2]]);
      }
      for (std::size_t k = 0; k < faces.size(); ++k) {
        if (face_boxes[k].squaredExteriorDistance(p) >= depth * depth) continue;
        const auto& f = faces[k];
        const double distance = point_triangle_distance(p, x[f[0]], x[f[1]], x[f[2]]);
        if (distance < depth) {
          depth = distance;
          previous_nearest = k;
        }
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

void StepWarnings::add(const StepReport& report) {
  if (!report.problem.empty())
    lines_.push_back("step " + std::to_string(report.step) + ": " + report.problem);
  if (report.refused) ++refused_steps_;
  if (report.finer_substeps > 1) ++finer_steps_;
  if (report.refused && report.refused_object >= 0) {
    const auto object = static_cast<std::size_t>(report.refused_object);
    if (!refused_[object]) {
      refused_[object] = 1;
      std::ostringstream s;
      if (report.refused_through_fixed) {
        s << "step " << report.step
          << ": refused: the motion would take the probe through the fixed surface of \""
          << scene_->objects[object].name
          << "\" (pinned material cannot make way); the probe was held";
      } else {
        s << "step " << report.step << ": refused: the motion would take the probe axis "
          << report.refused_depth << " m into \"" << scene_->objects[object].name
          << "\" (the material did not make way); the probe was held";
      }
      lines_.push_back(s.str());
    }
  }
  if (!report.pass_through) return;
  ++pass_through_steps_;
  const auto object = static_cast<std::size_t>(report.axis_object);
  if (warned_[object]) return;
  warned_[object] = 1;
  std::ostringstream s;
  s << "step " << report.step << ": pass-through: the probe axis is " << report.axis_depth
    << " m inside \"" << scene_->objects[object].name << "\" (more than the probe radius)";
  lines_.push_back(s.str());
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
  if (poses.empty()) return SimulatedPath{};
  SoftBodySimulation sim(model, poses.front());
  return simulate_path(sim, poses, on_step);
}

SimulatedPath simulate_path(
    SoftBodySimulation& sim, const std::vector<Pose>& poses,
    const std::function<void(const SoftBodySimulation&, const Pose&)>& on_step) {
  SimulatedPath out;
  if (poses.empty()) return out;
  sim.reset(poses.front());
  const Scene& scene = sim.scene();
  const std::size_t n = scene.objects.size();
  SimulatedFeatureTracker tracker(n);
  const double step_length = scene.simulation.probe_speed * scene.simulation.time_step;
  const double lever = std::holds_alternative<CylinderProbe>(scene.probe)
                           ? 0.5 * std::get<CylinderProbe>(scene.probe).length
                           : probe_bounding_radius(scene.probe, 0.0);
  StepWarnings warnings(scene);
  auto after_step = [&](const Pose& pose, const StepReport& report) {
    warnings.add(report);
    tracker.update(sim);
    if (on_step) on_step(sim, pose);
    const int object = report.axis_object;
    const double depth = report.axis_depth;
    if (depth > out.max_axis_depth) {
      out.max_axis_depth = depth;
      out.deepest_object = object;
    }
    out.fastest_node = std::max(out.fastest_node, report.fastest_node);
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
  out.warnings = warnings.lines();
  out.pass_through_steps = warnings.pass_through_steps();
  out.refused_steps = warnings.refused_steps();
  out.finer_steps = warnings.finer_steps();
  out.features = tracker.features();
  out.held_features = sim.held_displaced_volumes();
  out.final_deformation = sim.deformation_volumes();
  out.steps = sim.steps();
  out.simulated_seconds = sim.time();
  out.state_hash = sim.state_hash();
  return out;
}

}  // namespace sensei::engine
