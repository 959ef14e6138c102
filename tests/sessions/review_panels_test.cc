// Converters from analysis results to review-panel data (sessions/review_panels.h), and goldens of
// the panels drawn from the bundled pick-and-place recording and a synthesised 3-task.
#include "sessions/review_panels.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/hand_model.h"
#include "core/task_synthesizer.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "sessions/scene_builder.h"
#include "sessions/segment_report.h"
#include "tests/render/golden.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kEllipsis = "\xE2\x80\xA6";

render::PanelRenderer& Panels() {
  static std::unique_ptr<render::PanelRenderer> r = render::PanelRenderer::Make();
  return *r;
}

const SegmentReport& PickAndPlace() {
  static const SegmentReport report =
      CalcSegmentReport(testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json", {}, {});
  return report;
}

struct ThreeTask {
  SynthesizedTask task;
  MotionProfiles profiles;
  SegmentationResult result;
};
const ThreeTask& Synth3() {
  static const ThreeTask t = [] {
    ThreeTask out;
    RandomTaskOptions o;
    o.subtasks = 3;
    o.kinds = {ManipulationKind::kPickAndPlace, ManipulationKind::kInsert, ManipulationKind::kScrew};
    o.seed = 7;
    out.task = MakeTaskDemonstration(MakeRandomTaskParams(o));
    out.profiles = CalcMotionProfiles(out.task.demo, HandModel::Make(out.task.demo.hand));
    out.result = FindSegmentation(out.profiles);
    return out;
  }();
  return t;
}

TEST(ReviewPanelsTest, FrameSetsUseTheTablesNotation) {
  EXPECT_EQ(FormatFrameSet({0, 8}), "{0, " + kEllipsis + ", 8}");
  EXPECT_EQ(FormatFrameSet({9, 9}), "{9}");
  EXPECT_EQ(FormatFrameSet({5, 4}), "");
}

TEST(ReviewPanelsTest, ProfilePanelOfThePickAndPlace) {
  const SegmentReport& r = PickAndPlace();
  const render::ProfilePanelData d = MakeProfilePanelData(r.profiles, r.result);
  const std::size_t n = r.profiles.t.size();
  ASSERT_EQ(d.t.size(), n);
  ASSERT_EQ(d.series.size(), 3u);
  EXPECT_EQ(d.series[0].name, "normalised area");
  EXPECT_EQ(d.series[1].name, "normalised speed");
  EXPECT_EQ(d.series[2].name, "normalised volume sweep rate");
  EXPECT_EQ(d.series[1].values, r.profiles.speed_normalized);
  // Bands: P_1, g_1, M_1, u_1, D — contiguous, covering every frame once.
  const Segmentation& s = r.result.best;
  ASSERT_EQ(d.bands.size(), 5u);
  EXPECT_EQ(d.bands.front().first_frame, 0);
  EXPECT_EQ(d.bands.back().last_frame, static_cast<int>(n) - 1);
  for (std::size_t k = 1; k < d.bands.size(); ++k) EXPECT_EQ(d.bands[k].first_frame, d.bands[k - 1].last_frame + 1);
  EXPECT_EQ(d.bands[1].first_frame, s.breakpoints[0].frame);
  EXPECT_EQ(d.bands[1].last_frame, s.breakpoints[0].frame);
  EXPECT_EQ(d.bands[1].phase, render::PanelPhase::kGrasp);
  EXPECT_EQ(d.bands[2].phase, render::PanelPhase::kManipulation);
  EXPECT_EQ(d.bands[4].phase, render::PanelPhase::kDepart);
  ASSERT_EQ(d.breakpoints.size(), 2u);
  EXPECT_EQ(d.breakpoints[0].frame, s.breakpoints[0].frame);
  EXPECT_EQ(d.breakpoints[0].label, "g\xE2\x82\x81 \xC2\xB7 " + std::to_string(s.breakpoints[0].frame));
  EXPECT_EQ(d.breakpoints[1].label, "u\xE2\x82\x81 \xC2\xB7 " + std::to_string(s.breakpoints[1].frame));
  EXPECT_EQ(d.breakpoints[1].kind, render::PanelPhase::kUngrasp);
  EXPECT_FALSE(d.breakpoints[0].low_confidence);
}

TEST(ReviewPanelsTest, TableAndDiagramOfAThreeTask) {
  const ThreeTask& t = Synth3();
  const Segmentation& s = t.result.best;
  ASSERT_EQ(s.num_subtasks, 3);
  const render::TablePanelData table = MakeClassificationTableData(s);
  ASSERT_EQ(table.columns.size(), 6u);
  EXPECT_EQ(table.columns[1].header, "P_i");
  EXPECT_EQ(table.columns[5].header, "D");
  ASSERT_EQ(table.rows.size(), 4u);
  // Row 1: P_1 = {0, …, g_1 − 1}, g_1, M_1 = {g_1 + 1, …, u_1 − 1}, u_1 (Kang Table 1's form).
  const int g1 = s.breakpoints[0].frame, u1 = s.breakpoints[1].frame;
  EXPECT_THAT(table.rows[0], ElementsAre("1", "{0, " + kEllipsis + ", " + std::to_string(g1 - 1) + "}", "{" + std::to_string(g1) + "}",
                                         "{" + std::to_string(g1 + 1) + ", " + kEllipsis + ", " + std::to_string(u1 - 1) + "}",
                                         "{" + std::to_string(u1) + "}", ""));
  const int u3 = s.breakpoints[5].frame, last = static_cast<int>(t.profiles.t.size()) - 1;
  EXPECT_THAT(table.rows[3], ElementsAre("", "", "", "", "", "{" + std::to_string(u3 + 1) + ", " + kEllipsis + ", " + std::to_string(last) + "}"));
  EXPECT_THAT(table.caption, StartsWith("N = 3 \xC2\xB7 E = "));
  EXPECT_THAT(table.caption, HasSubstr(std::to_string(last + 1) + " frames"));

  const render::StateDiagramData diagram = MakeStateDiagramData(s);
  std::vector<std::string> names;
  for (const auto& st : diagram.states) names.push_back(st.name);
  EXPECT_THAT(names, ElementsAre("P_1", "M_1", "P_2", "M_2", "P_3", "M_3", "D"));
  EXPECT_EQ(diagram.states[0].detail, "frames 0\xE2\x80\x93" + std::to_string(g1 - 1));
  EXPECT_EQ(diagram.states[6].caption, "depart");
  ASSERT_EQ(diagram.transitions.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(diagram.transitions[k].from, k);
    EXPECT_EQ(diagram.transitions[k].to, k + 1);
    EXPECT_EQ(diagram.transitions[k].label, std::string(k % 2 == 0 ? "g_" : "u_") + std::to_string(k / 2 + 1));
    EXPECT_EQ(diagram.transitions[k].detail, "frame " + std::to_string(s.breakpoints[k].frame));
  }
}

TEST(ReviewPanelsTest, EmptySegmentationGivesPlotsOnlyAndAnEmptyTable) {
  const MotionProfiles p = MakeMotionProfilesFromSeries({0, 0.1, 0.2}, {0, 1, 0}, {1, 1, 1});
  const SegmentationResult none;
  const render::ProfilePanelData d = MakeProfilePanelData(p, none);
  EXPECT_TRUE(d.bands.empty());
  EXPECT_TRUE(d.breakpoints.empty());
  const render::TablePanelData table = MakeClassificationTableData(none.best);
  EXPECT_TRUE(table.rows.empty());
  EXPECT_EQ(table.caption, "no valid segmentation");
  EXPECT_TRUE(MakeStateDiagramData(none.best).states.empty());
  MotionProfiles bad = p;
  bad.speed_normalized.pop_back();
  EXPECT_THAT([&] { MakeProfilePanelData(bad, none); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("expected normalised area, speed and volume sweep rate with 3 values")));
  // The panel draws (no bands, no breakpoint lines).
  EXPECT_EQ(Panels().RenderProfiles(d, {320, 240, 1}).width, 320);
}

TEST(ReviewPanelsTest, PrintoutHasOneLinePerPrintedLine) {
  const GraspReport g = CalcGraspReport(testing::AssetDir() / "grasps" / "example1_prismatic_three_finger.json");
  const std::string text = FormatGraspReport(g);
  const render::TextPanelData d = MakeGraspPrintoutData(g);
  const auto newlines = std::count(text.begin(), text.end(), '\n');
  EXPECT_EQ(static_cast<long>(d.lines.size()), text.back() == '\n' ? newlines : newlines + 1);
  EXPECT_EQ(d.lines.front(), text.substr(0, text.find('\n')));
  EXPECT_THAT(MakeTextPanelData("a\n\nb\n", "t").lines, ElementsAre("a", "", "b"));
}

TEST(ReviewPanelsGoldenTest, PickAndPlaceProfiles) {
  const SegmentReport& r = PickAndPlace();
  testing::ExpectMatchesGolden(Panels().RenderProfiles(MakeProfilePanelData(r.profiles, r.result, "Motion profiles \xE2\x80\x94 pick_and_place_cylinder"),
                                                       {800, 450, 1}),
                               "review_pick_and_place_profiles");
}

TEST(ReviewPanelsGoldenTest, ThreeTaskProfilesTableAndDiagram) {
  const ThreeTask& t = Synth3();
  testing::ExpectMatchesGolden(Panels().RenderProfiles(MakeProfilePanelData(t.profiles, t.result, "Motion profiles \xE2\x80\x94 synthesized 3-task"),
                                                       {800, 450, 1}),
                               "review_three_task_profiles");
  testing::ExpectMatchesGolden(Panels().RenderTable(MakeClassificationTableData(t.result.best), {640, 240, 1}),
                               "review_three_task_table");
  testing::ExpectMatchesGolden(Panels().RenderStateDiagram(MakeStateDiagramData(t.result.best), {1000, 220, 1}),
                               "review_three_task_diagram");
}

TEST(ReviewPanelsGoldenTest, GraspPrintout) {
  const GraspReport g = CalcGraspReport(testing::AssetDir() / "grasps" / "example1_prismatic_three_finger.json");
  const render::TextPanelData d = MakeGraspPrintoutData(g);
  testing::ExpectMatchesGolden(Panels().RenderText(d, {760, 100 + 18 * static_cast<int>(d.lines.size()), 1}), "review_grasp_printout");
}

// The review screen of the bundled recording: its EGL 3-D view at the grasp, the profiles, the
// classification, the diagram and the segment printout.
TEST(ReviewPanelsGoldenTest, PickAndPlaceReviewScreen) {
  const SegmentReport& r = PickAndPlace();
  const auto path = testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json";
  const std::vector<LoadedObject> objects = LoadSceneObjects(r.demo, path.parent_path());
  const int frame = r.result.best.breakpoints.at(0).frame;
  const render::Scene scene = MakeHandObjectScene(r.demo, frame, objects);
  render::RenderOptions ro;
  ro.width = 480;
  ro.height = 400;
  const render::Camera camera = render::MakeFramingCamera(render::CalcSceneBounds(scene), render::CameraPreset::kIso, 480.0 / 400.0);
  render::Image view = render::Renderer::Make(render::RendererKind::kEgl)->Render(scene, camera, ro);
  SegmentReport printed = r;
  printed.path = "pick_and_place_cylinder.json";  // no checkout-dependent absolute path in the golden
  render::ReviewScreenData d = MakeReviewScreenData("pick_and_place_cylinder.json", r.profiles, r.result, std::move(view),
                                                    MakeTextPanelData(FormatSegmentReport(printed), "Segmentation printout"));
  d.view_title = "3-D view \xC2\xB7 frame " + std::to_string(frame) + " (grasp)";
  EXPECT_THAT(d.status, StartsWith("Segmented: 1 subtask \xC2\xB7 2 breakpoints \xC2\xB7 0 low-confidence \xC2\xB7 721 frames"));
  testing::ExpectMatchesGolden(Panels().RenderReviewScreen(d, {1280, 800, 1}), "review_pick_and_place_screen");
}

}  // namespace
}  // namespace pbd
