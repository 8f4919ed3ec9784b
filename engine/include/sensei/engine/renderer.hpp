#pragma once
/// \file
/// \brief Offscreen rendering with OSMesa (an OpenGL 3.3 core context on Mesa's llvmpipe): no
/// display and no GPU needed. Frames come back as `cv::Mat` (8-bit BGR, rows top to bottom).
///
/// OSMesa is loaded at run time, so a machine without it gets a RenderError naming the library
/// and the Debian package instead of a binary that does not start.

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace sensei::engine {

/// Rendering could not be set up (no OSMesa, no 3.3 context) or failed.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief A pinhole camera: looks from `eye` at `target`, `up` roughly up, vertical field of view
/// `fov_deg`; near and far planes (m) bound what is drawn.
struct Camera {
  Eigen::Vector3d eye{2, -2, 2};
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_deg = 40.0;
  double near_plane = 0.01;
  double far_plane = 100.0;

  /// Pixel (x right, y down; may lie outside the image) where world point `p` lands in a
  /// `width` x `height` image, and whether it is in front of the camera.
  bool project(const Eigen::Vector3d& p, int width, int height, Eigen::Vector2d* pixel) const;
};

/// \brief Triangles of one colour (RGBA in [0, 1]); drawn flat-shaded, translucent when alpha < 1.
struct RenderMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into positions
  Eigen::Vector4f color{0.7f, 0.7f, 0.7f, 1.0f};
  /// A cutaway (a, b, c, d): only the points p with (a, b, c) . p + d >= 0 (p in m) are drawn.
  /// The default (0, 0, 0, 1) draws everything.
  Eigen::Vector4f cut{0.0f, 0.0f, 0.0f, 1.0f};
};

/// \brief Renders lists of meshes into frames of a fixed size (pixels).
class OffscreenRenderer {
 public:
  /// \param width, height frame size in pixels, each in [16, 4096]
  /// Throws RenderError when OSMesa cannot be loaded (`$SENSEI_OSMESA_LIBRARY` overrides the
  /// library file, default libOSMesa.so.8) or gives no OpenGL 3.3 core context.
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;
  int height() const;
  /// The OpenGL renderer string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string gl_renderer() const;

  /// Draws the opaque meshes, then the translucent ones (alpha < 1) without depth writes, on a
  /// light background; returns the frame (8-bit BGR, width x height). Same input, same pixels.
  cv::Mat render(const std::vector<RenderMesh>& meshes, const Camera& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Triangulates a simple polygon (either winding) by ear clipping; indices into `polygon`.
std::vector<Eigen::Vector3i> triangulate_polygon(const std::vector<Eigen::Vector2d>& polygon);

}  // namespace sensei::engine
