#pragma once
/// \file
/// \brief What a rendered frame shows: scene bodies (rest or deformed), the probe, the target, the
/// collision planes, camera presets and a HUD overlay (text lines and bars).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/tet_mesh.hpp"

namespace sensei::engine {

/// The surface of a shape at `pose` (boxes: 12 triangles; extruded polygons: caps by ear clipping
/// and side quads; meshes as loaded).
RenderMesh shape_mesh(const Shape& shape, const Pose& pose, const Eigen::Vector4f& color);
/// The boundary faces of a tetrahedral mesh with its nodes at `nodes` (same order as mesh.nodes).
RenderMesh deformed_mesh(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& nodes,
                         const Eigen::Vector4f& color);
/// Every deformable object (in its colour) and obstacle (dark) at rest.
std::vector<RenderMesh> scene_meshes(const Scene& scene);
/// The probe at `pose`: a 24-sided cylinder or the extruded polygon over the workspace's z range.
RenderMesh probe_mesh(const Scene& scene, const Pose& pose);
/// A small octahedral marker (radius m) at `point`, e.g. the target.
RenderMesh marker_mesh(const Eigen::Vector3d& point, double radius, const Eigen::Vector4f& color);
/// A translucent square (half-size m) of a collision plane, centred on its point.
RenderMesh plane_mesh(const CollisionPlane& plane, double half_size, const Eigen::Vector4f& color);

/// Colours the renderer uses for the probe, the target and collision planes.
inline const Eigen::Vector4f kProbeColor{0.85f, 0.12f, 0.12f, 1.0f};
inline const Eigen::Vector4f kTargetColor{0.85f, 0.1f, 0.85f, 1.0f};
inline const Eigen::Vector4f kPlaneColor{0.3f, 0.3f, 0.3f, 0.25f};

/// Camera preset names: "iso" (default for 5DoF scenes), "front", "side", "top" (default for
/// planar scenes).
std::vector<std::string> camera_preset_names();
/// A preset, framing the scene's material; or a free camera "ex,ey,ez:tx,ty,tz" (eye and target,
/// m). Throws InputError naming `flag` for anything else.
Camera make_camera(const Scene& scene, const std::string& spec,
                   const std::string& flag = "--camera");
/// A camera for a task, the live window's default: the "iso" preset's framing of the scene's
/// material (grown to hold the probe's tip at `start` and `target`), seen from whichever of the
/// eight diagonal directions (+-1, +-0.85, +-0.7) points most directly from the material's centre
/// towards that entry point, so that the probe comes in on the near side. Planar scenes: "top".
Camera task_camera(const Scene& scene, const Pose& start, const Eigen::Vector3d& target);
/// The default preset name of a scene.
std::string default_camera(const Scene& scene);

/// \brief One HUD bar: `value` of `full_scale` drawn as a filled bar with `label`.
struct HudBar {
  std::string label;
  double value = 0.0;
  double full_scale = 1.0;
  Eigen::Vector3f color{0.5f, 0.5f, 0.5f};  ///< RGB in [0, 1]
};

/// Draws text lines (top left, on a translucent panel) and bars (bottom left) onto `frame` (BGR).
void draw_hud(cv::Mat& frame, const std::vector<std::string>& lines,
              const std::vector<HudBar>& bars);

}  // namespace sensei::engine
