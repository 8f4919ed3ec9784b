#pragma once
// What recording.cpp, recording_reader.cpp and recording_repair.cpp share (not installed).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "record_file.hpp"
#include "sensei/app/capture/recording.hpp"

namespace sensei::app::capture::detail {

// The end record with its checksum: FNV-1a over every byte before the end record, then over the
// end record as written without the checksum. An edit anywhere in the file changes it.
nlohmann::json end_record_with_checksum(Fnv1a preceding, const nlohmann::json& end);

// Why a command is out of physical bounds (not finite, faster than kMaxProbeSpeed or
// kMaxProbeAngularSpeed); empty when it is within them.
std::string command_problem(const InputCommand& c);

// The voxel model's feature per object (m^3) of the probe's path: the task's start, then the
// steps' poses.
std::vector<double> voxel_features(const engine::Scene& scene,
                                   const std::vector<RecordedStep>& steps,
                                   const engine::Pose& start);

}  // namespace sensei::app::capture::detail
