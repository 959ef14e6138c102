#include "sessions/example_recordings.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/units.h"
#include "sessions/pipeline.h"
#include "sessions/recording_info.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

// The committed example recordings are exactly what the project's code generates.
TEST(ExampleRecordingsTest, CommittedFilesAreRegeneratedByteForByte) {
  const auto dir = testing::MakeTempDir("example_recordings");
  const auto written = GenerateExampleRecordings(dir);
  ASSERT_FALSE(written.empty());
  for (const auto& path : written) {
    const auto committed = testing::AssetDir() / "recordings" / path.filename();
    ASSERT_TRUE(std::filesystem::exists(committed))
        << committed << " is missing: run `pbd generate-assets --assets assets`";
    EXPECT_EQ(testing::ReadFile(path), testing::ReadFile(committed))
        << committed << " differs from the generator's output: run `pbd generate-assets --assets assets`";
  }
}

TEST(ExampleRecordingsTest, InfoDescribesTheBundledRecording) {
  const auto path = testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json";
  const RecordingInfo info = CalcRecordingInfo(path, {});
  EXPECT_EQ(info.format, RecordingFormat::kPbdJson);
  EXPECT_EQ(info.summary.num_frames, 721);
  EXPECT_NEAR(info.summary.rate, 120.0, 1e-6);
  EXPECT_EQ(info.summary.gaps, 0);
  ASSERT_EQ(info.summary.objects.size(), 1u);
  EXPECT_EQ(info.summary.objects[0].tracked_frames, 721);
  EXPECT_TRUE(info.summary.validation.limit_violations.empty());
  const std::string text = FormatRecordingInfo(info);
  EXPECT_THAT(text, HasSubstr("hand        right, length 18.9 cm, breadth 8.6 cm"));
  EXPECT_THAT(text, HasSubstr("tracked at 721 frames, before/after pose"));
  EXPECT_THAT(text, HasSubstr("warnings    none"));
}

// The bundled pick-and-place's grasp is Kang's grasp of the 3.3 cm cylinder (§5.7.1 Table 7
// expt 2): a type 2 coal-hammer — VFs {(0)(1)(2345)} with C_eff inside Table 9's 0.528 ± 0.017,
// the thumb abducted beyond the 20° threshold — with every segment touching and no interpenetration,
// with and without the §6.3.1 adjustment.
TEST(ExampleRecordingsTest, TheBundledGraspIsRecognisedAsKangsThickCylinderGrasp) {
  const PipelineInputs inputs = LoadPipelineInputs(testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json");
  for (bool adjust : {false, true}) {
    SCOPED_TRACE(adjust ? "adjusted" : "as tracked");
    PipelineParams params;
    params.adjust_hand_pose = adjust;
    const SessionResults r = RunPipeline(inputs, {}, params, PbdVersion());
    ASSERT_EQ(r.subtasks.size(), 1u);
    ASSERT_TRUE(r.subtasks[0].grasp.has_value());
    const GraspRecognition& g = *r.subtasks[0].grasp;
    EXPECT_EQ(g.classification.label.type, GraspType::kCoalHammerType2);
    EXPECT_EQ(g.best.notation, "{(0)(1)(2345)}");
    EXPECT_NEAR(g.best.c_eff, 0.528, 0.017);
    EXPECT_EQ(g.contact_code, "111111");
    EXPECT_EQ(g.n1, 16);
    ASSERT_TRUE(g.classification.thumb_abduction.has_value());
    EXPECT_GT(*g.classification.thumb_abduction, DegToRad(45.0));
    EXPECT_TRUE(r.subtasks[0].warnings.empty()) << r.subtasks[0].warnings[0];
    EXPECT_LE(g.adjustment_angle, DegToRad(2.5));
  }
}

}  // namespace
}  // namespace pbd
