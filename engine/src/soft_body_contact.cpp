// Soft-soft contact and the displaced-material feature of SoftBodySimulation (its Impl's
// members declared in soft_body_impl.hpp; docs/design.md, "Deformable simulation").

#include <algorithm>
#include <iterator>

#include "soft_body_impl.hpp"

namespace sensei::engine {

using detail::closest_point_on_triangle;
using detail::tet_is_flat;

void SoftBodySimulation::Impl::refresh_geometry(Body& body) {
  const btSoftBody& soft = *body.soft;
  if (restricted(body)) {  // held nodes have not moved since the active lists were rebuilt
    body.bounds = body.held_bounds;
    for (int n : body.active_nodes) {
      body.positions[n] = to_eigen(soft.m_nodes[n].m_x);
      body.bounds.extend(body.positions[n]);
    }
  } else {
    body.positions.resize(soft.m_nodes.size());
    body.bounds.setEmpty();
    for (int n = 0; n < soft.m_nodes.size(); ++n) {
      body.positions[n] = to_eigen(soft.m_nodes[n].m_x);
      body.bounds.extend(body.positions[n]);
    }
  }
  if (body.all_tet_boxes_stale) return;
  if (!body.region_limited || body.region_lists_stale) {
    body.all_tet_boxes_stale = true;
    return;
  }
  // Held nodes have not moved: only tetrahedra with an active node can have.
  for (int t : body.active_tets) {
    if (body.tet_box_stale[t]) continue;
    body.tet_box_stale[t] = 1;
    body.stale_tets.push_back(t);
  }
}

const std::vector<Eigen::AlignedBox3d>& SoftBodySimulation::Impl::current_tet_boxes(
    const Body& body) {
  auto compute = [&](std::size_t t) {
    Eigen::AlignedBox3d& box = body.tet_boxes[t];
    box.setEmpty();
    for (int k = 0; k < 4; ++k) box.extend(body.positions[body.mesh.tets[t][k]]);
  };
  if (body.all_tet_boxes_stale) {
    body.tet_boxes.resize(body.mesh.tets.size());
    for (std::size_t t = 0; t < body.mesh.tets.size(); ++t) compute(t);
    body.tet_box_stale.assign(body.mesh.tets.size(), 0);
    body.all_tet_boxes_stale = false;
  } else {
    for (int t : body.stale_tets) {
      compute(static_cast<std::size_t>(t));
      body.tet_box_stale[t] = 0;
    }
  }
  body.stale_tets.clear();
  return body.tet_boxes;
}

namespace {

// Tetrahedra bucketed by a uniform grid of about a lattice spacing over a box, so that a point
// is tested against the few whose boxes may hold it (ascending tetrahedron order in a bucket).
class TetBuckets {
 public:
  TetBuckets(const Eigen::AlignedBox3d& box, double cell, const std::vector<int>& tets,
             const std::vector<Eigen::AlignedBox3d>& boxes)
      : origin_(box.min()), cell_(cell) {
    dims_ = ((box.max() - box.min()) / cell).array().floor().cast<int>() + 1;
    dims_ = dims_.cwiseMin(256);
    start_.assign(static_cast<std::size_t>(dims_.prod()) + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<int> fill;
      if (pass == 1) {
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        items_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (std::size_t k = 0; k < tets.size(); ++k) {
        const Eigen::Vector3i lo = cell_of(boxes[k].min()), hi = cell_of(boxes[k].max());
        for (int z = lo.z(); z <= hi.z(); ++z)
          for (int y = lo.y(); y <= hi.y(); ++y)
            for (int x = lo.x(); x <= hi.x(); ++x) {
              const std::size_t c = index(x, y, z);
              if (pass == 0) {
                ++start_[c + 1];
              } else {
                items_[fill[c]++] = static_cast<int>(k);
              }
            }
      }
    }
  }
  // Indices into the `tets` given to the constructor whose boxes may hold p.
  template <class Visit>
  bool any_near(const Eigen::Vector3d& p, Visit&& visit) const {
    const Eigen::Vector3i c = cell_of(p);
    const std::size_t i = index(c.x(), c.y(), c.z());
    for (int k = start_[i]; k < start_[i + 1]; ++k)
      if (visit(items_[k])) return true;
    return false;
  }

 private:
  // Clamped to the grid before the conversion, where truncation is floor (and no value
  // overflows an int).
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k) {
      const double u = (p[k] - origin_[k]) / cell_;
      c[k] = u > 0 ? (u < dims_[k] - 1 ? static_cast<int>(u) : dims_[k] - 1) : 0;  // NaN: 0
    }
    return c;
  }
  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(dims_.x()) * (y + dims_.y() * z);
  }
  Eigen::Vector3d origin_;
  double cell_;
  Eigen::Vector3i dims_;
  std::vector<int> start_, items_;
};

// The search boxes (detail::triangle_search_box) of boundary faces `faces` of `mesh` at
// `positions`.
std::vector<Eigen::AlignedBox3d> search_boxes(const TetMesh& mesh,
                                              const std::vector<Eigen::Vector3d>& positions,
                                              const std::vector<int>& faces) {
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(faces.size());
  for (int f : faces) {
    const auto& tri = mesh.boundary_faces[f];
    boxes.push_back(
        detail::triangle_search_box(positions[tri[0]], positions[tri[1]], positions[tri[2]]));
  }
  return boxes;
}

// The first of `faces` (in their order) nearest to p, its nearest point with that point's
// barycentric weights, and the squared distance; face -1 when `faces` is empty. A face whose
// search box (`boxes`, one per face) lies no nearer than the nearest so far is not looked at: it
// could not be chosen.
struct NearestFace {
  int face = -1;
  double squared_distance = 1e300;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), weights = Eigen::Vector3d::Zero();
};
NearestFace nearest_face(const Eigen::Vector3d& p, const TetMesh& mesh,
                         const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<int>& faces,
                         const std::vector<Eigen::AlignedBox3d>& boxes) {
  NearestFace nearest;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    if (boxes[k].squaredExteriorDistance(p) >= nearest.squared_distance) continue;
    const auto& tri = mesh.boundary_faces[faces[k]];
    Eigen::Vector3d w;
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, positions[tri[0]], positions[tri[1]], positions[tri[2]], &w);
    const double squared = (q - p).squaredNorm();
    if (squared < nearest.squared_distance) {
      nearest = {faces[k], squared, q, w};
    }
  }
  return nearest;
}

}  // namespace

std::vector<std::size_t> SoftBodySimulation::Impl::grown_probe_cells(const Pose& pose) const {
  const ProbeRasterizer& grown = *model->grown_probe;
  if (!cylinder) return grown.cells(pose);  // the polygon is grown already
  const double margin = settings.contact_margin;
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  Pose centred = pose;
  centred.position += 0.5 * margin * d;
  std::vector<std::size_t> cells = grown.cells(centred);
  // The rounded end: ahead of its centre, only the cells within radius + margin of that centre.
  const GridGeometry& g = model->feature_grid;
  const Eigen::Vector3d cap = pose.position + (half_length - radius) * d;
  const double outer = radius + margin;
  cells.erase(std::remove_if(cells.begin(), cells.end(),
                             [&](std::size_t c) {
                               const Eigen::Vector3d x = g.centre(g.coordinates(c)) - cap;
                               return x.dot(d) > 0 && x.squaredNorm() > outer * outer;
                             }),
              cells.end());
  return cells;
}

void SoftBodySimulation::Impl::count_displaced(const Pose& pose) {
  std::vector<std::size_t> cells = grown_probe_cells(pose);
  std::vector<std::size_t> entered;
  std::set_difference(cells.begin(), cells.end(), probe_cells.begin(), probe_cells.end(),
                      std::back_inserter(entered));
  probe_cells = std::move(cells);
  if (entered.empty()) return;
  const GridGeometry& g = model->feature_grid;
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(entered.size());
  Eigen::AlignedBox3d region;
  for (std::size_t c : entered) {
    centres.push_back(g.centre(g.coordinates(c)));
    region.extend(centres.back());
  }
  std::vector<int> candidates;
  std::vector<char> held(entered.size(), 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    Body& body = bodies[b];
    if (!body.bounds.intersects(region)) continue;
    const std::vector<Eigen::AlignedBox3d>& boxes = current_tet_boxes(body);
    candidates.clear();
    for (std::size_t t = 0; t < boxes.size(); ++t) {
      if (!boxes[t].intersects(region)) continue;
      const auto& q = body.mesh.tets[t];
      const auto& x = body.positions;
      if (!tet_is_flat(x[q[0]], x[q[1]], x[q[2]], x[q[3]]))
        candidates.push_back(static_cast<int>(t));
    }
    for (std::size_t k = 0; k < entered.size(); ++k) {
      const Eigen::Vector3d& p = centres[k];
      if (!body.bounds.contains(p)) continue;
      for (int t : candidates) {
        if (!boxes[t].contains(p)) continue;
        const auto& q = body.mesh.tets[t];
        const auto& x = body.positions;
        if (tet_contains(p, x[q[0]], x[q[1]], x[q[2]], x[q[3]])) {
          held[k] = 1;
          if (displaced_cells[b].insert(entered[k]).second) {
            ++held_cells[b];
            added_cells.emplace_back(b, entered[k]);
          }
          break;
        }
      }
    }
  }
  // A cell no deformed material holds: the material that held it at rest has been moved off it.
  // On a lattice coarser than the probe, the tetrahedra pushed off the probe leave such a gap
  // around it where real material would lie against the probe (docs/design.md).
  for (std::size_t k = 0; k < entered.size(); ++k) {
    if (held[k]) continue;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const auto& rest = model->rest_cells[b];
      if (std::binary_search(rest.begin(), rest.end(), static_cast<std::uint32_t>(entered[k]))) {
        if (displaced_cells[b].insert(entered[k]).second) added_cells.emplace_back(b, entered[k]);
        break;
      }
    }
  }
}

SoftBodySimulation::Impl::ContactCandidates SoftBodySimulation::Impl::contact_candidates(
    const ContactParty& from_party, const ContactParty& into_party,
    const Eigen::AlignedBox3d& region) const {
  const Body& from = from_party.body;
  const Body& into = into_party.body;
  ContactCandidates c;
  // Held nodes (pinned, or outside the active region) do not move into anything.
  for (int n : from_party.side.nodes) {
    if (!region.contains(from.positions[n]) || from.soft->m_nodes[n].m_im == 0) continue;
    c.nodes.push_back(n);
    c.node_box.extend(from.positions[n]);
  }
  if (c.nodes.empty()) return c;
  const std::vector<Eigen::AlignedBox3d>& boxes = current_tet_boxes(into);
  for (int t : into_party.side.tets) {
    if (!boxes[t].intersects(c.node_box)) continue;
    c.tets.push_back(t);
    c.tet_boxes.push_back(boxes[t]);
  }
  return c;
}

std::vector<int> SoftBodySimulation::Impl::contact_faces(
    const ContactParty& into_party, const Eigen::AlignedBox3d& node_box) const {
  const Body& into = into_party.body;
  // A node inside is at most about a lattice spacing deep: its nearest surface point lies on a
  // boundary face within that reach.
  Eigen::AlignedBox3d reach = node_box;
  reach.min().array() -= settings.node_spacing;
  reach.max().array() += settings.node_spacing;
  std::vector<int> faces;
  for (int f : into_party.side.faces) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(into.positions[into.mesh.boundary_faces[f][k]]);
    if (box.intersects(reach)) faces.push_back(f);
  }
  return faces;
}

bool SoftBodySimulation::Impl::push_nodes_out(const ContactParty& from_party,
                                              const ContactParty& into_party,
                                              const Eigen::AlignedBox3d& region, const Pose& pose,
                                              const Eigen::Vector3d& axis) {
  Body& from = from_party.body;
  Body& into = into_party.body;
  const ContactCandidates c = contact_candidates(from_party, into_party, region);
  if (c.nodes.empty() || c.tets.empty()) return false;
  const std::vector<int>& nodes = c.nodes;
  const std::vector<int>& tets = c.tets;
  const std::vector<Eigen::AlignedBox3d>& tet_boxes = c.tet_boxes;
  const TetBuckets buckets(c.node_box, settings.node_spacing, tets, tet_boxes);
  // Work done only once some node lies in a candidate's box, from the positions before this
  // call's first push: whether each candidate is flat (a flat tetrahedron holds nothing), and the
  // faces a node inside may be pushed to (contact_faces).
  std::vector<signed char> flat(tets.size(), -1);  // -1: not known yet
  auto is_flat = [&](std::size_t k) {
    if (flat[k] < 0) {
      const auto& q = into.mesh.tets[tets[k]];
      const auto& x = into.positions;
      flat[k] = tet_is_flat(x[q[0]], x[q[1]], x[q[2]], x[q[3]]) ? 1 : 0;
    }
    return flat[k] == 1;
  };
  bool before_first_push = true, faces_known = false;
  std::vector<int> faces;
  // Their search boxes (nearest_face), again after each push (the face's nodes moved).
  std::vector<Eigen::AlignedBox3d> face_boxes;
  btSoftBody& fs = *from.soft;
  btSoftBody& is = *into.soft;
  // Nodes contact moves take part in the next step's active region.
  auto mark_kicked = [](Body& body, int n) {
    if (body.kicked.empty()) body.kicked.assign(body.soft->m_nodes.size(), 0);
    body.kicked[n] = 1;
  };
  bool moved = false;
  for (int n : nodes) {
    const Eigen::Vector3d p = from.positions[n];
    const bool inside = buckets.any_near(p, [&](int k) {
      const auto& q = into.mesh.tets[tets[k]];
      const auto& x = into.positions;
      return tet_boxes[k].contains(p) && !is_flat(static_cast<std::size_t>(k)) &&
             tet_contains(p, x[q[0]], x[q[1]], x[q[2]], x[q[3]]);
    });
    if (!inside) continue;
    if (!faces_known) {
      faces = contact_faces(into_party, c.node_box);
      faces_known = true;
    }
    if (face_boxes.empty()) face_boxes = search_boxes(into.mesh, into.positions, faces);
    const NearestFace nearest = nearest_face(p, into.mesh, into.positions, faces, face_boxes);
    const int face = nearest.face;
    const double best = nearest.squared_distance;
    const Eigen::Vector3d& target = nearest.point;
    const Eigen::Vector3d& weights = nearest.weights;
    // Shallower than half the contact margin: left alone, so that rounding-level touches at a
    // seam do not wake a neighbour for nothing.
    if (face < 0 || best <= 0.25 * settings.contact_margin * settings.contact_margin) continue;
    // Position-based contact: p and the face point meet, each moved by its share of the inverse
    // mass (a pinned side does not move).
    // A node the probe holds does not yield either: the probe is rigid and drives it.
    const auto& tri = into.mesh.boundary_faces[face];
    const Eigen::Vector3d delta = target - p;
    auto yielding_im = [&](const btSoftBody::Node& node, const Eigen::Vector3d& x) {
      Eigen::Vector3d moved = x, normal;
      return project(moved, pose, axis, settings.contact_margin, normal) == Contact::kNone
                 ? node.m_im
                 : btScalar(0);
    };
    const btScalar im_p = yielding_im(fs.m_nodes[n], p);
    btScalar im_face[3];
    double w = im_p;
    for (int k = 0; k < 3; ++k) {
      im_face[k] = yielding_im(is.m_nodes[tri[k]], into.positions[tri[k]]);
      w += weights[k] * weights[k] * im_face[k];
    }
    if (!(w > 0)) continue;
    const Eigen::Vector3d normal = delta.normalized();  // out of `into`
    if (before_first_push) {
      for (std::size_t k = 0; k < tets.size(); ++k) is_flat(k);
      before_first_push = false;
    }
    btSoftBody::Node& node = fs.m_nodes[n];
    mark_kicked(from, n);
    from.positions[n] = p + (im_p / w) * delta;
    node.m_x = to_bt(from.positions[n]);
    const Eigen::Vector3d v = to_eigen(node.m_v);
    node.m_v = to_bt(v - std::min(0.0, v.dot(normal)) * normal);
    for (int k = 0; k < 3; ++k) {
      btSoftBody::Node& fn = is.m_nodes[tri[k]];
      if (im_face[k] == 0) continue;
      mark_kicked(into, tri[k]);
      into.positions[tri[k]] -= (weights[k] * im_face[k] / w) * delta;
      fn.m_x = to_bt(into.positions[tri[k]]);
      const Eigen::Vector3d vf = to_eigen(fn.m_v);
      fn.m_v = to_bt(vf - std::max(0.0, vf.dot(normal)) * normal);
    }
    face_boxes.clear();
    moved = true;
  }
  return moved;
}

void SoftBodySimulation::Impl::resolve_body_contacts(const Pose& pose, double margin,
                                                     const Eigen::Vector3d& probe_velocity) {
  const Eigen::Vector3d axis = pose.rotation * Eigen::Vector3d::UnitZ();
  Eigen::AlignedBox3d reach = probe_bounds(pose);
  reach.min().array() -= margin;
  reach.max().array() += margin;
  // Pushing one body's nodes out moves the other's faces, and the probe's contact, run again on
  // what moved, can press material back in: rounds until nothing moves, at most kContactRounds.
  // After the first round, a pair neither of whose bodies moved in the round before is left
  // out: it was looked at then with the same positions and found nothing to push.
  std::vector<char> moved_before(bodies.size(), 1);
  for (int round = 0; round < kContactRounds; ++round) {
    std::vector<char> moved(bodies.size(), 0);
    bool any = false;
    for (const SoftBodyModel::ContactPair& pair : model->contact_pairs) {
      Body& first = bodies[pair.a];
      Body& second = bodies[pair.b];
      if (first.frozen || second.frozen || !(first.awake || second.awake)) continue;
      if (!moved_before[pair.a] && !moved_before[pair.b]) continue;
      const Eigen::AlignedBox3d region = first.bounds.intersection(second.bounds);
      if (region.isEmpty()) continue;
      save_body(pair.a);
      save_body(pair.b);
      // Positions are kept current as nodes move; boxes are refreshed once all pairs are done.
      const bool moved_first =
          push_nodes_out({first, pair.side[0]}, {second, pair.side[1]}, region, pose, axis);
      const bool moved_second =
          push_nodes_out({second, pair.side[1]}, {first, pair.side[0]}, region, pose, axis);
      if (moved_first || moved_second) moved[pair.a] = moved[pair.b] = 1, any = true;
    }
    if (!any) break;
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (!moved[b]) continue;
      Body& body = bodies[b];
      refresh_geometry(body);
      if (body.bounds.intersects(reach) || has_rigid) {
        push_off_probe_and_obstacles(body, pose, axis, margin, probe_velocity);
        refresh_geometry(body);
      }
      body.touched = true;
    }
    moved_before = std::move(moved);
  }
}

}  // namespace sensei::engine
