#include "sensei/engine/error.hpp"

#include <utility>

namespace sensei::engine {
namespace {

std::string compose(const std::string& file, const std::string& field, const std::string& problem) {
  std::string line = file;
  if (!field.empty()) line += ": " + field;
  line += ": " + problem;
  // Keep the message on one line whatever the inputs held.
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return line;
}

}  // namespace

InputError::InputError(std::string file, std::string field, std::string problem)
    : std::runtime_error(compose(file, field, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

}  // namespace sensei::engine
