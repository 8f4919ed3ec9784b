#include "sensei/engine/json_reader.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"

namespace sensei::engine {
namespace {

std::string type_name(const nlohmann::json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_object()) return "an object";
  if (v.is_array()) return "an array";
  if (v.is_boolean()) return "a boolean";
  return "null";
}

std::string join_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

// A scalar as JSON text; bytes that are not UTF-8 (or a character cut by a preview) print as
// U+FFFD instead of throwing.
std::string dump(const nlohmann::json& v) {
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// Appends a compact JSON rendering of `v` to `out`, stopping once `out` holds more than `limit`
// characters (so a huge or deep value costs no more than a short one).
void preview(const nlohmann::json& v, std::string& out, std::size_t limit, int depth) {
  if (out.size() > limit) return;
  if (depth > 8) {
    out += "...";
    return;
  }
  if (v.is_array()) {
    out += '[';
    bool first = true;
    for (const auto& e : v) {
      if (out.size() > limit) break;
      if (!first) out += ',';
      first = false;
      preview(e, out, limit, depth + 1);
    }
    out += ']';
  } else if (v.is_object()) {
    out += '{';
    bool first = true;
    for (auto it = v.begin(); it != v.end() && out.size() <= limit; ++it) {
      if (!first) out += ',';
      first = false;
      out += dump(nlohmann::json(it.key().substr(0, limit))) + ':';
      preview(it.value(), out, limit, depth + 1);
    }
    out += '}';
  } else if (v.is_string()) {
    out += dump(nlohmann::json(v.get_ref<const std::string&>().substr(0, limit + 1)));
  } else {
    out += dump(v);
  }
}

}  // namespace

nlohmann::json JsonReader::parse_file(const std::string& file) {
  return parse_json_text(read_input_file(file, kMaxJsonFileBytes), file);
}

JsonReader::JsonReader(const nlohmann::json& value, std::string file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

bool JsonReader::has(const std::string& key) const {
  return value_->is_object() && value_->contains(key);
}

JsonReader JsonReader::at(const std::string& key) const {
  if (!value_->is_object()) fail("expected an object with field '" + key + "', got " + describe());
  auto it = value_->find(key);
  if (it == value_->end()) throw InputError(file_, join_path(path_, key), "missing required field");
  return JsonReader(*it, file_, join_path(path_, key));
}

std::optional<JsonReader> JsonReader::maybe(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return at(key);
}

void JsonReader::check_keys(std::initializer_list<const char*> allowed) const {
  if (!value_->is_object()) fail("expected an object, got " + describe());
  for (auto it = value_->begin(); it != value_->end(); ++it) {
    bool known = false;
    for (const char* a : allowed) known = known || it.key() == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(file_, join_path(path_, it.key()),
                       "unknown field (expected one of: " + list + ")");
    }
  }
}

void JsonReader::expect_format(const std::string& format, long version) const {
  if (const auto f = at("format"); f.string() != format) {
    f.fail("expected \"" + format + "\", got " + f.describe());
  }
  if (const auto v = at("version"); v.integer() != version) {
    v.fail("expected " + std::to_string(version) + " (this build reads version " +
           std::to_string(version) + "), got " + v.describe());
  }
}

std::vector<JsonReader> JsonReader::array(std::size_t min_size) const {
  if (!value_->is_array()) fail("expected an array, got " + describe());
  if (value_->size() < min_size) {
    fail("expected an array of at least " + std::to_string(min_size) + " elements, got " +
         std::to_string(value_->size()));
  }
  std::vector<JsonReader> out;
  out.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) {
    out.emplace_back((*value_)[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

double JsonReader::number() const {
  if (!value_->is_number()) fail("expected a number, got " + describe());
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number, got " + describe());
  return v;
}

double JsonReader::positive_number() const {
  const double v = number();
  if (!(v > 0)) fail("expected a positive number, got " + describe());
  return v;
}

double JsonReader::number_in(double lo, double hi) const {
  const double v = number();
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "expected a number in [" << lo << ", " << hi << "], got " << describe();
    fail(s.str());
  }
  return v;
}

long JsonReader::integer() const {
  if (!value_->is_number_integer()) fail("expected an integer, got " + describe());
  return value_->get<long>();
}

std::string JsonReader::string(bool non_empty) const {
  if (!value_->is_string()) fail("expected a string, got " + describe());
  std::string s = value_->get<std::string>();
  if (non_empty && s.empty()) fail("expected a non-empty string, got \"\"");
  return s;
}

std::vector<double> JsonReader::numbers(std::size_t count) const {
  if (!value_->is_array() || value_->size() != count) {
    fail("expected an array of " + std::to_string(count) + " numbers, got " + describe());
  }
  std::vector<double> out;
  for (const auto& element : array()) out.push_back(element.number());
  return out;
}

Eigen::Vector2d JsonReader::vector2() const {
  const auto v = numbers(2);
  return {v[0], v[1]};
}

Eigen::Vector3d JsonReader::vector3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

void JsonReader::fail(const std::string& problem) const {
  throw InputError(file_, path_, problem);
}

std::string JsonReader::describe() const {
  std::string text;
  preview(*value_, text, 60, 0);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  if (value_->is_object() || value_->is_array()) return type_name(*value_) + " " + text;
  return text;
}

}  // namespace sensei::engine
