// The contact-web view (sessions/contact_web_scene.h, sessions/review.h MakeContactWebScene): its
// content, a pixel probe, and goldens through both renderers, on the bundled pick-and-place.
#include "sessions/contact_web_scene.h"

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

const Fixture& Bundled() { return testing::AnalyseBundledRecording("pick_and_place_cylinder"); }

TEST(ContactWebSceneTest, OnePointPerContactColouredByVirtualFinger) {
  const Fixture& f = Bundled();
  ASSERT_EQ(f.results.subtasks.size(), 1u);
  const SubtaskResult& s = f.results.subtasks[0];
  ASSERT_TRUE(s.grasp.has_value());
  const render::Scene scene = MakeContactWebScene(f.demo, s, f.inputs.objects);
  ASSERT_EQ(scene.meshes.size(), 1u);  // the grasped cylinder only
  EXPECT_EQ(scene.meshes[0].name, "cylinder");
  ASSERT_EQ(scene.points.size(), s.grasp->contacts.size());
  for (size_t i = 0; i < scene.points.size(); ++i) {
    const ContactPoint& c = s.grasp->contacts[i];
    EXPECT_EQ(scene.points[i].p_W, c.p_WQ);
    EXPECT_EQ(scene.points[i].color, VirtualFingerColor(FindVirtualFinger(s.grasp->best, c.finger)));
  }
  EXPECT_TRUE(scene.capsules.empty());  // the hand is drawn as its bone axes (lines)
  EXPECT_GE(scene.lines.size(), s.grasp->contacts.size() + 15);
  // No grasp, empty scene.
  SubtaskResult none = s;
  none.grasp.reset();
  EXPECT_TRUE(MakeContactWebScene(f.demo, none, f.inputs.objects).points.empty());
}

TEST(ContactWebSceneTest, VirtualFingerColoursAreDistinct) {
  EXPECT_NE(VirtualFingerColor(0), VirtualFingerColor(1));
  EXPECT_NE(VirtualFingerColor(1), VirtualFingerColor(2));
  EXPECT_EQ(VirtualFingerColor(-1), VirtualFingerColor(7));
  VirtualFingerConfiguration c;
  c.vfs = {{{0}, 1.0}, {{1}, 1.0}, {{2, 3, 4, 5}, 0.9}};
  EXPECT_EQ(FindVirtualFinger(c, 0), 0);
  EXPECT_EQ(FindVirtualFinger(c, 4), 2);
  c.vfs.pop_back();
  EXPECT_EQ(FindVirtualFinger(c, 4), -1);
}

void CheckView(render::RendererKind kind, const std::string& golden) {
  const Fixture& f = Bundled();
  const SubtaskResult& s = f.results.subtasks[0];
  const render::Scene scene = MakeContactWebScene(f.demo, s, f.inputs.objects);
  const render::Camera camera = render::MakeFramingCamera(render::CalcSceneBounds(scene), render::CameraPreset::kIso,
                                                          640.0 / 480.0, 1.02);
  render::RenderOptions o;
  const render::Image image = render::Renderer::Make(kind)->Render(scene, camera, o);
  testing::ExpectMatchesGolden(image, golden);
  // Pixel probe: the palm's contact point (drawn largest) lands on its projected pixel in its VF
  // colour (the palm is in VF 1 of this grasp or alone in its own VF).
  for (size_t i = 0; i < s.grasp->contacts.size(); ++i) {
    const ContactPoint& c = s.grasp->contacts[i];
    if (c.finger != 0) continue;
    Eigen::Vector2d px;
    ASSERT_TRUE(render::ProjectToPixel(camera, o.width, o.height, c.p_WQ, &px));
    const std::uint8_t* rgb = image.at(static_cast<int>(px.x()), static_cast<int>(px.y()));
    const render::Rgba want = VirtualFingerColor(FindVirtualFinger(s.grasp->best, 0));
    // Shaded: the dominant channel of the VF colour stays dominant at the centre of the sphere.
    int dominant = 0;
    for (int k = 1; k < 3; ++k) {
      if (want[k] > want[dominant]) dominant = k;
    }
    for (int k = 0; k < 3; ++k) {
      if (k != dominant) {
        EXPECT_GT(rgb[dominant], rgb[k]) << "channel " << k << " at the palm point";
      }
    }
  }
}

TEST(ContactWebSceneTest, GoldenEgl) { CheckView(render::RendererKind::kEgl, "contact_web_pick_and_place_egl"); }
TEST(ContactWebSceneTest, GoldenEmbree) { CheckView(render::RendererKind::kEmbree, "contact_web_pick_and_place_embree"); }

}  // namespace
}  // namespace pbd
