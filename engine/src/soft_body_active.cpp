// The active region of SoftBodySimulation (simulation.active_radius): in each step only the nodes
// near the probe, or still moving, move; the rest of an awake body is held where it is for the
// step (docs/design.md, "Deformable simulation"). Members of its Impl (soft_body_impl.hpp).

#include "soft_body_impl.hpp"

namespace sensei::engine {

void SoftBodySimulation::Impl::select_active(Body& body, const Pose& from, const Pose& to) const {
  btSoftBody& soft = *body.soft;
  const int nodes = soft.m_nodes.size();
  if (body.own_im.empty()) {
    body.own_im.resize(nodes);
    for (int n = 0; n < nodes; ++n) body.own_im[n] = soft.m_nodes[n].m_im;
    body.active.assign(nodes, 1);
  }
  if (body.kicked.empty()) body.kicked.assign(nodes, 0);
  const double r = settings.active_radius;
  // Within r of the probe's axis (a polygon probe: of its bounding circle, in the plane), the
  // axis direction `d` of `pose`.
  auto near = [&](const Pose& pose, const Eigen::Vector3d& d, const Eigen::Vector3d& x) {
    if (!cylinder) {
      const Eigen::Vector2d planar = (x - pose.position).head<2>();
      return planar.squaredNorm() <= (r + probe_reach) * (r + probe_reach);
    }
    const Eigen::Vector3d w = x - pose.position;
    const double t = std::clamp(w.dot(d), -half_length, half_length);
    return (w - t * d).squaredNorm() <= r * r;
  };
  // A step that moves the probe further than r: also everything the probe may sweep on the way
  // (within its bounding radius plus r of the centre's path).
  const Eigen::Vector3d a = from.position, ab = to.position - from.position;
  const bool long_move =
      ab.norm() + probe_reach * rotation_distance(from.rotation, to.rotation) > r;
  auto swept = [&](const Eigen::Vector3d& x) {
    const double s =
        ab.squaredNorm() > 0 ? std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (x - a - s * ab).norm() <= r + probe_reach;
  };
  const Eigen::Vector3d from_axis = from.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d to_axis = to.rotation * Eigen::Vector3d::UnitZ();
  std::vector<int> changed;
  for (int n = 0; n < nodes; ++n) {
    if (body.own_im[n] == 0) continue;  // pinned
    btSoftBody::Node& node = soft.m_nodes[n];
    const Eigen::Vector3d x = to_eigen(node.m_x);
    const bool on = body.kicked[n] || node.m_v.length2() > 1e-10 || near(from, from_axis, x) ||
                    near(to, to_axis, x) || (long_move && swept(x));
    if (on == static_cast<bool>(body.active[n])) continue;
    body.active[n] = on;
    node.m_im = on ? body.own_im[n] : 0;
    if (!on) node.m_v.setZero();
    changed.push_back(n);
  }
  std::fill(body.kicked.begin(), body.kicked.end(), 0);
  body.region_limited = true;
  if (changed.empty()) return;
  // Bullet sets the links' constants from the inverse masses on its first prediction; after
  // that, the links ending on a node whose mass changed are updated here.
  if (body.solver_ready) update_link_constants(body, changed);
  body.region_lists_stale = true;
}

void SoftBodySimulation::Impl::release_all(Body& body) {
  if (!body.region_limited) return;
  btSoftBody& soft = *body.soft;
  std::vector<int> changed;
  for (int n = 0; n < soft.m_nodes.size(); ++n) {
    if (body.active[n]) continue;
    body.active[n] = 1;
    soft.m_nodes[n].m_im = body.own_im[n];
    changed.push_back(n);
  }
  if (body.solver_ready && !changed.empty()) update_link_constants(body, changed);
  body.region_limited = false;
  body.region_lists_stale = true;
}

void SoftBodySimulation::Impl::rebuild_active_lists(Body& body) {
  body.active_nodes.clear();
  body.held_bounds.setEmpty();
  for (std::size_t n = 0; n < body.active.size(); ++n) {
    if (body.active[n] && body.own_im[n] != 0) {
      body.active_nodes.push_back(static_cast<int>(n));
    } else {
      body.held_bounds.extend(to_eigen(body.soft->m_nodes[static_cast<int>(n)].m_x));
    }
  }
  // Nodes that stop moving now may have moved since the solver's last copy of them.
  body.compact_synced = false;
  body.active_links.clear();
  for (std::size_t l = 0; l < body.link_a.size(); ++l) {
    if (body.active[body.link_a[l]] || body.active[body.link_b[l]])
      body.active_links.push_back(static_cast<int>(l));
  }
  body.active_tets.clear();
  std::vector<char> in_active_tet(body.active.size(), 0);
  for (std::size_t t = 0; t < body.mesh.tets.size(); ++t) {
    const auto& q = body.mesh.tets[t];
    if (body.active[q[0]] || body.active[q[1]] || body.active[q[2]] || body.active[q[3]]) {
      body.active_tets.push_back(static_cast<int>(t));
      for (int n : q) in_active_tet[n] = 1;
    }
  }
  body.active_tet_nodes.clear();
  for (std::size_t n = 0; n < in_active_tet.size(); ++n)
    if (in_active_tet[n]) body.active_tet_nodes.push_back(static_cast<int>(n));
  body.active_faces.clear();
  for (std::size_t f = 0; f < body.mesh.boundary_faces.size(); ++f) {
    const auto& tri = body.mesh.boundary_faces[f];
    if (body.active[tri[0]] || body.active[tri[1]] || body.active[tri[2]])
      body.active_faces.push_back(static_cast<int>(f));
  }
  body.region_lists_stale = false;
}

}  // namespace sensei::engine
