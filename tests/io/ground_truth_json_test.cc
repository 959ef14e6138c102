#include "io/ground_truth_json.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

TaskTruth SampleTruth() {
  TaskSynthesisParams p;
  p.rate = 5;
  p.drop_probability = 0.2;
  for (ManipulationKind k : {ManipulationKind::kPickAndPlace, ManipulationKind::kScrew}) {
    SubtaskSpec s;
    s.kind = k;
    s.manipulation_s = 2.5;
    p.subtasks.push_back(s);
  }
  return MakeTaskDemonstration(p).truth;
}

std::string TruthErrorOf(const std::string& text) {
  try {
    ParseGroundTruthJson(text, "t.truth.json", nullptr);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(GroundTruthJsonTest, RoundTripsExactlyAndDeterministically) {
  const TaskTruth truth = SampleTruth();
  ASSERT_FALSE(truth.dropped.empty());
  const std::string text = WriteGroundTruthJson(truth, "demo");
  EXPECT_EQ(text, WriteGroundTruthJson(SampleTruth(), "demo"));
  std::string name;
  const TaskTruth back = ParseGroundTruthJson(text, "t.truth.json", &name);
  EXPECT_EQ(name, "demo");
  EXPECT_EQ(back.rate, truth.rate);
  EXPECT_EQ(back.seed, truth.seed);
  EXPECT_EQ(back.end, truth.end);
  EXPECT_EQ(back.depart_start, truth.depart_start);
  EXPECT_EQ(back.frame_phase, truth.frame_phase);
  EXPECT_EQ(back.dropped, truth.dropped);
  EXPECT_EQ(back.Breakpoints(), truth.Breakpoints());
  ASSERT_EQ(back.subtasks.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const SubtaskTruth& a = truth.subtasks[i];
    const SubtaskTruth& b = back.subtasks[i];
    EXPECT_EQ(b.kind, a.kind);
    EXPECT_EQ(b.object_id, a.object_id);
    EXPECT_EQ(b.grasp_time, a.grasp_time);
    EXPECT_EQ(b.ungrasp_rest_end, a.ungrasp_rest_end);
    EXPECT_EQ(b.X_WO_after.matrix(), a.X_WO_after.matrix());
    EXPECT_EQ(b.X_OH_grasp.matrix(), a.X_OH_grasp.matrix());
  }
  EXPECT_EQ(back.subtasks[1].kind, ManipulationKind::kScrew);
  // The same again after a file round trip.
  const std::filesystem::path dir = testing::MakeTempDir("ground_truth_json");
  SaveGroundTruthJson(truth, "demo", dir / "d.truth.json");
  EXPECT_EQ(testing::ReadFile(dir / "d.truth.json"), text);
  EXPECT_EQ(LoadGroundTruthJson(dir / "d.truth.json").Breakpoints(), truth.Breakpoints());
}

TEST(GroundTruthJsonTest, ConvertsUnits) {
  nlohmann::json j = nlohmann::json::parse(WriteGroundTruthJson(SampleTruth(), "demo"));
  j["units"] = {{"length", "cm"}, {"time", "ms"}};
  j["subtasks"][0]["grasp_time"] = 1500;
  j["subtasks"][0]["X_WO_before"]["p"] = {10, 20, 0};
  const TaskTruth t = ParseGroundTruthJson(j.dump(), "t.truth.json", nullptr);
  EXPECT_DOUBLE_EQ(t.subtasks[0].grasp_time, 1.5);
  EXPECT_DOUBLE_EQ(t.subtasks[0].X_WO_before.translation().y(), 0.2);
  EXPECT_DOUBLE_EQ(t.rate, 5000.0);  // a rate in 1/ms
}

TEST(GroundTruthJsonTest, RejectsBadInputWithOneLineMessages) {
  const nlohmann::json good = nlohmann::json::parse(WriteGroundTruthJson(SampleTruth(), "demo"));
  {
    nlohmann::json j = good;
    j["extra"] = 1;
    EXPECT_EQ(TruthErrorOf(j.dump()),
              "t.truth.json: unknown key 'extra', expected one of depart_start, dropped, end, format, frame_phase, "
              "rate, recording, seed, subtasks, units, version");
  }
  {
    nlohmann::json j = good;
    j["subtasks"][1]["kind"] = "glue";
    EXPECT_EQ(TruthErrorOf(j.dump()),
              "t.truth.json: field 'subtasks[1].kind': expected \"pick_and_place\", \"insert\" or \"screw\", got "
              "\"glue\"");
  }
  {
    nlohmann::json j = good;
    j["subtasks"][1]["grasp_frame"] = j["subtasks"][0]["ungrasp_frame"];
    const int u = j["subtasks"][0]["ungrasp_frame"].get<int>();
    EXPECT_EQ(TruthErrorOf(j.dump()), "t.truth.json: field 'subtasks[1].grasp_frame': expected a frame in " +
                                     std::to_string(u + 1) + ".." +
                                     std::to_string(good["frame_phase"].size() - 1) + ", got " + std::to_string(u));
  }
  {
    nlohmann::json j = good;
    j["frame_phase"][3] = "resting";
    EXPECT_EQ(TruthErrorOf(j.dump()),
              "t.truth.json: field 'frame_phase[3]': expected one of \"pregrasp\", \"grasp\", \"manipulation\", "
              "\"ungrasp\", \"depart\", got \"resting\"");
  }
  {
    nlohmann::json j = good;
    j["subtasks"][0].erase("X_OH_grasp");
    EXPECT_EQ(TruthErrorOf(j.dump()), "t.truth.json: missing field 'subtasks[0].X_OH_grasp'");
  }
  {
    nlohmann::json j = good;
    j["format"] = "pbd-segmentation";
    EXPECT_EQ(TruthErrorOf(j.dump()), "t.truth.json: field 'format': expected \"pbd-task-truth\", got \"pbd-segmentation\"");
  }
  {
    nlohmann::json j = good;
    j["dropped"] = {3, 3};
    EXPECT_EQ(TruthErrorOf(j.dump()), "t.truth.json: field 'dropped[1]': expected an integer ≥ 4, got 3");
  }
  EXPECT_EQ(TruthErrorOf("{").rfind("t.truth.json: invalid JSON: ", 0), 0u);
  EXPECT_EQ(TruthErrorOf("{").find('\n'), std::string::npos);
}

}  // namespace
}  // namespace pbd
