// The probe's face and element contact of SoftBodySimulation (members of its Impl,
// soft_body_impl.hpp): the probe's core against the bodies' boundary faces, and its axis against
// their tetrahedra, so that a probe thinner than the lattice cannot slip between nodes into
// material (docs/design.md, "Deformable simulation").

#include "soft_body_impl.hpp"

namespace sensei::engine {

using detail::segment_triangle_closest;
using detail::SegmentTriangleClosest;

namespace {

// The bounding sphere of triangle abc (centred on its centroid) and how far that centre lies from
// the segment from `tail` along `segment` (m): the face comes no nearer to the segment than
// `centre_distance - radius`.
struct FaceSphere {
  double centre_distance = 0, radius = 0;
};
FaceSphere face_sphere(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& tail, const Eigen::Vector3d& segment) {
  const Eigen::Vector3d centre = (a + b + c) / 3.0;
  const double length2 = segment.squaredNorm();
  const double s = length2 > 0 ? std::clamp((centre - tail).dot(segment) / length2, 0.0, 1.0) : 0.0;
  return {(centre - tail - s * segment).norm(),
          std::sqrt(std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(),
                              (c - centre).squaredNorm()}))};
}

}  // namespace

void SoftBodySimulation::Impl::collect_probe_faces(Body& body, const Pose& pose,
                                                   const Eigen::Vector3d& axis) const {
  body.probe_faces.clear();
  if (!cylinder) return;
  const btSoftBody& soft = *body.soft;
  const Eigen::Vector3d tail = pose.position - half_length * axis;
  const Eigen::Vector3d cap = pose.position + (half_length - radius) * axis;
  // Faces within the probe's radius and margin of its core, and a lattice spacing more for what
  // the solver's sweeps may bring closer during the substep.
  const double reach = radius + settings.contact_margin + settings.node_spacing;
  Eigen::AlignedBox3d core(tail.cwiseMin(cap), tail.cwiseMax(cap));
  core.min().array() -= reach;
  core.max().array() += reach;
  const Eigen::Vector3d segment = cap - tail;
  const auto& faces = body.mesh.boundary_faces;
  // With an active region, a face without a moving node has no free node (held nodes have
  // inverse mass 0): only the active faces can pass the test below.
  const bool only_active = restricted(body);
  const std::size_t count = only_active ? body.active_faces.size() : faces.size();
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t f = only_active ? static_cast<std::size_t>(body.active_faces[k]) : k;
    const auto& tri = faces[f];
    const btSoftBody::Node& n0 = soft.m_nodes[tri[0]];
    const btSoftBody::Node& n1 = soft.m_nodes[tri[1]];
    const btSoftBody::Node& n2 = soft.m_nodes[tri[2]];
    if (!(n0.m_im > 0 || n1.m_im > 0 || n2.m_im > 0)) continue;
    const Eigen::Vector3d a = to_eigen(n0.m_x), b = to_eigen(n1.m_x), c = to_eigen(n2.m_x);
    Eigen::AlignedBox3d box(a);
    box.extend(b);
    box.extend(c);
    if (!box.intersects(core)) continue;
    // The face's bounding sphere against the core segment: a long probe's box holds far more
    // than its neighbourhood.
    const FaceSphere sphere = face_sphere(a, b, c, tail, segment);
    if (sphere.centre_distance <= reach + sphere.radius)
      body.probe_faces.push_back(static_cast<int>(f));
  }
}

void SoftBodySimulation::Impl::push_faces_off_probe(Body& body, double* x, const double* im,
                                                    const Pose& pose, const Eigen::Vector3d& axis,
                                                    double margin) const {
  std::vector<int>& pushed = body.pushed;
  std::vector<Eigen::Vector3d>& pushed_normal = body.pushed_normal;
  const Eigen::Vector3d tail = pose.position - half_length * axis;
  const Eigen::Vector3d cap = pose.position + (half_length - radius) * axis;
  const double outer = radius + margin;
  // A face the core crosses is moved past it only when the core lies at most this far behind
  // the face's plane: deeper, the face is not the one the probe came through.
  const double deepest_fixable = 2 * radius;
  auto at = [&](int n) { return Eigen::Vector3d(x[3 * n], x[3 * n + 1], x[3 * n + 2]); };
  const Eigen::Vector3d core = cap - tail;
  for (int f : body.probe_faces) {
    const auto& tri = body.mesh.boundary_faces[f];
    const Eigen::Vector3d a = at(tri[0]), b = at(tri[1]), c = at(tri[2]);
    // A face whose bounding sphere lies more than `outer` (and 1 um against rounding) from the core
    // neither crosses it nor comes within `outer`: left as the test below would leave it.
    const FaceSphere sphere = face_sphere(a, b, c, tail, core);
    if (sphere.centre_distance > sphere.radius + outer + 1e-6) continue;
    const SegmentTriangleClosest closest = segment_triangle_closest(tail, cap, a, b, c);
    const Eigen::Vector3d& on_core = closest.on_segment;
    const Eigen::Vector3d& on_face = closest.on_triangle;
    const Eigen::Vector3d& w = closest.weights;
    const bool crosses = closest.crosses;
    const double distance = closest.distance;
    if (!crosses && distance >= outer) continue;
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double area2 = n.norm();
    if (!(area2 > 1e-300)) continue;
    n /= area2;                 // outward: boundary faces wind counter-clockwise seen from outside
    Eigen::Vector3d direction;  // the face's motion, into its body
    double amount = 0;
    if (!crosses) {
      const Eigen::Vector3d from_face = on_core - on_face;
      if (!(distance > 1e-12) || n.dot(from_face) <= 0) continue;  // the core is behind it
      direction = -from_face / distance;
      amount = outer - distance;
    } else {
      const double behind = std::max({0.0, -n.dot(tail - a), -n.dot(cap - a)});
      if (behind > deepest_fixable) continue;
      direction = -n;
      amount = behind + outer;
    }
    double denominator = 0;
    for (int k = 0; k < 3; ++k) denominator += w[k] * w[k] * im[tri[k]];
    if (!(denominator > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      const int node = tri[k];
      // Each node's share of the push, at most the push itself: a face touched near one of its
      // nodes moves mainly that node, and a node whose neighbours are held is not thrown
      // further than the push to move the contact point all the way at once.
      const double share = std::min(amount, w[k] * im[node] / denominator * amount);
      if (!(share > 0)) continue;
      double* p = x + 3 * node;
      p[0] += share * direction.x();
      p[1] += share * direction.y();
      p[2] += share * direction.z();
      pushed.push_back(node);
      pushed_normal.push_back(-direction);
    }
  }
}

namespace {

// Per node of `soft` (those of `only`, or all), on which side of `axis_box` grown by `slack` it
// lies per axis, into `side` (bit 2i: below on axis i, bit 2i + 1: above): a tetrahedron's grown
// box misses the axis box exactly when all four of its nodes lie on one side on some axis
// (rounding is monotonic, so the box of the grown coordinates is the grown box). Each node is
// read once instead of once per tetrahedron.
void mark_axis_sides(const btSoftBody& soft, const std::vector<int>* only,
                     const Eigen::AlignedBox3d& axis_box, double slack,
                     std::vector<unsigned char>& side) {
  side.resize(soft.m_nodes.size());
  const int count = only != nullptr ? static_cast<int>(only->size()) : soft.m_nodes.size();
  for (int k = 0; k < count; ++k) {
    const int n = only != nullptr ? (*only)[k] : k;
    const btVector3& x = soft.m_nodes[n].m_x;
    unsigned char code = 0;
    for (int i = 0; i < 3; ++i) {
      if (axis_box.min()[i] > x[i] + slack) code |= 1 << (2 * i);
      if (x[i] - slack > axis_box.max()[i]) code |= 2 << (2 * i);
    }
    side[n] = code;
  }
}

}  // namespace

// Element contact (docs/design.md, "Deformable simulation", contact 4).
void SoftBodySimulation::Impl::push_tets_off_axis(Body& body, const Pose& pose, double margin,
                                                  const Eigen::Vector3d& probe_velocity) const {
  btSoftBody& soft = *body.soft;
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tail = pose.position - d * half_length;
  const Eigen::Vector3d tip = pose.position + d * half_length;
  const Eigen::Vector3d seg = tip - tail;
  const Eigen::AlignedBox3d axis_box(tail.cwiseMin(tip), tail.cwiseMax(tip));
  auto at = [&](int n) { return to_eigen(soft.m_nodes[n].m_x); };
  static constexpr int kFace[4][4] = {{1, 2, 3, 0}, {0, 3, 2, 1}, {0, 1, 3, 2}, {0, 2, 1, 3}};
  // Candidates: tetrahedra near the axis (their box grown by the largest push a pass can make).
  std::vector<int>& candidates = body.axis_candidates;
  candidates.clear();
  const double slack = 2.0 * (radius + margin);
  // Per node, on which side of the axis box grown by the slack it lies; with an active region
  // only its tetrahedra are looked at, so only their nodes are needed.
  std::vector<unsigned char>& side = body.axis_side;
  mark_axis_sides(soft, body.region_limited ? &body.active_tet_nodes : nullptr, axis_box, slack,
                  side);
  auto consider = [&](int t) {
    const auto& tet = body.mesh.tets[t];
    if ((side[tet[0]] & side[tet[1]] & side[tet[2]] & side[tet[3]]) == 0) candidates.push_back(t);
  };
  if (body.region_limited) {  // the axis lies inside the active region
    for (int t : body.active_tets) consider(t);
  } else {
    for (std::size_t t = 0; t < body.mesh.tets.size(); ++t) consider(static_cast<int>(t));
  }
  for (int pass = 0; pass < 3 && !candidates.empty(); ++pass) {
    bool moved = false;
    for (int t : candidates) {
      const auto& tet = body.mesh.tets[t];
      const Eigen::Vector3d x[4] = {at(tet[0]), at(tet[1]), at(tet[2]), at(tet[3])};
      Eigen::AlignedBox3d box;
      for (const auto& v : x) box.extend(v);
      if (!box.intersects(axis_box)) continue;
      // Clip the axis segment s in [0, 1] by the tetrahedron's four faces.
      double lo = 0.0, hi = 1.0;
      for (const auto& f : kFace) {
        Eigen::Vector3d nrm = (x[f[1]] - x[f[0]]).cross(x[f[2]] - x[f[0]]);
        if (nrm.dot(x[f[3]] - x[f[0]]) > 0) nrm = -nrm;  // outward, even if inverted
        const double c0 = nrm.dot(tail - x[f[0]]), c1 = nrm.dot(seg);
        if (std::abs(c1) < 1e-300) {
          if (c0 > 0) hi = -1.0;
          continue;
        }
        const double s_cross = -c0 / c1;
        if (c1 > 0) {
          hi = std::min(hi, s_cross);
        } else {
          lo = std::max(lo, s_cross);
        }
        if (lo > hi) break;
      }
      if (lo > hi) continue;
      const Eigen::Vector3d centroid = 0.25 * (x[0] + x[1] + x[2] + x[3]);
      Eigen::Vector3d push;
      double needed;
      const Eigen::Vector3d cap = tip - radius * d;  // the rounded end's centre
      if ((centroid - cap).dot(d) > 0) {
        // Ahead of the end's centre: away from it, until every node lies beyond the plane that
        // touches the end (grown by the margin) in that direction, which the axis never
        // crosses. Straight ahead that is forwards; off the axis, partly to the side.
        push = centroid - cap;
        push = push.norm() > 1e-12 ? Eigen::Vector3d(push.normalized()) : d;
        needed = 0.0;
        for (const auto& v : x) needed = std::max(needed, radius + margin - (v - cap).dot(push));
      } else {
        const Eigen::Vector3d p = tail + seg * (0.5 * (lo + hi));
        Eigen::Vector3d radial = centroid - p - (centroid - p).dot(d) * d;
        push = radial.norm() > 1e-12 ? Eigen::Vector3d(radial.normalized()) : d.unitOrthogonal();
        needed = 0.0;
        for (const auto& v : x) needed = std::max(needed, margin - (v - p).dot(push));
      }
      if (needed <= 0) continue;
      for (int k = 0; k < 4; ++k) {
        btSoftBody::Node& node = soft.m_nodes[tet[k]];
        if (node.m_im == 0) continue;
        node.m_x = to_bt(x[k] + needed * push);
        node.m_v = pushed_velocity(node.m_v, push, probe_velocity);
      }
      moved = true;
    }
    if (!moved) break;
  }
}

}  // namespace sensei::engine
