#pragma once
/// \file
/// \brief The settings of the `person` expert (the person model of live/person_model.hpp, a
/// headless model of a person at the live window's keyboard) and their checks: plain values, so
/// that runs, records and reports name them without the live window's library.

#include <cstdint>
#include <string>

namespace sensei::app::method {

/// \brief How the modelled person sees, moves and trembles (live/person_model.hpp gives the model).
struct PersonModelSettings {
  double delay = 0.25;                ///< reaction delay (s, >= 0, finite)
  double tremor = 0.02;               ///< probability per step of one flipped key, in [0, 1)
  double position_tolerance = 0.005;  ///< m (> 0): smaller tip offsets are not corrected
  double angle_tolerance = 0.05;      ///< rad (> 0): smaller shaft or heading turns are not
  double move_limit = 0.5;            ///< the longest single key press of a move (s, > 0)
  int max_keys = 2;                   ///< motion keys held at once on purpose (1 to 6)
  double give_up = 120.0;             ///< s of simulated time after which the person finishes
  std::uint64_t seed = 1;             ///< with the question number, seeds every random draw
};

/// Throws std::invalid_argument naming the first setting out of range (the ranges above).
void check_person_settings(const PersonModelSettings& settings);
/// The same for a run's options: throws OptionError(run, option, ...) naming the option of the
/// commands' flags (person_delay, person_tremor, person_precision, person_give_up; move_limit
/// and max_keys have no flag and are reported as person_move_limit, person_max_keys).
void check_person_options(const PersonModelSettings& settings, const std::string& run);

/// The device name a person-model take is recorded under: "person(delay=..., tremor=...,
/// precision=... m/... rad, seed=...)"; equal names mean equal settings (move_limit, max_keys
/// and give_up included).
std::string person_device_name(const PersonModelSettings& settings);

}  // namespace sensei::app::method
