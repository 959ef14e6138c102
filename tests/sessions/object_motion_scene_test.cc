// The object-motion view (sessions/review.h MakeObjectMotionScene; the tracked-object views of
// Kang Figs. 63 and 85): its content and goldens through both renderers, on the bundled Chapter 8
// peg (picked up lying, stood up into the receptacle).
#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/renderer.h"
#include "sessions/pipeline.h"
#include "sessions/review.h"
#include "tests/render/golden.h"
#include "tests/sessions/analysed_recording.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using Fixture = testing::AnalysedRecording;

const Fixture& Chapter8() { return testing::AnalyseBundledRecording("chapter8_peg_insertion"); }

TEST(ObjectMotionSceneTest, TheObjectAtEvenlySpacedFramesLightToDeepWithItsPath) {
  const Fixture& f = Chapter8();
  ASSERT_EQ(f.results.subtasks.size(), 2u);
  const SubtaskResult& peg = f.results.subtasks[1];
  ASSERT_EQ(peg.object.id, "peg");
  std::vector<int> frames;
  const render::Scene scene = MakeObjectMotionScene(f.demo, peg, f.inputs.objects, 5, &frames);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames.front(), peg.grasp_frame);
  EXPECT_EQ(frames.back(), peg.ungrasp_frame);
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames[i], frames[i - 1]);
  // The receptacle (grey, at the grasp frame), then the peg five times, each deeper blue.
  ASSERT_EQ(scene.meshes.size(), 6u);
  EXPECT_EQ(scene.meshes[0].name, "receptacle");
  for (size_t i = 2; i < scene.meshes.size(); ++i) {
    EXPECT_LT(scene.meshes[i].color[0], scene.meshes[i - 1].color[0]);
    EXPECT_EQ(scene.meshes[i].name, "peg@" + std::to_string(frames[i - 1]));
  }
  // Dots at the frames shown, the path through every frame of the manipulation.
  EXPECT_EQ(scene.points.size(), 5u);
  EXPECT_EQ(scene.lines.size(), static_cast<size_t>(peg.ungrasp_frame - peg.grasp_frame));
  EXPECT_EQ(scene.lines.front().p_WA, scene.points.front().p_W);
  EXPECT_EQ(scene.lines.back().p_WB, scene.points.back().p_W);
  // The peg is stood up: lying at the grasp (axis along y), upright at the release.
  const Eigen::Isometry3d* at_grasp = nullptr;
  const Eigen::Isometry3d* at_release = nullptr;
  for (const ObjectPose& p : f.demo.frames[static_cast<size_t>(peg.grasp_frame)].objects) {
    if (p.object_id == "peg") at_grasp = &p.X_WO;
  }
  for (const ObjectPose& p : f.demo.frames[static_cast<size_t>(peg.ungrasp_frame)].objects) {
    if (p.object_id == "peg") at_release = &p.X_WO;
  }
  ASSERT_NE(at_grasp, nullptr);
  ASSERT_NE(at_release, nullptr);
  EXPECT_LT(std::abs(at_grasp->linear().col(2).z()), 0.2);
  EXPECT_GT(at_release->linear().col(2).z(), 0.9);
  // Fewer frames than asked: every one; an object the scene lacks: empty.
  SubtaskResult short_hold = peg;
  short_hold.ungrasp_frame = peg.grasp_frame + 2;
  MakeObjectMotionScene(f.demo, short_hold, f.inputs.objects, 5, &frames);
  EXPECT_EQ(frames.size(), 3u);
  SubtaskResult nothing = peg;
  nothing.object.id = "no_such_object";
  EXPECT_TRUE(MakeObjectMotionScene(f.demo, nothing, f.inputs.objects, 5, &frames).meshes.empty());
  EXPECT_TRUE(frames.empty());
}

void CheckObjectMotionView(render::RendererKind kind, const std::string& golden) {
  const Fixture& f = Chapter8();
  std::vector<int> frames;
  const render::Scene scene = MakeObjectMotionScene(f.demo, f.results.subtasks[1], f.inputs.objects, 5, &frames);
  const render::Camera camera = render::MakeFramingCamera(render::CalcSceneBounds(scene), render::CameraPreset::kIso,
                                                          640.0 / 480.0, 1.08);
  render::RenderOptions o;
  testing::ExpectMatchesGolden(render::Renderer::Make(kind)->Render(scene, camera, o), golden);
}

TEST(ObjectMotionSceneTest, GoldenEgl) { CheckObjectMotionView(render::RendererKind::kEgl, "object_motion_chapter8_peg_egl"); }
TEST(ObjectMotionSceneTest, GoldenEmbree) { CheckObjectMotionView(render::RendererKind::kEmbree, "object_motion_chapter8_peg_embree"); }

}  // namespace
}  // namespace pbd
