#pragma once
/// \file
/// \brief The error of a bad option of a run (learning, active learning, the main job, an
/// experiment): it names the run and the option (the field of the run's options struct), and the
/// command line reports it under the flag that sets that option.

#include <string>
#include <utility>

#include "sensei/engine/error.hpp"

namespace sensei::app {

/// \brief A bad value of an option of a run, e.g. `samples` of the learning run set to 0.
///
/// An engine::InputError whose `what()` reads "<run> options: <option>: <problem>", so a library
/// user sees which field is wrong. The command line prints "<flag>: <problem>" instead, with the
/// flag from flag_for_option() (cli.cpp), and exits with kExitBadInput as for any bad input.
class OptionError : public engine::InputError {
 public:
  /// \param run the run whose options are checked, e.g. "learn", "active", "demo", "experiment"
  /// \param option the field of its options struct, e.g. "samples", "relative_tie"
  /// \param problem what is wrong, e.g. "expected at least 1, got 0"
  OptionError(const std::string& run, std::string option, std::string problem)
      : engine::InputError(run + " options", option, problem),
        option_(std::move(option)),
        problem_(std::move(problem)) {}

  const std::string& option() const noexcept { return option_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string option_;
  std::string problem_;
};

/// Runs `f` and returns its result. An engine::InputError it raises about `option` (a helper
/// that was given the option's name as the file or the field of its errors, as resolve_asset()
/// and parse_frame_size() are) becomes an OptionError of `run`; other errors pass unchanged.
template <class F>
auto as_option(const std::string& run, const std::string& option, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const OptionError&) {
    throw;
  } catch (const engine::InputError& e) {
    if (e.file() == option) {
      throw OptionError(run, option,
                        e.field().empty() ? e.problem() : e.field() + ": " + e.problem());
    }
    if (e.field() == option) throw OptionError(run, option, "\"" + e.file() + "\": " + e.problem());
    throw;
  }
}

}  // namespace sensei::app
