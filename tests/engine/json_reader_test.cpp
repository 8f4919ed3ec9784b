// JsonReader::parse_file: every malformed document is a one-line InputError naming the file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sensei/engine/error.hpp"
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
  EXPECT_NE(error_of(huge).find(huge + ": invalid JSON"), std::string::npos) << error_of(huge);
  EXPECT_NE(error_of("/nonexistent/x.json").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace sensei::engine
