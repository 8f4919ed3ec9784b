// The one recording-usability rule (app/method/recording_use.hpp) on hand-built recordings:
// each broken rule gives its field, the first broken one wins, and a usable recording passes
// (in-process, milliseconds).
#include "sensei/app/method/recording_use.hpp"

#include <gtest/gtest.h>

#include "../../engine/test_scenes.hpp"
#include "sensei/engine/error.hpp"

namespace sensei::app::method {
namespace {

using capture::Demonstration;
using engine::testing::load_scene_json;
using engine::testing::minimal_scene_json;

Demonstration usable(const engine::Scene& scene) {
  Demonstration d;
  d.file = "take.demo";
  d.complete = true;
  d.status = capture::TakeStatus::kFinished;
  d.checksum_matches = true;
  d.scene_hash = capture::scene_hash(scene);
  return d;
}

TEST(RecordingUse, AFinishedUneditedRecordingOfTheSceneIsUsable) {
  const engine::Scene scene = load_scene_json(minimal_scene_json());
  EXPECT_FALSE(recording_problem(usable(scene), &scene));
  EXPECT_FALSE(recording_problem(usable(scene)));
  EXPECT_NO_THROW(require_usable_recording(usable(scene), &scene));
}

TEST(RecordingUse, EachBrokenRuleNamesItsField) {
  const engine::Scene scene = load_scene_json(minimal_scene_json());
  Demonstration cut = usable(scene);
  cut.complete = false;
  ASSERT_TRUE(recording_problem(cut));
  EXPECT_EQ(recording_problem(cut)->field, "");
  EXPECT_NE(recording_problem(cut)->problem.find("no end record"), std::string::npos);

  Demonstration discarded = usable(scene);
  discarded.status = capture::TakeStatus::kDiscarded;
  ASSERT_TRUE(recording_problem(discarded));
  EXPECT_EQ(recording_problem(discarded)->field, "end.status");
  EXPECT_NE(recording_problem(discarded)->problem.find("\"discarded\""), std::string::npos);

  Demonstration edited = usable(scene);
  edited.checksum_matches = false;
  ASSERT_TRUE(recording_problem(edited));
  EXPECT_EQ(recording_problem(edited)->field, "end.checksum");

  Demonstration elsewhere = usable(scene);
  elsewhere.scene_hash = "0123456789abcdef";
  EXPECT_FALSE(recording_problem(elsewhere));  // no scene given: the hash is not checked
  ASSERT_TRUE(recording_problem(elsewhere, &scene));
  EXPECT_EQ(recording_problem(elsewhere, &scene)->field, "scene_hash");
}

TEST(RecordingUse, TheFirstBrokenRuleWinsAndTheErrorNamesTheFile) {
  const engine::Scene scene = load_scene_json(minimal_scene_json());
  Demonstration d = usable(scene);
  d.status = capture::TakeStatus::kInterrupted;
  d.checksum_matches = false;
  EXPECT_EQ(recording_problem(d, &scene)->field, "end.status");
  try {
    require_usable_recording(d, &scene, " (the run names it)");
    FAIL() << "no error";
  } catch (const engine::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("take.demo"), std::string::npos) << what;
    EXPECT_NE(what.find("end.status"), std::string::npos) << what;
    EXPECT_NE(what.find("(the run names it)"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace sensei::app::method
