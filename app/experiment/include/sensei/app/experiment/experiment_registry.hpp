#pragma once
/// \file
/// \brief The experiments `sensei experiment NAME` runs, by name: each an entry with its name,
/// one line of help and its run function (experiment_registry.cpp lists them, in the order the
/// command's help shows them). Formats: docs/formats.md, "Experiment directory".

#include <functional>
#include <string>
#include <vector>

namespace sensei::app::experiment {

struct ExperimentOptions;  // experiment.hpp

/// \brief One experiment.
struct ExperimentEntry {
  std::string name;  ///< as `sensei experiment NAME` takes it, e.g. "table1"
  std::string help;  ///< one line for the command's help
  /// Runs it from the checked options into options.out; returns the exit code (kExitOk, or
  /// kExitInvalidResult when a table could not be filled); throws InputError on bad input.
  std::function<int(const ExperimentOptions&)> run;
};

/// Every experiment, in the help's order (the seed's first).
const std::vector<ExperimentEntry>& registered_experiments();

/// The experiments' names in registry order.
std::vector<std::string> experiment_names();

/// The names joined by ", " (for help texts and errors).
std::string experiment_name_list();

/// The experiment called `name`, or nullptr.
const ExperimentEntry* find_experiment(const std::string& name);

}  // namespace sensei::app::experiment
