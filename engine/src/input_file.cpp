#include "sensei/engine/input_file.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <system_error>
#include <vector>

#include "sensei/engine/error.hpp"

namespace sensei::engine {
namespace {

std::string megabytes(std::uintmax_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

// "line L column C" of byte `offset` of `text` (1-based), after `where` when given.
std::string position(const std::string& text, std::size_t offset, const std::string& where) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  if (!where.empty() && line == 1) return where + " column " + std::to_string(column);
  const std::string at = "line " + std::to_string(line) + " column " + std::to_string(column);
  return where.empty() ? at : where + " " + at;
}

// Calls `at(i)` for every byte i of `text` outside JSON strings, in order, until it returns an
// offset other than npos, which is returned (npos when none does). `at` may return i's own
// offset, or skip ahead by setting `i` (passed by reference) to the last byte it consumed.
template <class At>
std::size_t scan_outside_strings(const std::string& text, At&& at) {
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (const std::size_t found = at(i); found != std::string::npos) {
      return found;
    }
  }
  return std::string::npos;
}

// The offset of the first bracket that opens a value nested deeper than kMaxJsonDepth, or npos.
std::size_t too_deep(const std::string& text) {
  int depth = 0;
  return scan_outside_strings(text, [&](std::size_t& i) {
    const char c = text[i];
    if ((c == '[' || c == '{') && ++depth > kMaxJsonDepth) return i;
    if (c == ']' || c == '}') --depth;
    return std::string::npos;
  });
}

// The offset of the first number outside strings that a double cannot hold (1e999), or npos.
std::size_t overflowing_number(const std::string& text) {
  return scan_outside_strings(text, [&](std::size_t& i) {
    const char c = text[i];
    if (c != '-' && !(c >= '0' && c <= '9')) return std::string::npos;
    std::size_t end = i;
    while (end < text.size() && std::strchr("+-.eE0123456789", text[end]) != nullptr) ++end;
    const std::string token = text.substr(i, end - i);
    if (!std::isfinite(std::strtod(token.c_str(), nullptr))) return i;
    i = end - 1;
    return std::string::npos;
  });
}

// A parser callback that refuses an object with a key twice (nlohmann keeps the last silently),
// naming the key's path ("a.b[2].c").
class DuplicateKeys {
 public:
  DuplicateKeys(const std::string& file, const std::string& where) : file_(file), where_(where) {}
  bool operator()(int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start || event == Event::array_start) {
      element_starts();
      frames_.push_back({event == Event::array_start, -1, {}, {}});
    } else if (event == Event::object_end || event == Event::array_end) {
      if (!frames_.empty()) frames_.pop_back();
    } else if (event == Event::key) {
      Frame& frame = frames_.back();
      frame.key = parsed.get<std::string>();
      if (!frame.keys.insert(frame.key).second) {
        const std::string at = where_.empty() ? "" : where_ + " ";
        throw InputError(file_, at + path(), "duplicate key (the object has it twice)");
      }
    } else if (event == Event::value) {
      element_starts();
    }
    return true;
  }

 private:
  struct Frame {
    bool array = false;
    int index = -1;
    std::string key;
    std::set<std::string> keys;
  };
  void element_starts() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.array) {
        out += "[" + std::to_string(f.index) + "]";
      } else {
        out += (out.empty() ? "" : ".") + f.key;
      }
    }
    return out;
  }
  const std::string& file_;
  const std::string& where_;
  std::vector<Frame> frames_;
};

}  // namespace

void check_input_file(const std::string& file, std::uintmax_t max_bytes) {
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (error || !std::filesystem::exists(status))
    throw InputError(file, "", "cannot open file for reading (no such file)");
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(file, "",
                     std::filesystem::is_directory(status)
                         ? "expected a file, got a directory"
                         : "expected a regular file, got a FIFO, socket or device");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  if (error) throw InputError(file, "", "cannot read the file's size: " + error.message());
  if (size > max_bytes) {
    throw InputError(file, "",
                     "file of " + std::to_string(size) + " bytes is larger than the limit of " +
                         megabytes(max_bytes));
  }
}

std::string read_input_file(const std::string& file, std::uintmax_t max_bytes) {
  check_input_file(file, max_bytes);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot open file for reading");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file, "", "read error");
  if (text.size() > max_bytes) {  // grew while being read
    throw InputError(file, "", "file is larger than the limit of " + megabytes(max_bytes));
  }
  return text;
}

nlohmann::json parse_json_text(const std::string& text, const std::string& file,
                               const std::string& where) {
  if (const std::size_t at = too_deep(text); at != std::string::npos) {
    throw InputError(file, position(text, at, where),
                     "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  }
  if (const std::size_t at = overflowing_number(text); at != std::string::npos) {
    std::size_t end = at;
    while (end < text.size() && end - at < 40 && std::strchr("+-.eE0123456789", text[end])) ++end;
    throw InputError(file, position(text, at, where),
                     "the number " + text.substr(at, end - at) + " is out of a double's range");
  }
  try {
    return nlohmann::json::parse(text, DuplicateKeys(file, where));
  } catch (const nlohmann::json::parse_error& e) {
    const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    throw InputError(file, position(text, end, where),
                     "invalid JSON (expected a complete JSON document)");
  } catch (const nlohmann::json::exception& e) {
    // Found by tests/fuzz: a number too large for a double (out_of_range.406) is no parse_error.
    std::string what = e.what();
    if (what.size() > 200) what = what.substr(0, 197) + "...";
    throw InputError(file, where, "invalid JSON: " + what);
  }
}

}  // namespace sensei::engine
