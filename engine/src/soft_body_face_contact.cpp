// The probe's face contact of SoftBodySimulation (members of its Impl, soft_body_impl.hpp): the
// probe's core against the bodies' boundary faces, so that a probe thinner than the lattice
// cannot slip between nodes into material (docs/design.md, "Deformable simulation").

#include "soft_body_impl.hpp"

namespace sensei::engine {

using detail::segment_triangle_closest;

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
  const double length2 = segment.squaredNorm();
  const auto& faces = body.mesh.boundary_faces;
  for (std::size_t f = 0; f < faces.size(); ++f) {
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
    const Eigen::Vector3d centre = (a + b + c) / 3.0;
    const double bound = std::sqrt(std::max(
        {(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()}));
    const double s =
        length2 > 0 ? std::clamp((centre - tail).dot(segment) / length2, 0.0, 1.0) : 0.0;
    if ((centre - tail - s * segment).norm() <= reach + bound)
      body.probe_faces.push_back(static_cast<int>(f));
  }
}

void SoftBodySimulation::Impl::push_faces_off_probe(
    Body& body, double* x, const double* im, const Pose& pose, const Eigen::Vector3d& axis,
    double margin, std::vector<int>& pushed, std::vector<Eigen::Vector3d>& pushed_normal) const {
  const Eigen::Vector3d tail = pose.position - half_length * axis;
  const Eigen::Vector3d cap = pose.position + (half_length - radius) * axis;
  const double outer = radius + margin;
  // A face the core crosses is moved past it only when the core lies at most this far behind
  // the face's plane: deeper, the face is not the one the probe came through.
  const double deepest_fixable = 2 * radius;
  auto at = [&](int n) { return Eigen::Vector3d(x[3 * n], x[3 * n + 1], x[3 * n + 2]); };
  for (int f : body.probe_faces) {
    const auto& tri = body.mesh.boundary_faces[f];
    const Eigen::Vector3d a = at(tri[0]), b = at(tri[1]), c = at(tri[2]);
    Eigen::Vector3d on_core, on_face, w;
    bool crosses = false;
    const double distance =
        segment_triangle_closest(tail, cap, a, b, c, on_core, on_face, w, crosses);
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

}  // namespace sensei::engine
