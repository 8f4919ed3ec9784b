#pragma once
// Point queries on triangles and tetrahedra for the soft-body simulation's contact, its
// displaced-material feature and its axis depth (internal to the engine's sources).

#include <Eigen/Core>

namespace sensei::engine::detail {

// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5), with
// its barycentric weights on a, b, c in `weights` when given.
inline Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                                 Eigen::Vector3d* weights = nullptr) {
  Eigen::Vector3d w_unused;
  Eigen::Vector3d& w = weights != nullptr ? *weights : w_unused;
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    w = {1, 0, 0};
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    w = {0, 1, 0};
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    w = {1 - v, v, 0};
    return a + ab * v;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    w = {0, 0, 1};
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double v = d2 / (d2 - d6);
    w = {1 - v, 0, v};
    return a + ac * v;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double v = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    w = {0, 1 - v, v};
    return b + (c - b) * v;
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, u = vc * denom;
  w = {1 - v - u, v, u};
  return a + ab * v + ac * u;
}

inline double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (p - closest_point_on_triangle(p, a, b, c)).norm();
}

// Whether p lies in tetrahedron abcd (either orientation; points on a face count as inside).
inline bool tet_contains(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d) {
  auto side = [&](const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                  const Eigen::Vector3d& x3) {
    const Eigen::Vector3d n = (x1 - x0).cross(x2 - x0);
    return n.dot(x3 - x0) * n.dot(p - x0) >= 0;
  };
  return side(a, b, c, d) && side(a, b, d, c) && side(a, c, d, b) && side(b, c, d, a);
}

// Whether the tetrahedron abcd has no volume (some face through the fourth node): the side test
// of tet_contains then passes for points off it.
inline bool tet_is_flat(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1,
                        const Eigen::Vector3d& x2, const Eigen::Vector3d& x3) {
  return (x1 - x0).cross(x2 - x0).dot(x3 - x0) == 0 || (x1 - x0).cross(x3 - x0).dot(x2 - x0) == 0 ||
         (x2 - x0).cross(x3 - x0).dot(x1 - x0) == 0 || (x2 - x1).cross(x3 - x1).dot(x0 - x1) == 0;
}

}  // namespace sensei::engine::detail
