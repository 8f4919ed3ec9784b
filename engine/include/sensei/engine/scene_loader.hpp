#pragma once
/// \file
/// \brief Reading scene files (`docs/formats.md`, "Scene").

#include <string>

#include "sensei/engine/json_reader.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::engine {

/// Loads and validates a scene file (JSON, `"format": "sensei-scene"`, `"version": 1`). Mesh
/// files are resolved relative to the scene file's folder and loaded.
///
/// Throws InputError naming the file, the field, what was expected and what was found for every
/// problem: syntax, a missing or unknown field, a wrong type or range, duplicate names, a mesh
/// that cannot be loaded. Nothing is returned half-loaded.
Scene load_scene(const std::string& file);

/// Reads a probe pose in the parametrisation of `kind` (as the scene's `start`): 5DoF
/// `{"position": [x, y, z], "axis": [dx, dy, dz]}` (axis non-zero), SE(2)
/// `{"position": [x, y], "theta_deg": t}`. Throws InputError naming file and field.
Pose read_probe_pose(const JsonReader& reader, ProbeKind kind);

}  // namespace sensei::engine
