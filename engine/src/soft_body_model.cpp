// make_soft_body_model: the immutable part of a simulation (SoftBodyModel, soft_body_impl.hpp).

#include "sensei/engine/soft_body_simulation.hpp"

#include "sensei/engine/voxelizer.hpp"
#include "soft_body_impl.hpp"

namespace sensei::engine {
namespace {

// Lattice nodes per object at most (about 1 GB of Bullet nodes, links and tetrahedra); cube6 at
// the default 5 cm spacing has about 2,000.
constexpr double kMaxLatticeNodes = 4e6;

// The probe as the contact sees it, grown by `margin` (docs/design.md, "Displaced material"): a
// cylinder of radius + margin whose length reaches margin past the tip (its rounded end is cut
// by grown_probe_cells); a polygon with every edge moved out by `margin` (mitred corners).
ProbeShape grown_probe_shape(const ProbeShape& probe, double margin) {
  if (const auto* c = std::get_if<CylinderProbe>(&probe)) {
    return CylinderProbe{c->radius + margin, c->length + margin};
  }
  const std::vector<Eigen::Vector2d>& v = std::get<PolygonProbe>(probe).vertices;
  const std::size_t n = v.size();
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = v[i];
    const Eigen::Vector2d& b = v[(i + 1) % n];
    area += a.x() * b.y() - b.x() * a.y();
  }
  const double outward = area >= 0 ? 1.0 : -1.0;  // counter-clockwise: the right-hand normal
  auto normal = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d e = (b - a).normalized();
    return Eigen::Vector2d(outward * e.y(), -outward * e.x());
  };
  PolygonProbe grown;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d n1 = normal(v[(i + n - 1) % n], v[i]);
    const Eigen::Vector2d n2 = normal(v[i], v[(i + 1) % n]);
    const double c = std::max(1.0 + n1.dot(n2), 0.1);  // a needle-sharp corner is capped
    grown.vertices.push_back(v[i] + margin * (n1 + n2) / c);
  }
  return grown;
}

Eigen::AlignedBox3d grown_box(Eigen::AlignedBox3d box, double by) {
  box.min().array() -= by;
  box.max().array() += by;
  return box;
}

// What of `body` can touch a body whose rest box is `other` (SoftBodyModel::ContactPair).
SoftBodyModel::ContactSide contact_side(const SoftBodyModel::Body& body,
                                        const Eigen::AlignedBox3d& other, double reach) {
  SoftBodyModel::ContactSide side;
  const Eigen::AlignedBox3d near = grown_box(other, reach);
  const TetMesh& mesh = body.mesh;
  for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
    if (near.contains(mesh.nodes[n])) side.nodes.push_back(static_cast<int>(n));
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 4; ++k) box.extend(mesh.nodes[mesh.tets[t][k]]);
    if (box.intersects(near)) side.tets.push_back(static_cast<int>(t));
  }
  for (std::size_t f = 0; f < mesh.boundary_faces.size(); ++f) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(mesh.nodes[mesh.boundary_faces[f][k]]);
    if (box.intersects(near)) side.faces.push_back(static_cast<int>(f));
  }
  return side;
}

// Soft-soft contact can only happen between bodies whose rest boxes nearly touch.
void add_contact_pairs(SoftBodyModel& m) {
  const double spacing = m.settings.node_spacing;
  for (std::size_t a = 0; a < m.bodies.size(); ++a) {
    const Eigen::AlignedBox3d grown = grown_box(m.bodies[a].rest_bounds, spacing);
    for (std::size_t b = a + 1; b < m.bodies.size(); ++b) {
      if (!grown.intersects(m.bodies[b].rest_bounds)) continue;
      SoftBodyModel::ContactPair pair;
      pair.a = static_cast<int>(a);
      pair.b = static_cast<int>(b);
      pair.side[0] = contact_side(m.bodies[a], m.bodies[b].rest_bounds, 2 * spacing);
      pair.side[1] = contact_side(m.bodies[b], m.bodies[a].rest_bounds, 2 * spacing);
      m.contact_pairs.push_back(std::move(pair));
    }
  }
}

}  // namespace

std::shared_ptr<const SoftBodyModel> make_soft_body_model(const Scene& scene) {
  auto model = std::make_shared<SoftBodyModel>();
  SoftBodyModel& m = *model;
  m.scene = scene;
  m.settings = scene.simulation;
  if (const auto* c = std::get_if<CylinderProbe>(&scene.probe)) {
    m.cylinder = true;
    m.radius = c->radius;
    m.half_length = 0.5 * c->length;
    m.probe_reach = probe_bounding_radius(scene.probe, 0.0);
  } else {
    m.cylinder = false;
    m.polygon = std::get<PolygonProbe>(scene.probe).vertices;
    m.probe_reach = probe_bounding_radius(scene.probe, 0.0);
  }

  if (!scene.obstacles.empty()) {
    const VoxelModel voxels(scene);
    std::vector<std::uint8_t> rigid(voxels.grid().cell_count(), 0);
    for (std::size_t c = 0; c < rigid.size(); ++c) {
      rigid[c] = voxels.material_of_owner(voxels.owners()[c]) == Material::kRigid;
    }
    m.rigid_sdf = signed_distance_field(voxels.grid(), rigid);
    m.has_rigid = true;
  }

  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const DeformableObject& object = scene.objects[i];
    SoftBodyModel::Body body;
    {
      // The lattice's node count before any is allocated: the object's box over the spacing.
      const Eigen::AlignedBox3d box = shape_bounds(object.shape, object.pose);
      const Eigen::Vector3d n = (box.sizes() / m.settings.node_spacing).array() + 2.0;
      if (n.prod() > kMaxLatticeNodes) {
        std::ostringstream s;
        s << "\"" << object.name << "\" would need about " << n.prod()
          << " lattice nodes at simulation.node_spacing " << m.settings.node_spacing << " m (limit "
          << kMaxLatticeNodes << ")";
        throw InputError(scene.source_file, "simulation.node_spacing", s.str());
      }
    }
    body.mesh = tetrahedralize(object.shape, object.pose, m.settings.node_spacing, object.fixed);
    if (body.mesh.tets.empty()) {
      std::ostringstream s;
      s << "\"" << object.name << "\" holds no lattice cube at simulation.node_spacing "
        << m.settings.node_spacing << " m (use a smaller node_spacing)";
      throw InputError(scene.source_file, "objects[" + std::to_string(i) + "]", s.str());
    }
    const TetMesh& mesh = body.mesh;
    // Lumped masses: a quarter of each tetrahedron's mass to each of its nodes; pinned nodes 0.
    body.masses.assign(mesh.nodes.size(), 0.0);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
      const double v = mesh.tet_volume(t, mesh.nodes);
      body.rest_volumes.push_back(v);
      for (int k = 0; k < 4; ++k) body.masses[mesh.tets[t][k]] += 0.25 * v * m.settings.density;
    }
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      body.rest_bounds.extend(mesh.nodes[n]);
      if (mesh.fixed[n]) body.masses[n] = 0;
    }
    // All stiffness in Bullet's classic solver comes from links: the unique edges of the tets.
    for (const auto& tet : mesh.tets) {
      for (int a = 0; a < 4; ++a) {
        for (int b = a + 1; b < 4; ++b)
          body.edges.emplace_back(std::min(tet[a], tet[b]), std::max(tet[a], tet[b]));
      }
    }
    std::sort(body.edges.begin(), body.edges.end());
    body.edges.erase(std::unique(body.edges.begin(), body.edges.end()), body.edges.end());
    for (std::size_t f = 0; f < mesh.boundary_faces.size(); ++f) {
      const auto& tri = mesh.boundary_faces[f];
      if (!mesh.fixed[tri[0]] || !mesh.fixed[tri[1]] || !mesh.fixed[tri[2]]) continue;
      body.fixed_faces.push_back(static_cast<int>(f));
      for (int n : tri) body.fixed_bounds.extend(mesh.nodes[n]);
    }
    m.bodies.push_back(std::move(body));
  }
  add_contact_pairs(m);
  m.feature_grid = voxel_grid_geometry(scene);
  for (const DeformableObject& object : scene.objects)
    m.rest_cells.push_back(voxelize(object.shape, object.pose, m.feature_grid));
  m.grown_probe.emplace(grown_probe_shape(scene.probe, m.settings.contact_margin), m.feature_grid);
  return model;
}

}  // namespace sensei::engine
