#pragma once
// Point queries on triangles and tetrahedra for the soft-body simulation's contact, its
// displaced-material feature and its axis depth (internal to the engine's sources).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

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

// The box of triangle abc grown by 1 nm: it holds the point closest_point_on_triangle computes
// (rounding included), so the squared distance from p to the box never exceeds the squared distance
// that function's point gives (a bound that lets a nearest-face search skip faces, same result).
inline Eigen::AlignedBox3d triangle_search_box(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                               const Eigen::Vector3d& c) {
  Eigen::AlignedBox3d box(a);
  box.extend(b);
  box.extend(c);
  box.min().array() -= 1e-9;
  box.max().array() += 1e-9;
  return box;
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

// Closest points of segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection, 5.1.9): the
// parameters s (on p1q1) and t (on p2q2) in [0, 1]; returns the squared distance.
inline double closest_points_of_segments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                         const Eigen::Vector3d& p2, const Eigen::Vector3d& q2,
                                         double& s, double& t) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-300;
  if (a <= kTiny && e <= kTiny) {
    s = t = 0;
    return r.squaredNorm();
  }
  if (a <= kTiny) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + d1 * s - (p2 + d2 * t)).squaredNorm();
}

// Where segment pq crosses triangle abc, its edges and corners included (Moeller and Trumbore's
// ray-triangle test restricted to the segment): `crosses`, and then the crossing's segment
// parameter t and barycentric u, v (on b and c); a segment in the triangle's plane does not cross.
struct SegmentTriangleCrossing {
  bool crosses = false;
  double t = 0, u = 0, v = 0;
};
inline SegmentTriangleCrossing segment_triangle_crossing(const Eigen::Vector3d& p,
                                                         const Eigen::Vector3d& q,
                                                         const Eigen::Vector3d& a,
                                                         const Eigen::Vector3d& b,
                                                         const Eigen::Vector3d& c) {
  SegmentTriangleCrossing r;
  const Eigen::Vector3d e1 = b - a, e2 = c - a, dir = q - p;
  const Eigen::Vector3d h = dir.cross(e2);
  const double det = e1.dot(h);
  if (!(std::abs(det) > 1e-300)) return r;
  const double inv = 1.0 / det;
  const Eigen::Vector3d sv = p - a;
  r.u = inv * sv.dot(h);
  const Eigen::Vector3d qv = sv.cross(e1);
  r.v = inv * dir.dot(qv);
  r.t = inv * e2.dot(qv);
  r.crosses = r.u >= 0 && r.v >= 0 && r.u + r.v <= 1 && r.t >= 0 && r.t <= 1;
  return r;
}

// Whether segment pq passes through triangle abc (segment_triangle_crossing).
inline bool segment_crosses_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                                     const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const Eigen::Vector3d& c) {
  return segment_triangle_crossing(p, q, a, b, c).crosses;
}

// The closest points of a segment and a triangle.
struct SegmentTriangleClosest {
  double distance = 0;          // between the two points (m)
  Eigen::Vector3d on_segment;   // the segment's closest point
  Eigen::Vector3d on_triangle;  // the triangle's
  Eigen::Vector3d weights;      // on_triangle's barycentric weights on a, b, c
  bool crosses = false;         // the segment crosses the triangle (both points the crossing)
};

// The closest points of segment pq and triangle abc.
inline SegmentTriangleClosest segment_triangle_closest(const Eigen::Vector3d& p,
                                                       const Eigen::Vector3d& q,
                                                       const Eigen::Vector3d& a,
                                                       const Eigen::Vector3d& b,
                                                       const Eigen::Vector3d& c) {
  SegmentTriangleClosest r;
  Eigen::Vector3d& on_segment = r.on_segment;
  Eigen::Vector3d& on_triangle = r.on_triangle;
  Eigen::Vector3d& weights = r.weights;
  bool& crosses = r.crosses;
  crosses = false;
  const SegmentTriangleCrossing x = segment_triangle_crossing(p, q, a, b, c);
  if (x.crosses) {
    crosses = true;
    on_segment = on_triangle = p + x.t * (q - p);
    weights = {1 - x.u - x.v, x.u, x.v};
    r.distance = 0.0;
    return r;
  }
  double best = 1e300;
  auto consider_point = [&](const Eigen::Vector3d& x) {
    Eigen::Vector3d w;
    const Eigen::Vector3d y = closest_point_on_triangle(x, a, b, c, &w);
    const double d2 = (x - y).squaredNorm();
    if (d2 < best) best = d2, on_segment = x, on_triangle = y, weights = w;
  };
  consider_point(p);
  consider_point(q);
  const Eigen::Vector3d corner[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const int next = (k + 1) % 3;
    double s = 0, t = 0;
    const double d2 = closest_points_of_segments(p, q, corner[k], corner[next], s, t);
    if (d2 < best) {
      best = d2;
      on_segment = p + s * (q - p);
      on_triangle = corner[k] + t * (corner[next] - corner[k]);
      weights = Eigen::Vector3d::Zero();
      weights[k] = 1 - t;
      weights[next] = t;
    }
  }
  r.distance = std::sqrt(best);
  return r;
}

}  // namespace sensei::engine::detail
