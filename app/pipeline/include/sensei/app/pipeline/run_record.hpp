#pragma once
/// \file
/// \brief The run record `DIR/run.json` of a run folder (`sensei active`, `sensei demo`;
/// docs/formats.md, "Run record"): the command, the scene's file and hash, the seed and every
/// setting that changes what a recording or a result would be, written atomically when the run
/// starts and again, with the files the run wrote, when it ends. A re-run into the folder is
/// refused when the recordings it would reuse were made with other settings, and removes at its
/// end the earlier run's outputs it did not write again.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace sensei::app::pipeline {

/// \brief One setting of a run as its record keeps it.
struct RunSetting {
  std::string name;      ///< its key in run.json, e.g. "oracle_noise"
  nlohmann::json value;  ///< its value
  std::string flag;      ///< the command-line flag that sets it, e.g. "--oracle-noise"
};

/// \brief What a run says about itself when it starts.
struct RunStart {
  std::string command;     ///< "active", "demo", "experiment NAME" or "experiment merge"
  std::string dir;         ///< the run folder (created when missing)
  std::string scene_file;  ///< the scene file as resolved
  std::string scene_name, scene_hash;
  std::uint64_t seed = 1;
  /// The settings a recording of this run depends on: a re-run whose value differs may not reuse
  /// the folder's recordings (check_run_record).
  std::vector<RunSetting> recording;
  /// The settings that change a result but no recording (learning, plans, pictures). Settings
  /// that change only the speed (threads) are in neither list.
  std::vector<RunSetting> result;
  /// The folder holding the recordings a re-run reuses (relative to `dir`, e.g. "demos"); empty:
  /// this record checks no recording (another record, in a subfolder, does).
  std::string recordings;
  /// Subfolders of `dir` whose outputs another run record owns (e.g. "active" of a demo run).
  std::vector<std::string> owned_elsewhere;
  bool fresh = false;             ///< the run reuses no recording (--fresh)
  bool reuse_recordings = false;  ///< --reuse-recordings: reuse them whatever the settings
};

/// Refuses this run when `start.dir` holds another command's run (its record's "command",
/// e.g. "demo" against "active"; field "command"), whose outputs this run's end would remove,
/// unless `fresh`. Refuses it too when it would reuse recordings of `start.dir` made with other
/// settings:
/// throws InputError naming DIR/run.json, the setting, its old and new values, its flag and
/// --reuse-recordings, the flag that allows it. Nothing is refused without recordings, with equal
/// settings, `fresh` or `reuse_recordings`. A folder with recordings but no readable run record
/// (written before records existed, or by hand) has unknown settings and is refused too. Reads
/// only.
void check_run_record(const RunStart& start);

/// \brief A run's record from its start to its end.
class RunRecord {
 public:
  /// Checks check_run_record (throws InputError naming DIR/run.json and the flag), creates
  /// the folder and writes DIR/run.json (temp + rename) with `complete` false, the settings,
  /// the differences `reuse_recordings` allowed and the earlier run's outputs still to be
  /// checked, so that an interrupted run loses none of them.
  explicit RunRecord(const RunStart& start);

  /// At the run's end: every file of the earlier record's `outputs` (and `earlier_outputs`) that
  /// this run neither wrote again nor `kept` (paths relative to the folder or absolute, e.g.
  /// reused recordings) is removed, except a live person's recordings, which are kept and named
  /// on `progress`; then DIR/run.json is written with `complete` true and this run's outputs
  /// (every file under the folder written since the start, and `kept`). Returns the removed
  /// files (relative paths).
  std::vector<std::string> finish(const std::vector<std::string>& kept,
                                  const std::function<void(const std::string&)>& progress);

  const nlohmann::json& document() const { return document_; }

 private:
  struct Stamp {
    std::uintmax_t inode = 0;
    std::filesystem::file_time_type mtime;
  };
  RunStart start_;
  nlohmann::json document_;
  std::vector<std::string> earlier_;             // the earlier run's outputs (relative)
  std::map<std::string, Stamp> earlier_stamps_;  // as they were at the start
  std::filesystem::file_time_type started_;
};

/// The record's file in run folder `dir`: DIR/run.json.
std::string run_record_file(const std::string& dir);

/// The files an active run's `questions` (active.json) took from an earlier run: each reused
/// recording and the files beside it of the same stem (the oracle's `.plan.csv`, `.input.json`).
std::vector<std::string> reused_files(const nlohmann::json& questions);

}  // namespace sensei::app::pipeline
