// Where a push's fast nodes come from (docs/results.md, "Why the seam push jumps"): steps a scene's
// simulation along a probe path and prints, for every step whose fastest node moved faster than a
// bound, that node (object, index, rest position) and its motion in the probe's frame (along the
// axis from the tip, m; off the axis, m), and every 20 steps how many nodes lie on the probe's
// shaft (within its radius and margin, plus 0.5 mm, of the axis behind the tip) and the farthest
// any node has moved from its rest position; after the summary line, the path's warnings (one
// "warning:" line each).
//
//   build/tests/bench/physics_trace SCENE.json PATH.csv [SPACING_M [BOUND_M_S]]
//
// SPACING_M replaces the scene's lattice spacing (default: the scene's); BOUND_M_S is the speed
// from which a step is printed (default 1 m/s). Exit 0 after the summary line, 2 on a bad argument
// or input file (one line naming it).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace {

using namespace sensei;

// A positive number from argument `text`, or an InputError naming it.
double positive_argument(const char* text, const char* name) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value > 0))
    throw engine::InputError(name, "",
                             std::string("expected a positive number, got \"") + text + "\"");
  return value;
}

// The probe's frame at `pose`: a point's distance along the axis from the tip (negative behind
// it) and off the axis.
struct ProbeFrame {
  Eigen::Vector3d tip, axis;
  double along(const Eigen::Vector3d& x) const { return (x - tip).dot(axis); }
  double off(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d w = x - tip;
    return (w - w.dot(axis) * axis).norm();
  }
};

int run(int argc, char** argv) {
  if (argc < 3 || argc > 5) {
    std::fprintf(stderr, "usage: physics_trace SCENE.json PATH.csv [SPACING_M [BOUND_M_S]]\n");
    return 2;
  }
  engine::Scene scene = engine::load_scene(argv[1]);
  if (argc > 3) scene.simulation.node_spacing = positive_argument(argv[3], "SPACING_M");
  const double bound = argc > 4 ? positive_argument(argv[4], "BOUND_M_S") : 1.0;
  const engine::ProbePath path = engine::read_path(argv[2]);
  const auto* cylinder = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (cylinder == nullptr)
    throw engine::InputError(argv[1], "probe", "physics_trace follows a cylindrical probe");
  const double shaft = cylinder->radius + scene.simulation.contact_margin + 5e-4;
  const std::size_t objects = scene.objects.size();
  std::vector<std::vector<Eigen::Vector3d>> before(objects);
  int step = 0, printed = 0;
  const engine::SimulatedPath result = engine::simulate_path(
      scene, path.poses, [&](const engine::SoftBodySimulation& sim, const engine::Pose& pose) {
        ProbeFrame frame;
        frame.axis = pose.rotation * Eigen::Vector3d::UnitZ();
        frame.tip = pose.position + 0.5 * cylinder->length * frame.axis;
        double fastest = 0, farthest = 0;
        int object = -1, node = -1, on_shaft = 0;
        Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
        for (std::size_t o = 0; o < objects; ++o) {
          const std::vector<Eigen::Vector3d> now = sim.node_positions(static_cast<int>(o));
          const std::vector<Eigen::Vector3d>& rest = sim.rest_mesh(static_cast<int>(o)).nodes;
          if (before[o].empty()) before[o] = rest;  // every body starts at rest
          for (std::size_t n = 0; n < now.size(); ++n) {
            const double moved = (now[n] - before[o][n]).norm();
            if (moved > fastest) {
              fastest = moved;
              object = static_cast<int>(o);
              node = static_cast<int>(n);
              from = before[o][n];
              to = now[n];
            }
            farthest = std::max(farthest, (now[n] - rest[n]).norm());
            const double along = frame.along(now[n]);
            if (frame.off(now[n]) < shaft && along < 0 && along > -cylinder->length) ++on_shaft;
          }
          before[o] = now;
        }
        const double speed = fastest / scene.simulation.time_step;
        if (speed > bound) {
          const Eigen::Vector3d rest = sim.rest_mesh(object).nodes[node];
          std::printf(
              "step %d: %.2f m/s, %s node %d (rest %.3f %.3f %.3f): along %.3f -> %.3f m, off the "
              "axis %.3f -> %.3f m\n",
              step, speed, scene.objects[object].name.c_str(), node, rest.x(), rest.y(), rest.z(),
              frame.along(from), frame.along(to), frame.off(from), frame.off(to));
          ++printed;
        }
        if (step % 20 == 0)
          std::printf("  step %d: %d nodes on the shaft, farthest from rest %.3f m\n", step,
                      on_shaft, farthest);
        ++step;
      });
  std::printf(
      "%d steps, %d faster than %.2f m/s, fastest %.2f m/s, %d refused; features (1e-6 m^3):", step,
      printed, bound, result.fastest_node, result.refused_steps);
  for (std::size_t o = 0; o < objects; ++o)
    std::printf(" %s %.3f", scene.objects[o].name.c_str(), 1e6 * result.features[o]);
  std::printf("\n");
  for (const auto& w : result.warnings) std::printf("warning: %s\n", w.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "physics_trace: %s\n", e.what());
    return 2;
  }
}
