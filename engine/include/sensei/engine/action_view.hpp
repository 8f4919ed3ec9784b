#pragma once
/// \file
/// \brief Views that frame the action of an insertion: a camera that follows the probe's tip and
/// the region it deforms, a cutaway through the probe's axis so the probe inside the material and
/// the target are visible, surfaces coloured by how far they moved, and the tip's trail.

#include <opencv2/core.hpp>
#include <vector>

#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/tet_mesh.hpp"

namespace sensei::engine {

/// \brief A camera and the cutaway that goes with it.
struct ActionView {
  Camera camera;
  /// Material on the camera's side of this plane (through the tip, containing the probe's axis)
  /// is cut away: RenderMesh::cut for the deformable objects and obstacles.
  Eigen::Vector4f cut{0.0f, 0.0f, 0.0f, 1.0f};
};

/// The view of a probe at `probe` heading for `focus` (m; e.g. the task's target). It frames the
/// tip, `focus` and the 0.3 m of probe behind the tip (where it presses material): it looks at
/// the centre of their bounding box from the side, along the world's up direction made
/// perpendicular to the probe's axis (for a planar scene, straight down), tilted back towards the
/// probe's tail so the tip is seen ahead of it, with the probe's axis pointing up the image. It
/// stands far enough that a sphere of radius max(0.12 m, half the box's diagonal + 0.04 m) fills
/// the `fov_deg` field of view, so it closes in as the tip nears the focus. The cut passes through
/// the tip with its normal towards the camera (no cut for planar scenes, seen from above).
ActionView action_view(const Scene& scene, const Pose& probe, const Eigen::Vector3d& focus,
                       double fov_deg = 40.0);

/// The displacement drawn at full red by displacement_meshes (m): five probe radii for the
/// cylinder, 5 cm for the planar probe.
double displacement_full_scale(const Scene& scene);

/// The boundary of a tetrahedral mesh with its nodes at `nodes`, coloured by displacement: each
/// triangle by the largest distance (m) of its nodes from their rest positions, in 6 steps from
/// `color` (at rest) to red (at `full_scale` m or more, > 0). One RenderMesh per step that has
/// triangles, each with `cut`.
std::vector<RenderMesh> displacement_meshes(const TetMesh& mesh,
                                            const std::vector<Eigen::Vector3d>& nodes,
                                            const Eigen::Vector4f& color, double full_scale,
                                            const Eigen::Vector4f& cut);

/// Draws `points` (m) as a polyline of `thickness` pixels in `bgr` onto `frame` as `camera`
/// sees them (on top of the picture; points behind the camera are skipped).
void draw_trail(cv::Mat& frame, const Camera& camera, const std::vector<Eigen::Vector3d>& points,
                const cv::Scalar& bgr, int thickness = 2);

}  // namespace sensei::engine
