#include "sensei/engine/path.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"

namespace sensei::engine {
namespace {

constexpr double kMaxPathCoordinate = 1000.0;  // m, as for recorded poses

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
  std::istringstream in(read_input_file(file, kMaxTextFileBytes));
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
    if (path.poses.size() == kMaxPathPoses) {
      throw InputError(file, where(),
                       "more than " + std::to_string(kMaxPathPoses) + " poses (the limit)");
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
                         "expected a finite number, got \"" +
                             (fields[c].size() > 40 ? fields[c].substr(0, 37) + "..." : fields[c]) +
                             "\"");
      }
    }
    // Positions far away would make a step of the cost's interpolation count overflow.
    for (std::size_t c = 0; c < (path.kind == ProbeKind::kFiveDof ? 3u : 2u); ++c) {
      if (std::abs(v[c]) > kMaxPathCoordinate) {
        throw InputError(
            file, where() + " column " + std::to_string(c + 1),
            "expected a position within 1 km of the origin, got " + fields[c].substr(0, 40));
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

void check_output_path(const std::string& file) {
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0) return;  // nothing there yet
  if (S_ISLNK(st.st_mode))
    throw std::runtime_error(file + ": is a symbolic link; not replaced (write to its target)");
  if (!S_ISREG(st.st_mode))
    throw std::runtime_error(file + ": is not a regular file; not replaced");
}

void sync_folder_of(const std::string& file) {
  std::string folder = std::filesystem::path(file).parent_path().string();
  if (folder.empty()) folder = ".";
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(folder + ": cannot open the folder: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0 && error != EINVAL)  // EINVAL: a file system without folder fsync
    throw std::runtime_error(folder + ": cannot sync the folder: " + std::strerror(error));
}

std::string private_folder_beside(const std::string& file) {
  std::string folder = std::filesystem::path(file).parent_path().string();
  if (folder.empty()) folder = ".";
  std::string name = folder + "/.sensei-XXXXXX";
  if (::mkdtemp(name.data()) == nullptr) {
    throw std::runtime_error(file +
                             ": cannot make a temporary folder beside it: " + std::strerror(errno));
  }
  return name;
}

void move_into_place(const std::string& written, const std::string& file) {
  const std::filesystem::path folder = std::filesystem::path(written).parent_path();
  auto cleanup = [&] {
    std::error_code ignored;
    std::filesystem::remove_all(folder, ignored);
  };
  try {
    struct stat st {};
    if (::lstat(written.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0)
      throw std::runtime_error(file + ": nothing was written (is the disk full?)");
    const int fd = ::open(written.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) {
      const std::string reason = std::strerror(errno);
      if (fd >= 0) ::close(fd);
      throw std::runtime_error(file + ": cannot sync the file: " + reason);
    }
    ::close(fd);
    check_output_path(file);
    if (std::rename(written.c_str(), file.c_str()) != 0)
      throw std::runtime_error(file + ": cannot replace: " + std::strerror(errno));
    sync_folder_of(file);
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
}

void write_file_atomically(const std::string& file, const std::string& content) {
  check_output_path(file);
  const std::string temporary = file + ".tmp";
  const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(temporary.c_str(), flags, 0644);
  if (fd < 0 && errno == EEXIST) {
    // Left by a crashed run, or planted: unlink never follows a link, so remove and retry once.
    ::unlink(temporary.c_str());
    fd = ::open(temporary.c_str(), flags, 0644);
  }
  if (fd < 0)
    throw std::runtime_error(temporary + ": cannot open for writing: " + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(temporary.c_str());
    throw std::runtime_error(file + ": " + what + ": " + reason);
  };
  for (std::size_t done = 0; done < content.size();) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot sync the file");
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    throw std::runtime_error(file + ": write failed: " + reason);
  }
  if (std::rename(temporary.c_str(), file.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    throw std::runtime_error(file + ": cannot replace: " + reason);
  }
  sync_folder_of(file);
}

}  // namespace sensei::engine
