#include "sensei/learning/organ_scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {

// A unit icosphere: vertices on the unit sphere, faces wound counter-clockwise seen from outside.
void icosphere(int subdivisions, std::vector<Eigen::Vector3d>& vertices,
               std::vector<Eigen::Vector3i>& faces) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
              {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& v : vertices) v.normalize();
  faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
           {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
           {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      vertices.push_back((vertices[a] + vertices[b]).normalized());
      const int index = static_cast<int>(vertices.size()) - 1;
      middle.emplace(key, index);
      return index;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.emplace_back(f[0], ab, ca);
      next.emplace_back(f[1], bc, ab);
      next.emplace_back(f[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    faces = std::move(next);
  }
}

// min(a, b), rounded where they come within k of each other (polynomial smooth minimum: exact
// when |a - b| >= k, never above min(a, b)).
double smooth_min(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k / 4;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + engine::uniform01(rng) * (hi - lo);
}

// One organ's shape before the cuts: a rotated ellipsoid with smooth bumps.
struct Blob {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // local -> world
  Eigen::Vector3d axes = Eigen::Vector3d::Ones();          // semi-axes (m), local x radial
  Eigen::Vector3d wave[3];
  double phase[3] = {0, 0, 0}, weight[3] = {0, 0, 0};
  double bumpiness = 0;

  // Distance (m) from the centre to the surface along world direction `u` (unit).
  double radius(const Eigen::Vector3d& u) const {
    const Eigen::Vector3d l = rotation.transpose() * u;
    const double e = 1.0 / l.cwiseQuotient(axes).norm();
    double bump = 0, total = 0;
    for (int k = 0; k < 3; ++k) {
      bump += weight[k] * std::sin(wave[k].dot(l) + phase[k]);
      total += weight[k];
    }
    return e * (1.0 + bumpiness * bump / total);
  }
};

// A cut: the organ keeps to its side of the plane through centre + distance * normal.
struct Cut {
  Eigen::Vector3d normal;
  double distance;
};

void check_settings(const OrganSceneSettings& s) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("organ scene settings: " + what);
  };
  if (s.organs < 3 || s.organs > 12) bad("organs: expected 3..12");
  if (!(s.size_min > 0 && s.size_max >= s.size_min)) bad("sizes: expected 0 < min <= max");
  if (!(s.overlap > 0.5 && s.overlap < 1)) bad("overlap: expected a fraction in (0.5, 1)");
  if (!(s.seam > 0)) bad("seam: expected > 0");
  if (!(s.roundness >= 0) || !(s.bumpiness >= 0 && s.bumpiness < 0.3))
    bad("roundness >= 0 and bumpiness in [0, 0.3) expected");
  if (s.subdivisions < 1 || s.subdivisions > 7) bad("subdivisions: expected 1..7");
  if (!(s.voxel_size > 0) || !(s.probe_radius > 0) || !(s.probe_length > 0))
    bad("voxel size and probe: expected > 0");
  if (s.classes.empty()) bad("classes: expected at least one");
}

// The layout's circle radius for chords `chords` (m) spanning `span` radians.
double layout_radius(const std::vector<double>& chords, double span) {
  double lo = *std::max_element(chords.begin(), chords.end()) / 2, hi = 100.0;
  for (int k = 0; k < 200; ++k) {
    const double r = (lo + hi) / 2;
    double angle = 0;
    for (double c : chords) angle += 2 * std::asin(std::min(1.0, c / (2 * r)));
    (angle > span ? lo : hi) = r;
  }
  return (lo + hi) / 2;
}

}  // namespace

OrganScene generate_organ_scene(const OrganSceneSettings& settings) {
  check_settings(settings);
  const int n = settings.organs;
  const bool ring = settings.layout == OrganLayout::kRing;
  std::mt19937_64 rng(settings.seed);
  std::vector<Blob> blobs(n);
  for (auto& b : blobs) {
    const double half = uniform(rng, settings.size_min, settings.size_max) / 2;
    b.axes = Eigen::Vector3d(half * uniform(rng, 0.6, 0.85), half, half * uniform(rng, 0.5, 0.8));
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d w(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
      if (w.norm() < 1e-6) w = Eigen::Vector3d::UnitX();
      b.wave[k] = w.normalized() * uniform(rng, 1.5, 3.0);
      b.phase[k] = uniform(rng, 0, 2 * M_PI);
      b.weight[k] = uniform(rng, 0.5, 1.0);
    }
    b.bumpiness = settings.bumpiness;
  }
  // Orientations: each organ's local x axis along the layout's radius, jittered.
  std::vector<Eigen::Vector3d> jitter(n);  // yaw, pitch, roll (rad)
  for (auto& j : jitter) {
    j = Eigen::Vector3d(uniform(rng, -15, 15), uniform(rng, -8, 8), uniform(rng, -8, 8)) * M_PI /
        180;
  }
  // Centres: consecutive organs a fraction `overlap` of their radii along the line between them
  // apart (a few rounds: the radii depend on the placement).
  const int links = ring ? n : n - 1;
  const double span = ring ? 2 * M_PI : 240.0 * M_PI / 180.0;
  std::vector<double> chords(links);
  for (int i = 0; i < links; ++i) {
    chords[i] = settings.overlap * (blobs[i].axes.y() + blobs[(i + 1) % n].axes.y());
  }
  for (int round = 0; round < 8; ++round) {
    const double radius = layout_radius(chords, span);
    double angle = ring ? 0.0 : -span / 2;
    for (int i = 0; i < n; ++i) {
      Blob& b = blobs[i];
      b.centre = Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0);
      b.rotation = (Eigen::AngleAxisd(angle + jitter[i].x(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(jitter[i].y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(jitter[i].z(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      if (i < links) angle += 2 * std::asin(std::min(1.0, chords[i] / (2 * radius)));
    }
    for (int i = 0; i < links; ++i) {
      const Blob &a = blobs[i], &b = blobs[(i + 1) % n];
      const Eigen::Vector3d u = (b.centre - a.centre).normalized();
      chords[i] = settings.overlap * (a.radius(u) + b.radius(-u));
    }
  }

  OrganScene scene;
  scene.settings = settings;
  std::vector<std::vector<Cut>> cuts(n);
  for (int i = 0; i < links; ++i) {
    const int j = (i + 1) % n;
    const Eigen::Vector3d d = blobs[j].centre - blobs[i].centre;
    const Eigen::Vector3d u = d.normalized();
    const double ri = blobs[i].radius(u), rj = blobs[j].radius(-u);
    const double overlap = ri + rj - d.norm();
    if (overlap <= 2 * settings.seam) {
      throw std::invalid_argument("organ scene settings: organs " + std::to_string(i) + " and " +
                                  std::to_string(j) + " do not reach each other (overlap)");
    }
    const double plane = ri - overlap / 2;  // from i's centre
    cuts[i].push_back({u, plane - settings.seam / 2});
    cuts[j].push_back({-u, d.norm() - plane - settings.seam / 2});
    scene.contacts.emplace_back(std::min(i, j), std::max(i, j));
  }

  std::vector<Eigen::Vector3d> sphere;
  std::vector<Eigen::Vector3i> faces;
  icosphere(settings.subdivisions, sphere, faces);
  const int width = n >= 10 ? 2 : 1;
  for (int i = 0; i < n; ++i) {
    const auto& cls = settings.classes[i % settings.classes.size()];
    Organ organ;
    const int number = i / static_cast<int>(settings.classes.size()) + 1;
    char suffix[8];
    std::snprintf(suffix, sizeof suffix, "%0*d", width, number);
    organ.name = cls.first + suffix;
    organ.class_label = cls.first;
    organ.sensitivity = cls.second;
    organ.centre = blobs[i].centre;
    organ.triangles = faces;
    organ.vertices.reserve(sphere.size());
    for (const auto& u : sphere) {
      double r = blobs[i].radius(u);
      for (const auto& cut : cuts[i]) {
        const double c = u.dot(cut.normal);
        if (c > 1e-9) r = smooth_min(r, cut.distance / c, settings.roundness);
      }
      organ.vertices.push_back(blobs[i].centre + r * u);
    }
    scene.organs.push_back(std::move(organ));
  }
  return scene;
}

std::string organ_obj(const Organ& organ) {
  std::string out = "# " + organ.name + ": generated organ mesh (sensei organ_scene)\n";
  char line[128];
  for (const auto& v : organ.vertices) {
    std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
    out += line;
  }
  for (const auto& f : organ.triangles) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1);
    out += line;
  }
  return out;
}

std::string organ_mesh_file(const OrganScene& scene, const Organ& organ) {
  return scene.settings.name + "-" + organ.name + ".obj";
}

nlohmann::json organ_scene_json(const OrganScene& scene, const std::string& mesh_dir) {
  using nlohmann::json;
  const auto& s = scene.settings;
  Eigen::AlignedBox3d all;
  for (const auto& o : scene.organs) {
    for (const auto& v : o.vertices) all.extend(v);
  }
  const Eigen::Vector3d centre = all.center();
  const double room = s.probe_length + 0.1;
  auto round6 = [](double x) { return std::round(x * 1e6) / 1e6; };
  auto vec = [&](const Eigen::Vector3d& v) {
    return json::array({round6(v.x()), round6(v.y()), round6(v.z())});
  };
  const std::map<std::string, std::vector<double>> colors = {
      {"L", {0.2, 0.4, 0.9}}, {"M", {0.2, 0.75, 0.3}}, {"H", {0.95, 0.82, 0.15}}};
  json objects = json::array();
  for (const auto& o : scene.organs) {
    // The pinned box: inside the organ, on its side away from the layout's centre.
    Eigen::Vector3d out = o.centre - Eigen::Vector3d(centre.x(), centre.y(), o.centre.z());
    out = out.norm() > 1e-9 ? out.normalized() : Eigen::Vector3d::UnitX();
    double reach = std::numeric_limits<double>::infinity();
    for (const auto& v : o.vertices) {
      const Eigen::Vector3d d = v - o.centre;
      if (d.normalized().dot(out) > 0.99) reach = std::min(reach, d.norm());
    }
    const Eigen::Vector3d pin = o.centre + 0.6 * reach * out;
    const double half = 0.15 * reach;
    const auto it = colors.find(o.class_label);
    json object = {{"name", o.name},
                   {"class", o.class_label},
                   {"shape",
                    {{"type", "mesh"},
                     {"file", mesh_dir + "/" + organ_mesh_file(scene, o)},
                     {"scale", {1, 1, 1}}}},
                   {"deformability", 1.0},
                   {"sensitivity", o.sensitivity},
                   {"fixed", json::array({{{"min", vec(pin - Eigen::Vector3d::Constant(half))},
                                           {"max", vec(pin + Eigen::Vector3d::Constant(half))}}})}};
    object["color"] = it != colors.end() ? json(it->second) : json({0.6, 0.6, 0.6});
    objects.push_back(object);
  }
  const Eigen::Vector3d start(centre.x(), centre.y(), all.max().z() + 0.1 + s.probe_length / 2);
  const Eigen::Vector3d lo = all.min() - Eigen::Vector3d::Constant(room);
  const Eigen::Vector3d hi = all.max() + Eigen::Vector3d::Constant(room);
  char description[400];
  std::snprintf(description, sizeof description,
                "%d organ-like closed meshes (deformed ellipsoids %.2f-%.2f m across) on %s, "
                "neighbours flattened against each other across a %.0f mm seam (no enclosed "
                "cavity); generated by sensei_organ_scene with seed %llu.",
                s.organs, s.size_min, s.size_max,
                s.layout == OrganLayout::kRing ? "a closed ring" : "an open 240-degree arc",
                1000 * s.seam, static_cast<unsigned long long>(s.seed));
  return {{"format", "sensei-scene"},
          {"version", 1},
          {"name", s.name},
          {"description", description},
          {"workspace", {{"min", vec(lo)}, {"max", vec(hi)}}},
          {"voxel_size", s.voxel_size},
          {"grid_margin", 0.05},
          {"probe", {{"type", "cylinder"}, {"radius", s.probe_radius}, {"length", s.probe_length}}},
          {"start", {{"position", vec(start)}, {"axis", {0, 0, -1}}}},
          {"objects", objects}};
}

}  // namespace sensei::learning
