// Contact between soft bodies and the displaced-material feature (docs/design.md, "Deformable
// simulation"), on scenes of the test's own.

#include <gtest/gtest.h>

#include <algorithm>

#include "sensei/engine/soft_body_simulation.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

// How deep the nodes of object `a` lie inside the deformed material of object `b` (m): the
// largest distance from a node of a inside a tetrahedron of b to b's boundary; 0 when none is.
double deepest_node_inside(const SoftBodySimulation& sim, int a, int b) {
  const std::vector<Eigen::Vector3d> xa = sim.node_positions(a), xb = sim.node_positions(b);
  const TetMesh& mb = sim.rest_mesh(b);
  // Exact distance to a triangle: to its plane when the foot lies inside it, else to its edges.
  auto segment_distance = [](const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                             const Eigen::Vector3d& v) {
    const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    return (p - (u + s * (v - u))).norm();
  };
  auto tri_distance = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& u,
                          const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
    const Eigen::Vector3d n = (v - u).cross(w - u).normalized();
    const Eigen::Vector3d foot = p - n.dot(p - u) * n;
    const bool inside = (v - u).cross(foot - u).dot(n) >= 0 &&
                        (w - v).cross(foot - v).dot(n) >= 0 && (u - w).cross(foot - w).dot(n) >= 0;
    if (inside) return std::abs(n.dot(p - u));
    return std::min(
        {segment_distance(p, u, v), segment_distance(p, v, w), segment_distance(p, w, u)});
  };
  double deepest = 0.0;
  for (const Eigen::Vector3d& p : xa) {
    bool inside = false;
    for (const auto& t : mb.tets) {
      const Eigen::Vector3d &x0 = xb[t[0]], &x1 = xb[t[1]], &x2 = xb[t[2]], &x3 = xb[t[3]];
      auto same_side = [&](const Eigen::Vector3d& q0, const Eigen::Vector3d& q1,
                           const Eigen::Vector3d& q2, const Eigen::Vector3d& q3) {
        const Eigen::Vector3d n = (q1 - q0).cross(q2 - q0);
        return n.dot(q3 - q0) * n.dot(p - q0) > 0;  // strictly inside
      };
      if (same_side(x0, x1, x2, x3) && same_side(x0, x1, x3, x2) && same_side(x0, x2, x3, x1) &&
          same_side(x1, x2, x3, x0)) {
        inside = true;
        break;
      }
    }
    if (!inside) continue;
    double depth = 1e300;
    for (const auto& f : mb.boundary_faces) {
      depth = std::min(depth, tri_distance(p, xb[f[0]], xb[f[1]], xb[f[2]]));
    }
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

// A thin slab A pressed by the probe against a slab B 2 mm behind it, which the probe never
// comes near: A's far face must push B, not pass into it.
nlohmann::json pressed_slabs() {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"] = {testing::box_object("A", {-0.021, 0, 0}, {0.04, 0.3, 0.1}, 0.2),
                  testing::box_object("B", {0.051, 0, 0}, {0.1, 0.3, 0.1}, 0.8)};
  j["objects"][0]["fixed"] = {{{"min", {-0.02, -0.15, -0.05}}, {"max", {0.02, -0.13, 0.05}}},
                              {{"min", {-0.02, 0.13, -0.05}}, {"max", {0.02, 0.15, 0.05}}}};
  j["objects"][1]["fixed"] = {{{"min", {0.04, -0.15, -0.05}}, {"max", {0.05, 0.15, 0.05}}}};
  j["simulation"] = {{"node_spacing", 0.02}, {"probe_speed", 0.2}};
  return j;
}

// A closed box of the test's own (0.6 m hollow, 10 cm faces, 2 mm mitred seams), each face
// pinned over the middle of its inner side. The probe pushes YP's outer face 4 cm in, 5 cm from
// its seam with XP: YP's material at the mitre is pressed into XP's.
nlohmann::json pinned_box() {
  nlohmann::json j = testing::closed_box_json(
      {0.3, 0.3, 0.3}, 0.1, 0.002,
      {{"L", 0.2}, {"L", 0.2}, {"M", 0.4}, {"M", 0.4}, {"H", 0.8}, {"H", 0.8}});
  for (auto& o : j["objects"])
    o["fixed"] = {{{"min", {-0.15, -0.15, -0.05}}, {"max", {0.15, 0.15, -0.03}}}};
  return j;
}

// What a push from `from` to `to` in `steps` steps, then `hold` steps holding it, did to
// objects `pushed` and `neighbour`, checked every `every` steps.
struct PushOutcome {
  double deepest = 0.0;          ///< deepest node of either inside the other (m)
  double neighbour_moved = 0.0;  ///< farthest a node of `neighbour` moved from rest (m)
};
// The probe from `from` to `to` in `steps` steps, then held `hold` steps, checked every
// `every` steps.
struct PushMotion {
  Pose from, to;
  int steps, hold, every;
};
PushOutcome push(const Scene& scene, int pushed, int neighbour, const PushMotion& motion) {
  const Pose& from = motion.from;
  const Pose& to = motion.to;
  const int steps = motion.steps, hold = motion.hold, every = motion.every;
  Scene started = scene;
  started.start = from;
  SoftBodySimulation sim(started);
  const std::vector<Eigen::Vector3d> rest = sim.node_positions(neighbour);
  PushOutcome out;
  for (int i = 1; i <= steps + hold; ++i) {
    sim.step(interpolate(from, to, std::min(1.0, double(i) / steps)));
    if (i % every != 0) continue;
    out.deepest = std::max({out.deepest, deepest_node_inside(sim, pushed, neighbour),
                            deepest_node_inside(sim, neighbour, pushed)});
    const auto x = sim.node_positions(neighbour);
    for (std::size_t n = 0; n < x.size(); ++n)
      out.neighbour_moved = std::max(out.neighbour_moved, (x[n] - rest[n]).norm());
  }
  return out;
}

TEST(SoftBodyContact, FacesPressedTogetherAtAClosedSeamStayOutOfEachOther) {
  const Scene scene = testing::load_scene_json(pinned_box(), "pinned-box.json");
  const double half = 0.3;  // the probe's half length
  const PushOutcome r = push(scene, scene.object_index("YP"), scene.object_index("XP"),
                             {pose_from_axis({0.35, 0.45 + half, 0}, {0, -1, 0}),
                              pose_from_axis({0.35, 0.36 + half, 0}, {0, -1, 0}), 240, 60, 10});
  EXPECT_LE(r.deepest, scene.simulation.contact_margin);
  EXPECT_GT(r.neighbour_moved, 1e-3) << "YP never pressed on XP: the test shows no contact";
}

TEST(SoftBodyContact, ASlabPushedIntoItsNeighbourPushesItInsteadOfPassingIntoIt) {
  const Scene scene = testing::load_scene_json(pressed_slabs(), "pressed-slabs.json");
  const double half = 0.5 * std::get<CylinderProbe>(scene.probe).length;
  // The probe's tip goes from 2 cm before A's outer face (x = -0.041) to 2.6 cm into A.
  const PushOutcome r = push(scene, scene.object_index("A"), scene.object_index("B"),
                             {pose_from_axis({-0.061 - half, 0, 0}, {1, 0, 0}),
                              pose_from_axis({-0.015 - half, 0, 0}, {1, 0, 0}), 120, 30, 5});
  EXPECT_LE(r.deepest, scene.simulation.contact_margin);
  EXPECT_GT(r.neighbour_moved, 1e-3) << "A never pressed on B: the test shows no contact";
}

}  // namespace
}  // namespace sensei::engine
