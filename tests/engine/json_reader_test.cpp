// JsonReader::parse_file: every malformed document is a one-line InputError naming the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::engine {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto file = std::filesystem::temp_directory_path() /
                    ("sensei-json-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(file, std::ios::binary) << text;
  return file.string();
}

std::string error_of(const std::string& file) {
  try {
    JsonReader::parse_file(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, MalformedDocumentsAreInputErrorsNamingTheFile) {
  const std::string cut = write_temp("cut.json", "{\"format\": \"sensei-task\",\n \"version\"");
  EXPECT_NE(error_of(cut).find(cut + ": line 2 column"), std::string::npos) << error_of(cut);
  // Found by the script fuzzer: a number too large for a double is out_of_range, not a
  // parse_error, in nlohmann::json; it must still be an InputError.
  const std::string huge = write_temp("huge.json", "{\"version\": 1" + std::string(400, '7') + "}");
  EXPECT_NE(error_of(huge).find(huge + ": line 1 column 13: the number 17777"), std::string::npos)
      << error_of(huge);
  EXPECT_NE(error_of("/nonexistent/x.json").find("cannot open"), std::string::npos);
}

}  // namespace
// A key given twice would silently keep its last value; a number beyond a double's range was an
// error without its place.
std::string parse_error(const std::string& text, const std::string& where = "") {
  try {
    parse_json_text(text, "f.json", where);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(JsonText, ADuplicateKeyIsRefusedByItsPath) {
  EXPECT_NE(parse_error(R"({"values": {"L1": 1, "L1": 2}})").find("values.L1: duplicate key"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"a": [1, {"b": 2}, {"c": 1, "c": 1}]})").find("a[2].c: duplicate key"),
            std::string::npos);
  // The same key in two objects is no duplicate.
  EXPECT_EQ(parse_error(R"({"a": [{"b": 1}, {"b": 2}], "b": {"b": 3}})"), "accepted");
  EXPECT_NE(parse_error(R"({"x": 1, "x": 1})", "line 3").find("line 3 x: duplicate"),
            std::string::npos);
}

TEST(JsonText, ANumberBeyondADoubleIsRefusedWithItsPlace) {
  const std::string e = parse_error("{\n  \"a\": [1, 1e999]\n}");
  EXPECT_NE(e.find("line 2 column 12: the number 1e999 is out of a double's range"),
            std::string::npos)
      << e;
  EXPECT_EQ(parse_error(R"({"s": "1e999", "n": -1.5e300})"), "accepted");
}

}  // namespace sensei::engine
