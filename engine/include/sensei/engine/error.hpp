#pragma once
/// \file
/// \brief The one exception Sensei raises for bad user input.

#include <stdexcept>
#include <string>

namespace sensei::engine {

/// \brief Bad user input: a scene, path, task, recording, script or settings file (or a value in
/// one) that cannot be used.
///
/// `what()` is a single line `"<file>: <field>: <problem>"`; the field part is left out when it
/// is empty. Problems read "expected X, got Y" wherever both are known. Raised before anything is
/// half-built: a loader that throws has produced nothing.
class InputError : public std::runtime_error {
 public:
  /// \param file the file (or command-line flag) the input came from
  /// \param field where in it: a JSON path such as `objects[2].shape.size`, `line 5`, or empty
  /// \param problem what is wrong, e.g. "expected a positive number, got -1"
  InputError(std::string file, std::string field, std::string problem);

  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string problem_;
};

}  // namespace sensei::engine
