#pragma once
/// \file
/// \brief Strict reading of Sensei's JSON files with errors that name file, field and problem.

#include <Eigen/Core>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sensei::engine {

/// \brief A view of one JSON value, remembering the file it came from and its path in that file,
/// so that every complaint about it is an InputError naming both.
///
/// Readers never convert silently: a string where a number is expected, a NaN, a missing required
/// field or an unknown field (usually a typo) is an error.
class JsonReader {
 public:
  /// Parses `file` as JSON. Throws InputError naming the line and column of a syntax error, or
  /// that the file cannot be read.
  static nlohmann::json parse_file(const std::string& file);

  /// \param value must outlive the reader
  /// \param file  the file name used in messages
  /// \param path  the JSON path of `value` in that file ("" for the document root)
  JsonReader(const nlohmann::json& value, std::string file, std::string path = "");

  const nlohmann::json& json() const { return *value_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

  /// True when this is an object that has `key`.
  bool has(const std::string& key) const;
  /// The required member `key`; error "missing field" when absent or when this is not an object.
  JsonReader at(const std::string& key) const;
  /// The optional member `key`.
  std::optional<JsonReader> maybe(const std::string& key) const;
  /// Errors on any member not in `allowed`, naming it (catches misspelt fields).
  void check_keys(std::initializer_list<const char*> allowed) const;

  /// Checks the `format` and `version` fields every Sensei file starts with; errors name the
  /// field, what this build reads and what was found.
  void expect_format(const std::string& format, long version) const;

  /// The elements of an array (error when not an array); `min_size` is checked.
  std::vector<JsonReader> array(std::size_t min_size = 0) const;

  /// A finite number.
  double number() const;
  /// A finite number > 0.
  double positive_number() const;
  /// A finite number in [lo, hi].
  double number_in(double lo, double hi) const;
  /// An integer.
  long integer() const;
  /// A string (`non_empty` rejects "").
  std::string string(bool non_empty = true) const;
  /// An array of exactly 2 / 3 finite numbers.
  Eigen::Vector2d vector2() const;
  Eigen::Vector3d vector3() const;

  /// Throws InputError for this value: "<file>: <path>: <problem>".
  [[noreturn]] void fail(const std::string& problem) const;
  /// A short rendering of the value for "got ..." parts of messages (at most ~60 characters).
  std::string describe() const;

 private:
  std::vector<double> numbers(std::size_t count) const;

  const nlohmann::json* value_;
  std::string file_;
  std::string path_;
};

}  // namespace sensei::engine
