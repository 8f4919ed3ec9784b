#pragma once
/// \file
/// \brief Settings of the deformable (soft-body) simulation: the scene's optional `simulation`
/// block (`docs/formats.md`, "Scene"). Every simulated result records the settings it used.

#include <nlohmann/json.hpp>
#include <optional>

#include "sensei/engine/json_reader.hpp"

namespace sensei::engine {

/// \brief Time stepping, meshing and material settings of the soft-body simulation. Defaults are
/// those of the seed's capture set-up as measured on Debian 12's Bullet 3.24
/// (docs/bullet-notes.md).
struct SimulationSettings {
  /// s per simulation step (> 0, <= 0.1). Within a step the probe moves at most half its radius
  /// per substep (more substeps are taken when it would move further), so a longer step does not
  /// let it tunnel through material.
  double time_step = 1.0 / 60.0;
  int substeps = 3;               ///< contact projections per step (1..64)
  int solver_iterations = 4;      ///< Bullet position-solver iterations (1..100)
  double node_spacing = 0.05;     ///< tetrahedral lattice spacing of soft bodies (m, > 0)
  double contact_margin = 0.002;  ///< gap kept between the probe surface and nodes (m, >= 0)
  double stiffness = 0.5;         ///< linear stiffness of a D = 1 object, in (0, 1]; D scales it
  double damping = 0.05;          ///< Bullet damping coefficient in [0, 1]
  double density = 1000.0;        ///< kg/m^3, sets node masses (> 0)
  double probe_speed = 0.1;       ///< m/s at which paths are executed (> 0)
  /// Active region (m, >= 0): in each step only the nodes within this distance of the probe's
  /// axis, or still moving, move; the rest of the body is held for the step. 0: every node of a
  /// body near the probe moves.
  double active_radius = 0.3;

  /// The settings as JSON (the same fields as the scene's `simulation` block).
  nlohmann::json to_json() const;
};

/// Reads a `simulation` block; absent fields keep their defaults. Throws InputError naming the
/// file and field for unknown fields and out-of-range values.
SimulationSettings read_simulation_settings(const std::optional<JsonReader>& block);

}  // namespace sensei::engine
