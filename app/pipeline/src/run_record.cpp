#include "sensei/app/pipeline/run_record.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <set>

#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"

namespace sensei::app::pipeline {

namespace {

namespace fs = std::filesystem;
using engine::InputError;
using nlohmann::json;

constexpr const char* kFormat = "sensei-run";
constexpr int kRecordVersion = 1;

json settings_object(const std::vector<RunSetting>& settings) {
  json j = json::object();
  for (const auto& s : settings) j[s.name] = s.value;
  return j;
}

// The earlier record, or null when there is none; `problem` says why one is unreadable.
json read_record(const std::string& file, std::string* problem) {
  std::error_code error;
  if (!fs::exists(file, error)) return nullptr;
  try {
    std::ifstream in(file, std::ios::binary);
    json j = json::parse(in);
    if (!j.is_object() || j.value("format", "") != kFormat) {
      *problem = "not a run record (expected \"format\": \"sensei-run\")";
      return nullptr;
    }
    return j;
  } catch (const std::exception& e) {
    *problem = std::string("not a readable run record (") + e.what() + ")";
    return nullptr;
  }
}

bool holds_recordings(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return false;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (entry.path().extension() == ".demo") return true;
  }
  return false;
}

// The folder as a base for relative paths: "D/", "D/." and "D" alike.
fs::path base_of(const fs::path& dir) {
  fs::path base = dir.lexically_normal();
  if (!base.has_filename() && base.has_parent_path()) base = base.parent_path();
  return base;
}

// A path relative to the run folder (lexically), or empty when it lies outside.
std::string relative_to(const fs::path& dir, const std::string& file) {
  const fs::path rel = fs::path(file).lexically_normal().lexically_relative(base_of(dir));
  const std::string s = rel.string();
  if (s.empty() || s == "." || s.rfind("..", 0) == 0) return {};
  return s;
}

// A live person's take (any device but an input script or a person model) is never removed.
bool live_recording(const fs::path& file) {
  if (file.extension() != ".demo") return false;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return false;
  try {
    const json header = json::parse(line);
    const std::string device = header.value("device", "");
    return device.rfind("script:", 0) != 0 && device.rfind("person", 0) != 0;
  } catch (const std::exception&) {
    return true;  // unidentifiable: keep it
  }
}

struct Difference {
  std::string name, flag;
  json old_value, new_value;
};

std::vector<Difference> differences(const json& old_settings, const RunStart& start) {
  std::vector<Difference> out;
  for (const auto& s : start.recording) {
    const bool known = old_settings.is_object() && old_settings.contains(s.name);
    if (known && old_settings.at(s.name) == s.value) continue;
    out.push_back(
        {s.name, s.flag, known ? old_settings.at(s.name) : json("(not recorded)"), s.value});
  }
  return out;
}

// The field and problem check_run_record throws, or an empty problem.
std::pair<std::string, std::string> reuse_problem(const RunStart& start) {
  const fs::path dir(start.dir);
  if (!start.fresh) {
    // Another command's folder: this run's end would remove the outputs it does not write.
    std::string unreadable;
    const json earlier = read_record(run_record_file(start.dir), &unreadable);
    const std::string before =
        earlier.is_null() ? start.command : earlier.value("command", std::string());
    if (before != start.command) {
      return {"command", "the run folder \"" + start.dir + "\" holds the outputs of `sensei " +
                             before + "`, and this run is `sensei " + start.command +
                             "`, whose end would remove them; give another --out"};
    }
  }
  if (start.fresh || start.reuse_recordings || start.recordings.empty() ||
      !holds_recordings(dir / start.recordings))
    return {};
  const std::string allow =
      "pass --reuse-recordings to reuse them anyway, --fresh to record again, or another --out";
  std::string unreadable;
  const json earlier = read_record(run_record_file(start.dir), &unreadable);
  if (earlier.is_null()) {
    return {"", "the run folder \"" + start.dir + "\" holds recordings (" +
                    (dir / start.recordings).string() + ") but " +
                    (unreadable.empty() ? std::string("no run record") : unreadable) +
                    ", so the settings they were made with are unknown; " + allow};
  }
  const auto diff = differences(earlier.value("recording_settings", json::object()), start);
  if (diff.empty()) return {};
  const Difference& d = diff.front();
  std::string more;
  if (diff.size() > 1) {
    more = " (and " + std::to_string(diff.size() - 1) + " more:";
    for (std::size_t k = 1; k < diff.size(); ++k) more += " " + diff[k].name;
    more += ")";
  }
  return {"recording_settings." + d.name,
          "the run folder \"" + start.dir + "\" holds recordings made with " + d.name + " " +
              d.old_value.dump() + ", and this run has " + d.new_value.dump() + " (" + d.flag +
              ")" + more + "; reusing them would label their results with settings they were " +
              "not made with; " + allow};
}

std::vector<std::string> string_list(const json& j) {
  std::vector<std::string> out;
  if (!j.is_array()) return out;
  for (const auto& v : j)
    if (v.is_string()) out.push_back(v.get<std::string>());
  return out;
}

bool stamp_of(const fs::path& file, std::uintmax_t* inode, fs::file_time_type* mtime) {
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  std::error_code error;
  *inode = static_cast<std::uintmax_t>(st.st_ino);
  *mtime = fs::last_write_time(file, error);
  return !error;
}

}  // namespace

std::string run_record_file(const std::string& dir) {
  return (fs::path(dir) / "run.json").string();
}

void check_run_record(const RunStart& start) {
  if (const auto [field, problem] = reuse_problem(start); !problem.empty())
    throw InputError(run_record_file(start.dir), field, problem);
}

RunRecord::RunRecord(const RunStart& start) : start_(start) {
  check_run_record(start);
  const fs::path dir(start.dir);
  std::string unreadable;
  const json earlier = read_record(run_record_file(start.dir), &unreadable);
  json reused_despite = json::array();
  if (!earlier.is_null()) {
    earlier_ = string_list(earlier.value("outputs", json::array()));
    for (const auto& f : string_list(earlier.value("earlier_outputs", json::array())))
      if (std::find(earlier_.begin(), earlier_.end(), f) == earlier_.end()) earlier_.push_back(f);
    if (!start.fresh) {
      // Recordings made under other settings stay so after this run reuses them.
      if (earlier.contains("reused_despite") && earlier["reused_despite"].is_array())
        reused_despite = earlier["reused_despite"];
      if (start.reuse_recordings && holds_recordings(dir / start.recordings) &&
          !start.recordings.empty()) {
        for (const auto& d :
             differences(earlier.value("recording_settings", json::object()), start))
          reused_despite.push_back(
              {{"setting", d.name}, {"old", d.old_value}, {"new", d.new_value}});
      }
    }
  } else if (start.reuse_recordings && !start.fresh && !start.recordings.empty() &&
             holds_recordings(dir / start.recordings)) {
    reused_despite.push_back(
        {{"setting", "(unknown: no run record)"}, {"old", nullptr}, {"new", nullptr}});
  }
  for (const auto& f : earlier_) {
    Stamp s;
    if (stamp_of(dir / f, &s.inode, &s.mtime)) earlier_stamps_[f] = s;
  }
  // Kernel file times lag the clock by up to a scheduler tick: 100 ms of slack.
  started_ = fs::file_time_type::clock::now() - std::chrono::milliseconds(100);
  document_ = {
      {"format", kFormat},
      {"version", kRecordVersion},
      {"command", start.command},
      {"complete", false},
      {"scene", start.scene_name},
      {"scene_file", start.scene_file.empty()
                         ? json(nullptr)
                         : json(fs::absolute(start.scene_file).lexically_normal().string())},
      {"scene_hash", start.scene_hash},
      {"seed", start.seed},
      {"recording_settings", settings_object(start.recording)},
      {"result_settings", settings_object(start.result)},
      {"reuse_recordings", start.reuse_recordings},
      {"reused_despite", reused_despite},
      {"earlier_outputs", earlier_},
      {"outputs", json::array()},
      {"software_version", sensei::app::kVersion}};
  fs::create_directories(dir);
  engine::write_file_atomically(run_record_file(start.dir), document_.dump(2) + "\n");
}

std::vector<std::string> RunRecord::finish(
    const std::vector<std::string>& kept, const std::function<void(const std::string&)>& progress) {
  const fs::path dir(start_.dir);
  std::set<std::string> outputs;
  for (const auto& k : kept) {
    const std::string rel =
        fs::path(k).is_absolute() ? relative_to(fs::absolute(dir), k) : relative_to(dir, k);
    if (!rel.empty()) outputs.insert(rel);
  }
  std::error_code error;
  const std::set<std::string> earlier(earlier_.begin(), earlier_.end());
  for (auto it = fs::recursive_directory_iterator(
           dir, fs::directory_options::skip_permission_denied, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const std::string rel = relative_to(dir, it->path().string());
    if (rel.empty()) continue;
    if (it->is_directory(error)) {
      if (std::find(start_.owned_elsewhere.begin(), start_.owned_elsewhere.end(), rel) !=
          start_.owned_elsewhere.end())
        it.disable_recursion_pending();
      continue;
    }
    if (rel == "run.json") continue;
    std::uintmax_t inode = 0;
    fs::file_time_type mtime;
    if (!stamp_of(it->path(), &inode, &mtime)) continue;
    const auto was = earlier_stamps_.find(rel);
    const bool rewritten = was == earlier_stamps_.end()
                               ? (earlier.count(rel) > 0 || mtime >= started_)
                               : (was->second.inode != inode || was->second.mtime != mtime);
    if (rewritten) outputs.insert(rel);
  }
  std::vector<std::string> removed, live;
  for (const auto& f : earlier_) {
    if (outputs.count(f) > 0) continue;
    const fs::path file = dir / f;
    if (!fs::is_regular_file(file, error)) continue;
    if (live_recording(file)) {
      live.push_back(f);
      continue;
    }
    if (!fs::remove(file, error)) continue;
    removed.push_back(f);
    // Folders the removal left empty (an earlier run's trial or task folder) go too, up to the
    // run folder itself.
    const fs::path base = fs::absolute(dir).lexically_normal();
    for (fs::path parent = fs::absolute(file).lexically_normal().parent_path();
         parent != base && parent.has_relative_path() && fs::is_empty(parent, error) && !error;
         parent = parent.parent_path()) {
      if (!fs::remove(parent, error)) break;
    }
  }
  if (!removed.empty())
    progress("removed " + std::to_string(removed.size()) +
             " outputs of the earlier run that this run did not write (run.json, \"outputs\")");
  for (const auto& f : live)
    progress("kept " + (dir / f).string() +
             ": a person's recording of the earlier run that this run did not use");
  document_["complete"] = true;
  document_["outputs"] = json(std::vector<std::string>(outputs.begin(), outputs.end()));
  for (const auto& f : live) document_["outputs"].push_back(f);
  document_.erase("earlier_outputs");
  document_["removed"] = removed;
  engine::write_file_atomically(run_record_file(start_.dir), document_.dump(2) + "\n");
  return removed;
}

std::vector<std::string> reused_files(const json& questions) {
  std::vector<std::string> files;
  if (!questions.is_array()) return files;
  for (const auto& q : questions) {
    if (!q.is_object() || !q.value("reused", false) || !q.contains("demo")) continue;
    const fs::path demo(q["demo"].get<std::string>());
    const std::string stem = demo.stem().string() + ".";
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(demo.parent_path(), error)) {
      if (entry.path().filename().string().rfind(stem, 0) == 0)
        files.push_back(entry.path().string());
    }
  }
  return files;
}

}  // namespace sensei::app::pipeline
