#include "io/session_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/content_hash.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

Session MakeSession() {
  Session s;
  s.revision = 3;
  s.recording = {"task.json", CalcContentHash("abc"), "pbd-recording", "task", 45, 9.8};
  s.provenance.pbd_version = "0.1.0";
  s.provenance.created_at = "2026-12-12T09:00:00Z";
  s.overrides.breakpoints = std::vector<int>{8, 16};
  s.overrides.subtasks.push_back({1, GraspType::kTripod, std::string("peg_2")});
  s.results.digest = CalcContentHash("inputs");
  s.results.objective = 0.0361;
  s.results.candidates = {8, 16, 30};
  Breakpoint g;
  g.frame = 8;
  g.t = 1.7;
  g.kind = Phase::kGrasp;
  g.relative_margin = 0.25;
  g.delta_objective = 0.01;
  g.alternative_frame = 9;
  Breakpoint u = g;
  u.frame = 16;
  u.kind = Phase::kUngrasp;
  u.alternative_frame = -1;
  s.results.breakpoints = {g, u};
  SubtaskResult r;
  r.subtask = 1;
  r.grasp_frame = 8;
  r.ungrasp_frame = 16;
  r.input_digest = CalcContentHash("subtask");
  r.object.id = "peg_2";
  r.object.distance = 0.004;
  GraspRecognition gr;
  gr.frame = 9;
  ContactPoint c;
  c.finger = 1;
  c.segment = 2;
  c.p_WQ = {0.1, 0.2, 0.3};
  c.n_W = {0, 0, 1};
  gr.contacts = {c};
  gr.contact_code = "000010";
  gr.best.notation = "{(1)}";
  gr.best.c_eff = 1;
  gr.best.vfs = {{{1}, 1.0}};
  gr.classification.thumb_abduction = DegToRad(30);
  gr.oppositions.push_back({0, 1, 0.8, OppositionType::kPalm});
  r.grasp = gr;
  r.label = {GraspType::kTripod, 3};
  r.label_overridden = true;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.4, 0, 0.02);
  r.X_WO_grasp = X;
  r.warnings = {"a warning"};
  s.results.subtasks = {r};
  s.acceptance.state = AcceptanceState::kAccepted;
  s.acceptance.by = "ana";
  s.acceptance.digest = s.results.digest;
  return s;
}

TEST(SessionJsonTest, RoundTripsEveryField) {
  const Session s = MakeSession();
  const std::string text = WriteSessionJson(s);
  const Session back = ParseSessionJson(text, "s.json");
  EXPECT_EQ(WriteSessionJson(back), text);
  EXPECT_EQ(back.revision, 3);
  ASSERT_TRUE(back.overrides.breakpoints.has_value());
  EXPECT_EQ(*back.overrides.breakpoints, std::vector<int>({8, 16}));
  ASSERT_EQ(back.overrides.subtasks.size(), 1u);
  EXPECT_EQ(back.overrides.subtasks[0].grasp_label, GraspType::kTripod);
  EXPECT_EQ(back.results.breakpoints[0].alternative_frame, 9);
  EXPECT_EQ(back.results.breakpoints[1].alternative_frame, -1);
  ASSERT_TRUE(back.results.subtasks[0].grasp.has_value());
  EXPECT_NEAR(*back.results.subtasks[0].grasp->classification.thumb_abduction, DegToRad(30), 1e-12);
  EXPECT_EQ(back.results.subtasks[0].grasp->oppositions[0].type, OppositionType::kPalm);
  EXPECT_EQ(back.acceptance.state, AcceptanceState::kAccepted);
  EXPECT_THAT(text, HasSubstr("\"thumb_abduction_deg\": 29.99999"));  // degrees in the file
}

TEST(SessionJsonTest, UnknownKeysAndBadValuesAreErrorsNamingTheField) {
  const std::string text = WriteSessionJson(MakeSession());
  auto expect = [&](const std::string& from, const std::string& to, const std::string& message) {
    std::string t = text;
    const size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      ParseSessionJson(t, "s.json");
      ADD_FAILURE() << "expected InputError for " << to;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  };
  expect("\"revision\": 3", "\"revision\": 3, \"colour\": 1", "unknown key 'colour'");
  expect("\"grasp_label\": \"tripod\"", "\"grasp_label\": \"fist\"", "grasp label 'fist': expected one of cylindrical_power");
  expect("\"state\": \"accepted\"", "\"state\": \"maybe\"", "unknown acceptance state 'maybe'");
  expect("\"version\": 1", "\"version\": 2", "field 'version'");
  expect("\"frame\": 8", "\"frame\": 8.5", "results.segmentation.breakpoints[0].frame");
  expect("\"finger\": 1", "\"finger\": 7", "results.subtasks[0].grasp.contacts[0].finger");
}

TEST(SessionJsonTest, OverridesFileNullClearsAndAbsentKeeps) {
  const OverrideEdit e = ParseOverridesJson(
      R"({"format": "pbd-overrides", "version": 1, "breakpoints": null,
          "subtasks": [{"subtask": 2, "grasp_label": null, "grasped_object": "box_2"}, {"subtask": 3}]})",
      "o.json");
  ASSERT_TRUE(e.breakpoints.has_value());
  EXPECT_FALSE(e.breakpoints->has_value());
  ASSERT_EQ(e.subtasks.size(), 2u);
  ASSERT_TRUE(e.subtasks[0].grasp_label.has_value());
  EXPECT_FALSE(e.subtasks[0].grasp_label->has_value());
  EXPECT_EQ(e.subtasks[0].grasped_object->value(), "box_2");
  EXPECT_FALSE(e.subtasks[1].grasp_label.has_value());
  EXPECT_EQ(ParseOverridesJson(WriteOverridesJson(e), "o2.json").subtasks.size(), 2u);
  EXPECT_THROW(ParseOverridesJson(R"({"format": "pbd-overrides", "version": 1, "subtasks": [{"subtask": 2}, {"subtask": 2}]})",
                                  "o.json"),
               InputError);
  EXPECT_THROW(ParseOverridesJson(R"({"format": "pbd-session", "version": 1})", "o.json"), InputError);
}

TEST(ContentHashTest, IsXxh3OfTheBytes) {
  // XXH3-128 of the empty input (xxHash's published test vector).
  EXPECT_EQ(CalcContentHash(""), "xxh3-128:99aa06d3014798d86001c324468d497f");
  EXPECT_NE(CalcContentHash("a"), CalcContentHash("b"));
}

}  // namespace
}  // namespace pbd
