#include "sensei/engine/scene.hpp"

#include <algorithm>
#include <cmath>

namespace sensei::engine {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool segments_touch(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, const Eigen::Vector2d& q1,
                    const Eigen::Vector2d& q2) {
  const double d1 = cross2(q2 - q1, p1 - q1), d2 = cross2(q2 - q1, p2 - q1);
  const double d3 = cross2(p2 - p1, q1 - p1), d4 = cross2(p2 - p1, q2 - p1);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return true;
  }
  auto on_segment = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p,
                       double d) {
    return d == 0 && std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
  };
  return on_segment(q1, q2, p1, d1) || on_segment(q1, q2, p2, d2) || on_segment(p1, p2, q1, d3) ||
         on_segment(p1, p2, q2, d4);
}

// Even-odd test of a local point against a mesh, casting a ray along +x.
bool mesh_contains(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  int crossings = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    // Project on the yz-plane; find barycentric coordinates of (p.y, p.z).
    const double det = (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
    if (det == 0) continue;
    const double u = ((p.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (p.z() - a.z())) / det;
    const double v = ((b.y() - a.y()) * (p.z() - a.z()) - (p.y() - a.y()) * (b.z() - a.z())) / det;
    if (u < 0 || v < 0 || u + v >= 1) continue;
    const double x = a.x() + u * (b.x() - a.x()) + v * (c.x() - a.x());
    if (x > p.x()) ++crossings;
  }
  return (crossings % 2) == 1;
}

}  // namespace

ProbeKind Scene::probe_kind() const {
  return std::holds_alternative<CylinderProbe>(probe) ? ProbeKind::kFiveDof : ProbeKind::kPlanar;
}

int Scene::object_index(const std::string& object_name) const {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].name == object_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> Scene::class_labels() const {
  std::vector<std::string> labels;
  for (const auto& o : objects) {
    if (std::find(labels.begin(), labels.end(), o.class_label) == labels.end()) {
      labels.push_back(o.class_label);
    }
  }
  return labels;
}

double polygon_area(const std::vector<Eigen::Vector2d>& v) {
  double twice = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) twice += cross2(v[i], v[(i + 1) % v.size()]);
  return 0.5 * twice;
}

bool polygon_contains(const std::vector<Eigen::Vector2d>& v, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y() > p.y()) != (v[j].y() > p.y())) {
      const double x =
          v[j].x() + (p.y() - v[j].y()) * (v[i].x() - v[j].x()) / (v[i].y() - v[j].y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool polygon_self_intersects(const std::vector<Eigen::Vector2d>& v) {
  // Edges are binned into a grid of about n cells over the polygon's bounds, and only edges that
  // share a cell are tested: near-linear for outlines whose edges are short against the polygon,
  // where testing every pair took 29 s at 100,000 vertices.
  const std::size_t n = v.size();
  if (n < 4) return false;
  Eigen::AlignedBox2d bounds;
  for (const auto& p : v) bounds.extend(p);
  const int cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(n))));
  const Eigen::Vector2d size = bounds.sizes().cwiseMax(1e-300);
  auto cell_of = [&](double x, double lo, double extent) {
    return std::clamp(static_cast<int>((x - lo) / extent * cells), 0, cells - 1);
  };
  std::vector<std::vector<std::size_t>> bins(static_cast<std::size_t>(cells) * cells);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = v[i];
    const Eigen::Vector2d& b = v[(i + 1) % n];
    const int x0 = cell_of(std::min(a.x(), b.x()), bounds.min().x(), size.x());
    const int x1 = cell_of(std::max(a.x(), b.x()), bounds.min().x(), size.x());
    const int y0 = cell_of(std::min(a.y(), b.y()), bounds.min().y(), size.y());
    const int y1 = cell_of(std::max(a.y(), b.y()), bounds.min().y(), size.y());
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) bins[static_cast<std::size_t>(y) * cells + x].push_back(i);
  }
  for (const auto& bin : bins) {
    for (std::size_t a = 0; a < bin.size(); ++a) {
      for (std::size_t b = a + 1; b < bin.size(); ++b) {
        const std::size_t i = std::min(bin[a], bin[b]), j = std::max(bin[a], bin[b]);
        const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
        if (!adjacent && segments_touch(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n])) return true;
      }
    }
  }
  return false;
}

double shape_volume(const Shape& shape) {
  return std::visit(Overloaded{[](const BoxShape& b) { return b.size.prod(); },
                               [](const MeshShape& m) { return m.mesh.signed_volume(); },
                               [](const ExtrudedPolygonShape& p) {
                                 return std::abs(polygon_area(p.vertices)) * p.height;
                               },
                               [](const FrustumShape& f) {
                                 // the cross-section's area is quadratic in z: Simpson's
                                 // rule (the prismatoid formula) is exact
                                 const Eigen::Vector2d mid = f.extents_at(0.0);
                                 return f.height / 6.0 *
                                        (f.bottom.prod() + f.top.prod() + 4.0 * mid.prod());
                               }},
                    shape);
}

Eigen::AlignedBox3d shape_bounds(const Shape& shape, const Pose& pose) {
  std::vector<Eigen::Vector3d> corners;
  std::visit(Overloaded{[&](const BoxShape& b) {
                          for (int i = 0; i < 8; ++i) {
                            corners.emplace_back((i & 1 ? 0.5 : -0.5) * b.size.x(),
                                                 (i & 2 ? 0.5 : -0.5) * b.size.y(),
                                                 (i & 4 ? 0.5 : -0.5) * b.size.z());
                          }
                        },
                        [&](const MeshShape& m) { corners = m.mesh.vertices; },
                        [&](const ExtrudedPolygonShape& p) {
                          for (const auto& v : p.vertices) {
                            corners.emplace_back(v.x(), v.y(), -0.5 * p.height);
                            corners.emplace_back(v.x(), v.y(), 0.5 * p.height);
                          }
                        },
                        [&](const FrustumShape& f) {
                          for (int i = 0; i < 8; ++i) {
                            const double z = (i & 4 ? 0.5 : -0.5) * f.height;
                            const Eigen::Vector2d e = 0.5 * f.extents_at(z);
                            corners.emplace_back((i & 1 ? 1 : -1) * e.x(), (i & 2 ? 1 : -1) * e.y(),
                                                 z);
                          }
                        }},
             shape);
  Eigen::AlignedBox3d box;
  for (const auto& c : corners) box.extend(pose.apply(c));
  return box;
}

bool shape_contains(const Shape& shape, const Eigen::Vector3d& p) {
  return std::visit(
      Overloaded{[&](const BoxShape& b) { return (p.array().abs() <= 0.5 * b.size.array()).all(); },
                 [&](const MeshShape& m) { return mesh_contains(m.mesh, p); },
                 [&](const ExtrudedPolygonShape& poly) {
                   return std::abs(p.z()) <= 0.5 * poly.height &&
                          polygon_contains(poly.vertices, p.head<2>());
                 },
                 [&](const FrustumShape& f) {
                   if (std::abs(p.z()) > 0.5 * f.height) return false;
                   const Eigen::Vector2d e = 0.5 * f.extents_at(p.z());
                   return std::abs(p.x()) <= e.x() && std::abs(p.y()) <= e.y();
                 }},
      shape);
}

double probe_bounding_radius(const ProbeShape& probe, double z_extent) {
  return std::visit(
      Overloaded{[](const CylinderProbe& c) { return std::hypot(c.radius, 0.5 * c.length); },
                 [&](const PolygonProbe& p) {
                   double r = 0.0;
                   for (const auto& v : p.vertices) r = std::max(r, v.norm());
                   return std::hypot(r, 0.5 * z_extent);
                 }},
      probe);
}

}  // namespace sensei::engine
