#include "mesh_checks.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"

namespace sensei::engine::detail {
namespace {

// A header longer than this is not a header: OFF and PLY headers are a few lines.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;

std::string read_prefix(const std::string& file, std::size_t bytes) {
  std::ifstream in(file, std::ios::binary);
  std::string text(bytes, '\0');
  in.read(text.data(), static_cast<std::streamsize>(bytes));
  text.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return text;
}

// A decimal count; saturates at UINT64_MAX. Nullopt when `token` is not all digits.
std::optional<std::uint64_t> parse_count(const std::string& token) {
  if (token.empty() || token.size() > 40) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : token) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    value = value > (UINT64_MAX - digit) / 10 ? UINT64_MAX : value * 10 + digit;
  }
  return value;
}

// `count` items of at least `bytes_each` bytes, saturating.
std::uint64_t bytes_needed(std::uint64_t count, std::uint64_t bytes_each) {
  return bytes_each != 0 && count > UINT64_MAX / bytes_each ? UINT64_MAX : count * bytes_each;
}

std::string more_than(std::uint64_t needed, std::uintmax_t size) {
  return "which needs at least " + std::to_string(needed) + " bytes, but the file has " +
         std::to_string(size) + " (a malformed or truncated header)";
}

void check_cap(const std::string& file, const std::string& field, const std::string& what,
               std::uint64_t count, std::uint64_t max_count) {
  if (count > max_count) {
    throw InputError(file, field,
                     "declares " + std::to_string(count) + " " + what + ", expected at most " +
                         std::to_string(max_count));
  }
}

// OFF (assimp's reading): an optional keyword [ST][C][N][4][n]OFF, with nOFF a dimension, then
// the vertex, face and edge counts. A vertex line holds at least 3 numbers ("0 0 0\n", 6 bytes),
// a face line at least 4 ("3 0 1 2\n", 8 bytes).
void check_off(const std::string& file, std::uintmax_t size, std::uint64_t max_count) {
  std::istringstream in(read_prefix(file, kMaxHeaderBytes));
  std::vector<std::string> tokens;
  std::string line;
  while (tokens.size() < 4 && std::getline(in, line)) {
    std::istringstream words(line.substr(0, line.find('#')));
    for (std::string w; tokens.size() < 4 && words >> w;) tokens.push_back(w);
  }
  std::size_t next = 0;
  if (!tokens.empty() && tokens[0].size() >= 3 &&
      tokens[0].compare(tokens[0].size() - 3, 3, "OFF") == 0) {
    const bool dimension = tokens[0].size() >= 4 && tokens[0][tokens[0].size() - 4] == 'n';
    next = dimension ? 2 : 1;
  }
  const auto vertices = next < tokens.size() ? parse_count(tokens[next]) : std::nullopt;
  const auto faces = next + 1 < tokens.size() ? parse_count(tokens[next + 1]) : std::nullopt;
  if (!vertices || !faces) {
    throw InputError(file, "OFF header",
                     "expected \"OFF\" and the vertex, face and edge counts, got no counts");
  }
  check_cap(file, "OFF header vertex count", "vertices", *vertices, max_count);
  check_cap(file, "OFF header face count", "faces", *faces, max_count);
  const std::uint64_t for_vertices = bytes_needed(*vertices, 6);
  if (for_vertices > size) {
    throw InputError(
        file, "OFF header vertex count",
        "declares " + std::to_string(*vertices) + " vertices, " + more_than(for_vertices, size));
  }
  const std::uint64_t needed = for_vertices + bytes_needed(*faces, 8);
  if (needed > size) {
    throw InputError(file, "OFF header face count",
                     "declares " + std::to_string(*vertices) + " vertices and " +
                         std::to_string(*faces) + " faces, " + more_than(needed, size));
  }
}

// Bytes of one PLY scalar in a binary file; 1 for a type PLY does not define (assimp refuses it).
std::uint64_t ply_type_bytes(const std::string& type) {
  static const std::map<std::string, std::uint64_t> kBytes = {
      {"char", 1},   {"int8", 1},    {"uchar", 1},  {"uint8", 1},  {"short", 2}, {"int16", 2},
      {"ushort", 2}, {"uint16", 2},  {"int", 4},    {"int32", 4},  {"uint", 4},  {"uint32", 4},
      {"float", 4},  {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = kBytes.find(type);
  return it == kBytes.end() ? 1 : it->second;
}

// PLY: every element's declared count times the fewest bytes one instance takes (binary: its
// scalars, and each list's count; ASCII: 2 bytes, a digit and a separator, per property) must fit
// in the bytes after end_header.
void check_ply(const std::string& file, std::uintmax_t size, std::uint64_t max_count) {
  const std::string head = read_prefix(file, kMaxHeaderBytes);
  const std::size_t end = head.find("end_header");
  if (end == std::string::npos) {
    throw InputError(file, "PLY header",
                     "expected \"end_header\" within the first " +
                         std::to_string(kMaxHeaderBytes / 1024) + " KiB");
  }
  std::istringstream in(head.substr(0, end));
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t bytes = 0;  // the fewest bytes of one instance
  };
  std::vector<Element> elements;
  bool ascii = true;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string kind;
      words >> kind;
      ascii = kind == "ascii";
    } else if (keyword == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      const auto parsed = parse_count(count);
      if (!parsed) {
        throw InputError(file, "PLY header element " + e.name,
                         "expected a count of digits, got \"" + count + "\"");
      }
      e.count = *parsed;
      check_cap(file, "PLY header element " + e.name, e.name + " instances", e.count, max_count);
      elements.push_back(e);
    } else if (keyword == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      if (type == "list") words >> type;  // the list's count type; its entries may be none
      elements.back().bytes += ascii ? 2 : ply_type_bytes(type);
    }
  }
  const std::size_t data_start = std::min<std::size_t>(head.find('\n', end), head.size());
  const std::uint64_t data = size > data_start ? size - data_start - 1 : 0;
  std::uint64_t needed = 0;
  for (const Element& e : elements) {
    const std::uint64_t add =
        bytes_needed(e.count, std::max<std::uint64_t>(e.bytes, ascii ? 1 : 0));
    needed = needed > UINT64_MAX - add ? UINT64_MAX : needed + add;
    if (needed > data) {
      throw InputError(file, "PLY header element " + e.name,
                       "declares " + std::to_string(e.count) + " " + e.name + " instances, " +
                           more_than(needed, data) + " after end_header");
    }
  }
}

// Binary STL: a 32-bit triangle count at byte 80, taken as binary (before any "solid" text test)
// exactly when 84 + 50 * count is the file's size, as assimp decides; otherwise ASCII, without
// counts. The count then always fits the size; only the cap can refuse it.
void check_stl(const std::string& file, std::uintmax_t size, std::uint64_t max_count) {
  const std::string head = read_prefix(file, 84);
  if (head.size() < 84) return;
  std::uint32_t count = 0;
  std::memcpy(&count, head.data() + 80, sizeof count);  // little-endian, as x86
  if (84 + 50ull * count == size) {
    check_cap(file, "STL header triangle count", "triangles", count, max_count);
  }
}

// Collada: every count, stride, offset and set attribute sizes an array assimp reserves; each
// counted value takes at least 2 bytes of the file ("0 "). Streams the file in 1 MiB blocks.
void check_collada(const std::string& file, std::uintmax_t size, std::uint64_t max_count) {
  static const char* const kNames[] = {"count", "stride", "offset", "set"};
  std::ifstream in(file, std::ios::binary);
  constexpr std::size_t kBlock = 1 << 20, kLookaround = 256;
  std::string window;
  std::size_t scanned = 0, line = 1;
  for (bool eof = false; !eof;) {
    const std::size_t old = window.size();
    window.resize(old + kBlock);
    in.read(window.data() + old, kBlock);
    window.resize(old + static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    eof = !in;
    const std::size_t limit =
        eof ? window.size() : (window.size() > kLookaround ? window.size() - kLookaround : 0);
    for (std::size_t i = scanned; i < limit; ++i) {
      if (window[i] == '\n') ++line;
      if (i == 0 || !std::isspace(static_cast<unsigned char>(window[i - 1]))) continue;
      for (const char* name : kNames) {
        const std::size_t n = std::strlen(name);
        if (window.compare(i, n, name) != 0) continue;
        std::size_t j = i + n;
        while (j < window.size() && std::isspace(static_cast<unsigned char>(window[j]))) ++j;
        if (j >= window.size() || window[j] != '=') continue;
        ++j;
        while (j < window.size() && std::isspace(static_cast<unsigned char>(window[j]))) ++j;
        if (j >= window.size() || (window[j] != '"' && window[j] != '\'')) continue;
        std::size_t k = ++j;
        while (k < window.size() && std::isdigit(static_cast<unsigned char>(window[k]))) ++k;
        const auto value = parse_count(window.substr(j, std::min<std::size_t>(k - j, 41)));
        if (!value) continue;
        const std::size_t tag = window.rfind('<', i);
        std::string element = tag == std::string::npos ? "" : window.substr(tag + 1, i - tag - 1);
        element = element.substr(0, element.find_first_of(" \t\r\n"));
        const std::string field =
            "line " + std::to_string(line) + " <" + element + "> " + std::string(name);
        check_cap(file, field, "values", *value, max_count);
        if (bytes_needed(*value, 2) > size) {
          throw InputError(file, field,
                           "declares " + std::string(name) + "=\"" + std::to_string(*value) +
                               "\", " + more_than(bytes_needed(*value, 2), size));
        }
      }
    }
    scanned = limit;
    if (scanned > kLookaround) {  // keep some text before `scanned` to name the element
      window.erase(0, scanned - kLookaround);
      scanned = kLookaround;
    }
  }
}

// glTF: buffers in other files are read whole by assimp, so each must be a regular file within
// the mesh limit too (data: URIs are inside the file, whose size is already bounded).
void check_gltf(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  const nlohmann::json document = nlohmann::json::parse(in, nullptr, false);
  if (!document.is_object() || !document.contains("buffers") || !document["buffers"].is_array())
    return;  // assimp reports what is wrong
  const std::filesystem::path folder = std::filesystem::path(file).parent_path();
  const auto& buffers = document["buffers"];
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    if (!buffers[i].is_object() || !buffers[i].contains("uri") || !buffers[i]["uri"].is_string())
      continue;
    const std::string uri = buffers[i]["uri"];
    if (uri.rfind("data:", 0) == 0) continue;
    try {
      check_input_file((folder / uri).string(), kMaxMeshFileBytes);
    } catch (const InputError& e) {
      throw InputError(file, "buffers[" + std::to_string(i) + "].uri", e.what());
    }
  }
}

}  // namespace

void check_declared_counts(const std::string& file, const std::string& format, std::uintmax_t size,
                           std::uint64_t max_count) {
  if (format == "off") check_off(file, size, max_count);
  if (format == "ply") check_ply(file, size, max_count);
  if (format == "stl") check_stl(file, size, max_count);
  if (format == "dae") check_collada(file, size, max_count);
  if (format == "gltf") check_gltf(file);
}

}  // namespace sensei::engine::detail
