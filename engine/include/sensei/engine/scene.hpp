#pragma once
/// \file
/// \brief The immutable scene model: deformable objects, rigid obstacles, the probe, bounds and
/// voxel settings. Everything else (voxels, cost, simulation, tasks) is built from a Scene.
///
/// Units: metres, radians, m^3. The file format is `docs/formats.md`, "Scene".

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/mesh.hpp"
#include "sensei/engine/simulation_settings.hpp"

namespace sensei::engine {

/// An axis-aligned box centred on its frame's origin; `size` is the full edge lengths (m).
struct BoxShape {
  Eigen::Vector3d size;
};

/// A closed triangle mesh in its own frame, already in metres: the file's coordinates times the
/// metres per `unit` times `scale` (per axis).
struct MeshShape {
  std::string file;  ///< where it was loaded from
  TriangleMesh mesh;
  std::string unit = "m";                           ///< the unit of the file's coordinates
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< per-axis factor on top of the unit
  std::optional<double> declared_unit;  ///< metres per unit the file states (ignored), if any
};

/// A simple polygon in the local xy-plane extruded along local z over [-height/2, height/2].
struct ExtrudedPolygonShape {
  std::vector<Eigen::Vector2d> vertices;  ///< at least 3, either winding, not self-intersecting
  double height = 0.0;
};

/// \brief A rectangular frustum (truncated pyramid) along local z: the face at z = -height/2
/// measures `bottom` (x by y, m), the face at z = +height/2 measures `top`, and cross-sections
/// between them interpolate linearly. Four such slabs with 45-degree sides close the edges of a
/// hollow cube (mitred seams, seed Sec. 5.1's test environment).
struct FrustumShape {
  Eigen::Vector2d bottom;  ///< full x and y extents at z = -height/2, both > 0
  Eigen::Vector2d top;     ///< full x and y extents at z = +height/2, both > 0
  double height = 0.0;     ///< > 0

  /// The full x and y extents of the cross-section at local height z (|z| <= height/2).
  Eigen::Vector2d extents_at(double z) const {
    const double s = z / height + 0.5;
    return bottom + s * (top - bottom);
  }
};

using Shape = std::variant<BoxShape, MeshShape, ExtrudedPolygonShape, FrustumShape>;

/// The frame a fixed region's box is given in.
enum class RegionFrame {
  kObject,  ///< the shape's own frame (after a mesh's unit and scale, before the object's pose)
  kWorld,   ///< the world: an axis-aligned box in scene coordinates
};

/// A box of material that the simulator pins in place (m, inclusive).
struct FixedRegion {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
  RegionFrame frame = RegionFrame::kObject;
};

/// \brief A deformable object (seed Sec. 3): one deformability D and, when known, one
/// ground-truth sensitivity S for all its material.
struct DeformableObject {
  std::string name;         ///< unique in the scene
  std::string class_label;  ///< e.g. "L", "M", "H"; used to group costs and colour renders
  Shape shape;
  Pose pose;
  double deformability = 1.0;               ///< D in (0, 1]; the seed assumes 1
  std::optional<double> sensitivity;        ///< ground-truth S > 0, absent when unknown
  Eigen::Vector3f color{0.7f, 0.7f, 0.7f};  ///< display colour, RGB in [0, 1]
  std::vector<FixedRegion> fixed;           ///< pinned material for the simulator (may be empty)
};

/// \brief A rigid obstacle: the probe may not overlap it (invalid, not expensive).
struct RigidObstacle {
  std::string name;
  Shape shape;
  Pose pose;
  Eigen::Vector3f color{0.15f, 0.15f, 0.15f};
};

/// The 5DoF probe: a cylinder of `radius` and `length` (m) centred on its pose, axis = local +z,
/// tip at pose * (0, 0, length / 2).
struct CylinderProbe {
  double radius = 0.0;
  double length = 0.0;
};

/// The SE(2) probe: a rigid polygon (local xy, m) extruded over the scene's whole z range,
/// e.g. the seed's L-shaped block (Sec. 5.3). Poses rotate about +z only.
struct PolygonProbe {
  std::vector<Eigen::Vector2d> vertices;
};

using ProbeShape = std::variant<CylinderProbe, PolygonProbe>;

/// How probe poses are parametrised in paths: 5DoF (x, y, z, axis) or SE(2) (x, y, theta).
enum class ProbeKind { kFiveDof, kPlanar };

/// \brief A loaded scene. Built by `load_scene`; never modified afterwards.
struct Scene {
  static constexpr int kFormatVersion = 1;

  std::string name;
  std::string description;
  std::string source_file;        ///< the file it was loaded from ("" when built in code)
  Eigen::AlignedBox3d workspace;  ///< where the probe's centre may go (m)
  double voxel_size = 0.005;      ///< edge of one voxel (m)
  double grid_margin = 0.05;      ///< free margin around all material in the voxel grid (m)
  double adjacency_gap = 0.0;     ///< objects closer than this (m) are adjacent
  ProbeShape probe;
  Pose start;  ///< the probe's start pose
  std::vector<DeformableObject> objects;
  std::vector<RigidObstacle> obstacles;
  SimulationSettings simulation;  ///< the soft-body simulation's settings (defaults if absent)

  ProbeKind probe_kind() const;
  /// Index of the deformable object called `name`, or -1.
  int object_index(const std::string& name) const;
  /// The distinct class labels in order of first appearance.
  std::vector<std::string> class_labels() const;
};

/// The analytic volume of a shape (m^3).
double shape_volume(const Shape& shape);

/// World-space bounding box of a shape placed at `pose`.
Eigen::AlignedBox3d shape_bounds(const Shape& shape, const Pose& pose);

/// True when the local point lies inside the shape (boundary points count as inside for boxes and
/// polygons; meshes use the even-odd rule along +x).
bool shape_contains(const Shape& shape, const Eigen::Vector3d& local_point);

/// The probe's radius of a sphere about its pose origin that contains it (m).
double probe_bounding_radius(const ProbeShape& probe, double z_extent);

/// Signed area of a polygon (m^2): positive when counter-clockwise.
double polygon_area(const std::vector<Eigen::Vector2d>& vertices);
/// True when the point is inside the polygon (even-odd rule).
bool polygon_contains(const std::vector<Eigen::Vector2d>& vertices, const Eigen::Vector2d& p);
/// True when two non-adjacent edges of the polygon cross or touch.
bool polygon_self_intersects(const std::vector<Eigen::Vector2d>& vertices);

}  // namespace sensei::engine
