#include "sensei/engine/voxel_model.hpp"

#include <cmath>
#include <sstream>

#include "sensei/engine/distance_transform.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/voxelizer.hpp"

namespace sensei::engine {
namespace {

// Large enough for fine scenes, small enough that owners + SDF stay within a few GiB.
constexpr double kMaxCells = 400e6;
// The memory the grids of a scene reach (bytes per cell): one owner byte, the environment's
// float distance field, one per object (task generation builds them pair by pair, and keeps
// them), and while a field is built two byte masks and two float transforms. Measured:
// `tasks generate` on the 6-object cube at 49.8 M cells peaks at 1.3 GB (26 bytes per cell with
// two object fields).
constexpr double kGridBytesPerCellFixed = 1 + 4 + (1 + 1 + 4 + 4);
constexpr double kGridBytesPerObject = 4;
constexpr double kMaxGridBytes = 8.0 * (1ull << 30);

}  // namespace

GridGeometry voxel_grid_geometry(const Scene& scene) {
  Eigen::AlignedBox3d material;
  for (const auto& o : scene.objects) material.extend(shape_bounds(o.shape, o.pose));
  for (const auto& o : scene.obstacles) material.extend(shape_bounds(o.shape, o.pose));
  const double r = scene.voxel_size;
  const Eigen::Vector3d lo = material.min().array() - scene.grid_margin;
  const Eigen::Vector3d hi = material.max().array() + scene.grid_margin;
  Eigen::Vector3d origin = (lo / r).array().floor() * r;
  Eigen::Vector3d cells = ((hi - origin) / r).array().ceil();
  if (scene.probe_kind() == ProbeKind::kPlanar) {
    // A planar scene is one slab: the probe spans all of it, so no margin above or below.
    origin.z() = scene.workspace.min().z();
    cells.z() = std::max(1.0, std::round(scene.workspace.sizes().z() / r));
  }
  if (cells.prod() > kMaxCells) {
    std::ostringstream s;
    s << "the voxel grid would have " << cells.prod() << " cells (limit " << kMaxCells
      << "); use a larger voxel_size";
    throw InputError(scene.source_file, "voxel_size", s.str());
  }
  const double bytes =
      cells.prod() *
      (kGridBytesPerCellFixed + kGridBytesPerObject * static_cast<double>(scene.objects.size()));
  if (bytes > kMaxGridBytes) {
    std::ostringstream s;
    s.precision(3);
    s << "the voxel grid would have " << cells.prod() << " cells, whose distance fields need "
      << bytes / (1ull << 30) << " GiB (limit " << kMaxGridBytes / (1ull << 30)
      << " GiB); use a larger voxel_size";
    throw InputError(scene.source_file, "voxel_size", s.str());
  }
  return GridGeometry(origin, r, cells.cast<int>());
}

VoxelModel::VoxelModel(const Scene& scene) : scene_(scene), owners_(voxel_grid_geometry(scene), 0) {
  const GridGeometry& g = owners_.geometry();
  const std::size_t n = scene_.objects.size();
  owner_deformability_.fill(0.0);
  owner_deformability_[0] = 1.0;
  for (std::size_t i = 0; i < n; ++i) owner_deformability_[i + 1] = scene_.objects[i].deformability;

  auto add_body = [&](const Shape& shape, const Pose& pose, std::uint8_t owner,
                      const std::string& field, const std::string& name) {
    BodyVoxels body;
    body.cells = voxelize(shape, pose, g);
    body.cell_volume = g.cell_volume();
    if (body.cells.empty()) {
      std::ostringstream s;
      s << "\"" << name << "\" fills no voxel at voxel_size " << scene_.voxel_size
        << " m (thinner than a voxel, or outside the grid)";
      throw InputError(scene_.source_file, field, s.str());
    }
    std::size_t clashes = 0;
    std::uint8_t other = 0;
    body.box.min = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
    body.box.max = Eigen::Vector3i::Constant(-1);
    for (std::uint32_t c : body.cells) {
      if (owners_[c] != 0) {
        ++clashes;
        other = owners_[c];
      }
      owners_[c] = owner;
      const Eigen::Vector3i xyz = g.coordinates(c);
      body.box.min = body.box.min.cwiseMin(xyz);
      body.box.max = body.box.max.cwiseMax(xyz);
    }
    if (clashes > 0) {
      const std::string other_name =
          other <= n ? scene_.objects[other - 1].name : scene_.obstacles[other - n - 1].name;
      throw InputError(scene_.source_file, field,
                       "\"" + name + "\" overlaps \"" + other_name + "\" in " +
                           std::to_string(clashes) + " voxels (bodies must not overlap)");
    }
    bodies_.push_back(std::move(body));
  };
  for (std::size_t i = 0; i < n; ++i) {
    add_body(scene_.objects[i].shape, scene_.objects[i].pose, static_cast<std::uint8_t>(i + 1),
             "objects[" + std::to_string(i) + "]", scene_.objects[i].name);
  }
  for (std::size_t j = 0; j < scene_.obstacles.size(); ++j) {
    add_body(scene_.obstacles[j].shape, scene_.obstacles[j].pose,
             static_cast<std::uint8_t>(n + 1 + j), "obstacles[" + std::to_string(j) + "]",
             scene_.obstacles[j].name);
  }

  object_sdfs_.resize(n);
}

const std::vector<AdjacentPair>& VoxelModel::adjacency() const {
  std::call_once(adjacency_once_, [this] { compute_adjacency(); });
  return adjacency_;
}

std::optional<double> VoxelModel::sensitivity_at(std::size_t cell) const {
  const std::uint8_t owner = owners_[cell];
  if (owner == 0) return 0.0;
  const int object = object_of_owner(owner);
  if (object < 0) return std::nullopt;  // rigid material has no sensitivity: it cannot deform
  return scene_.objects[object].sensitivity;
}

const Grid3<float>& VoxelModel::environment_sdf() const {
  // Every owner id but 0 (background) is material, so the owners grid is the filled mask.
  std::call_once(environment_sdf_once_,
                 [this] { environment_sdf_ = signed_distance_field(grid(), owners_.values()); });
  return environment_sdf_;
}

const Clearance& VoxelModel::environment_clearance() const {
  std::call_once(environment_clearance_once_, [this] {
    // Only the distances to material are needed, not the SDF's inside: one transform of the
    // owners grid (every id but 0 is material), no SDF.
    environment_clearance_ =
        Clearance(grid(), squared_distance_transform(grid().dims(), owners_.values()));
  });
  return environment_clearance_;
}

int VoxelModel::object_sdf_margin() const {
  const double res = grid().resolution();
  return static_cast<int>(std::ceil(std::max(scene_.adjacency_gap, res) / res)) + 3;
}

const Grid3<float>& VoxelModel::object_sdf(int i) const {
  std::lock_guard<std::mutex> lock(object_sdf_mutex_);
  if (!object_sdfs_[i]) {
    const GridGeometry& g = grid();
    const BodyVoxels& body = bodies_[i];
    // An object without cells: the whole grid (no cell has a nearest object cell).
    const CellBox box = body.cells.empty() ? CellBox{Eigen::Vector3i::Zero(), g.dims().array() - 1}
                                           : body.box.grown(object_sdf_margin(), g);
    const GridGeometry local(g.origin() + box.min.cast<double>() * g.resolution(), g.resolution(),
                             box.sizes());
    std::vector<std::uint8_t> filled(static_cast<std::size_t>(local.cell_count()), 0);
    for (std::uint32_t c : body.cells) filled[local.index(g.coordinates(c) - box.min)] = 1;
    object_sdfs_[i] = std::make_unique<Grid3<float>>(signed_distance_field(local, filled));
  }
  return *object_sdfs_[i];
}

void VoxelModel::compute_adjacency() const {
  const GridGeometry& g = grid();
  const int n = static_cast<int>(scene_.objects.size());
  const int reach = static_cast<int>(std::ceil(scene_.adjacency_gap / g.resolution())) + 1;
  for (int a = 0; a < n; ++a) {
    // Distance transform of object a inside its box grown by the gap: enough to see every
    // object within the gap.
    const CellBox local = bodies_[a].box.grown(reach, g);
    const Eigen::Vector3i dims = local.sizes();
    auto local_index = [&](const Eigen::Vector3i& c) {
      const Eigen::Vector3i l = c - local.min;
      return static_cast<std::size_t>(l.x()) +
             static_cast<std::size_t>(dims.x()) *
                 (l.y() + static_cast<std::size_t>(dims.y()) * l.z());
    };
    std::vector<std::uint8_t> seeds(static_cast<std::size_t>(dims.prod()), 0);
    for (std::uint32_t c : bodies_[a].cells) seeds[local_index(g.coordinates(c))] = 1;
    const std::vector<float> d2 = squared_distance_transform(dims, seeds);
    for (int b = a + 1; b < n; ++b) {
      double best = std::numeric_limits<double>::infinity();
      for (std::uint32_t c : bodies_[b].cells) {
        const Eigen::Vector3i xyz = g.coordinates(c);
        if ((xyz.array() < local.min.array()).any() || (xyz.array() > local.max.array()).any()) {
          continue;
        }
        best = std::min(best, static_cast<double>(d2[local_index(xyz)]));
      }
      const double gap = std::sqrt(best) * g.resolution();
      if (gap <= scene_.adjacency_gap) adjacency_.push_back({a, b, gap});
    }
  }
}

}  // namespace sensei::engine
