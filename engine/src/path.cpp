#include "sensei/engine/path.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sensei/engine/error.hpp"

namespace sensei::engine {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

ProbePath read_path(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "", "cannot open file for reading");
  ProbePath path;
  std::string raw;
  int line_no = 0;
  bool version_seen = false, header_seen = false;
  std::size_t columns = 0;
  auto where = [&] { return "line " + std::to_string(line_no); };
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(raw);
    if (!version_seen) {
      if (line.empty()) continue;
      int version = 0;
      char extra = 0;
      if (std::sscanf(line.c_str(), "# sensei-path %d %c", &version, &extra) != 1) {
        throw InputError(file, where(),
                         "expected the version line \"# sensei-path 1\", got \"" + line + "\"");
      }
      if (version != ProbePath::kFormatVersion) {
        throw InputError(file, where(),
                         "expected path format version 1, got " + std::to_string(version));
      }
      version_seen = true;
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line == "x,y,z,dx,dy,dz") {
        path.kind = ProbeKind::kFiveDof;
        columns = 6;
      } else if (line == "x,y,theta") {
        path.kind = ProbeKind::kPlanar;
        columns = 3;
      } else {
        throw InputError(file, where(),
                         "expected the header \"x,y,z,dx,dy,dz\" (5DoF) or \"x,y,theta\" (SE(2)), "
                         "got \"" +
                             line + "\"");
      }
      header_seen = true;
      continue;
    }
    const std::vector<std::string> fields = split(line);
    if (fields.size() != columns) {
      throw InputError(file, where(),
                       "expected " + std::to_string(columns) + " comma-separated numbers, got " +
                           std::to_string(fields.size()) + " fields");
    }
    double v[6];
    for (std::size_t c = 0; c < columns; ++c) {
      const char* begin = fields[c].c_str();
      char* end = nullptr;
      errno = 0;
      v[c] = std::strtod(begin, &end);
      if (fields[c].empty() || end != begin + fields[c].size() || errno == ERANGE ||
          !std::isfinite(v[c])) {
        throw InputError(file, where() + " column " + std::to_string(c + 1),
                         "expected a finite number, got \"" + fields[c] + "\"");
      }
    }
    if (path.kind == ProbeKind::kFiveDof) {
      const Eigen::Vector3d axis(v[3], v[4], v[5]);
      if (axis.norm() < 1e-9) {
        throw InputError(file, where(), "expected a non-zero axis direction (dx, dy, dz), got 0");
      }
      path.poses.push_back(pose_from_axis({v[0], v[1], v[2]}, axis));
    } else {
      path.poses.push_back(planar_pose(v[0], v[1], v[2]));
    }
  }
  if (in.bad()) throw InputError(file, "", "read error");
  if (!version_seen) throw InputError(file, "", "empty file (expected \"# sensei-path 1\")");
  if (!header_seen) throw InputError(file, "", "missing header line (x,y,z,dx,dy,dz or x,y,theta)");
  if (path.poses.empty()) throw InputError(file, "", "the path has no poses");
  return path;
}

void check_path_fits_scene(const ProbePath& path, const std::string& file, const Scene& scene) {
  if (path.kind == scene.probe_kind()) return;
  const bool five = scene.probe_kind() == ProbeKind::kFiveDof;
  throw InputError(file, "header",
                   std::string("expected ") + (five ? "x,y,z,dx,dy,dz" : "x,y,theta") +
                       " poses for scene \"" + scene.name + "\" (" +
                       (five ? "5DoF cylinder" : "SE(2) polygon") + " probe), got " +
                       (five ? "x,y,theta" : "x,y,z,dx,dy,dz"));
}

std::string format_path(const ProbePath& path) {
  std::ostringstream out;
  out.precision(17);
  out << "# sensei-path 1\n";
  if (path.kind == ProbeKind::kFiveDof) {
    out << "x,y,z,dx,dy,dz\n";
    for (const Pose& p : path.poses) {
      const Eigen::Vector3d a = p.rotation * Eigen::Vector3d::UnitZ();
      out << p.position.x() << ',' << p.position.y() << ',' << p.position.z() << ',' << a.x() << ','
          << a.y() << ',' << a.z() << '\n';
    }
  } else {
    out << "x,y,theta\n";
    for (const Pose& p : path.poses) {
      out << p.position.x() << ',' << p.position.y() << ',' << planar_angle(p) << '\n';
    }
  }
  return out.str();
}

void write_file_atomically(const std::string& file, const std::string& content) {
  const std::string temporary = file + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temporary + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(temporary + ": write failed");
  }
  if (std::rename(temporary.c_str(), file.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());
    throw std::runtime_error(file + ": cannot replace: " + reason);
  }
}

}  // namespace sensei::engine
