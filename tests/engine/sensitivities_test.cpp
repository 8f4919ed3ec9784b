#include <gtest/gtest.h>

#include "sensei/engine/error.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

TEST(Sensitivities, ReadsByNameIntoSceneOrder) {
  const std::string file = testing::write_temp_file(
      "s.json", R"({"format": "sensei-sensitivities", "version": 1, "status": "ok",
                   "sensitivities": {"A": 2.5}})");
  const Scene scene = testing::load_scene_json(testing::minimal_scene_json());
  const auto s = sensitivities_for_scene(read_sensitivities(file), scene);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_DOUBLE_EQ(*s[0], 2.5);
  EXPECT_DOUBLE_EQ(*ground_truth_sensitivities(scene)[0], 0.5);
}

TEST(Sensitivities, RejectsUnknownObjectsAndBadValues) {
  const Scene scene = testing::load_scene_json(testing::minimal_scene_json());
  const std::string unknown = testing::write_temp_file(
      "s-unknown.json",
      R"({"format": "sensei-sensitivities", "version": 1, "sensitivities": {"Z": 1}})");
  EXPECT_THROW(sensitivities_for_scene(read_sensitivities(unknown), scene), InputError);
  const std::string negative = testing::write_temp_file(
      "s-neg.json",
      R"({"format": "sensei-sensitivities", "version": 1, "sensitivities": {"A": -1}})");
  try {
    read_sensitivities(negative);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensitivities.A: expected a positive number"),
              std::string::npos)
        << e.what();
  }
  const std::string wrong =
      testing::write_temp_file("s-fmt.json", R"({"format": "x", "version": 1})");
  EXPECT_THROW(read_sensitivities(wrong), InputError);
}

}  // namespace
}  // namespace sensei::engine
