// The contact-web view (sessions/contact_web_scene.h, sessions/review.h MakeContactWebScene): its
// content, a pixel probe, and goldens through both renderers, on the bundled pick-and-place.
#include "sessions/contact_web_scene.h"

#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "core/units.h"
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

void CheckContactWebView(render::RendererKind kind, const std::string& golden) {
  const Fixture& f = Bundled();
  const SubtaskResult& s = f.results.subtasks[0];
  const render::Scene scene = MakeContactWebScene(f.demo, s, f.inputs.objects);
  // As the report frames it: the turn of the iso view that sees every virtual finger's contacts.
  const render::Camera camera = MakeContactWebCamera(scene, *s.grasp, 640.0 / 480.0, 1.02);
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

// The virtual fingers with a contact whose outward normal is within 85° of the direction to the
// camera's eye (MakeContactWebCamera's rule).
std::set<int> VirtualFingersSeen(const render::Camera& camera, const GraspRecognition& g) {
  std::set<int> seen;
  for (const ContactPoint& c : g.contacts) {
    if (c.n_W.normalized().dot((camera.p_WE - c.p_WQ).normalized()) >= std::cos(DegToRad(85.0))) {
      seen.insert(FindVirtualFinger(g.best, c.finger));
    }
  }
  return seen;
}

TEST(ContactWebSceneTest, TheCameraTurnsUntilEveryVirtualFingerIsSeen) {
  const Fixture& f = Bundled();
  const SubtaskResult& s = f.results.subtasks[0];
  ASSERT_TRUE(s.grasp);
  ASSERT_EQ(s.grasp->best.vfs.size(), 3u);  // {(0)(1)(2345)}
  const render::Scene scene = MakeContactWebScene(f.demo, s, f.inputs.objects);
  // From the iso preset the cylinder hides the palm (VF1) and the thumb (VF2): only the fingers show.
  const render::Camera iso = render::MakeFramingCamera(render::CalcSceneBounds(scene), render::CameraPreset::kIso, 640.0 / 480.0, 1.02);
  EXPECT_EQ(VirtualFingersSeen(iso, *s.grasp), (std::set<int>{2}));
  const render::Camera camera = MakeContactWebCamera(scene, *s.grasp, 640.0 / 480.0, 1.02);
  EXPECT_EQ(VirtualFingersSeen(camera, *s.grasp), (std::set<int>{0, 1, 2}));
  // The same framing (distance, target, up), turned about the vertical by a multiple of 30°.
  const Eigen::Vector3d a = iso.p_WE - iso.p_WT, b = camera.p_WE - camera.p_WT;
  EXPECT_NEAR(a.norm(), b.norm(), 1e-9);
  EXPECT_NEAR(a.z(), b.z(), 1e-9);
  EXPECT_LT((iso.p_WT - camera.p_WT).norm(), 1e-12);
  const double turn = RadToDeg(std::atan2(a.x() * b.y() - a.y() * b.x(), a.x() * b.x() + a.y() * b.y()));
  std::printf("[ report   ] contact-web camera: turned %.0f° from iso\n", turn);
  EXPECT_NEAR(turn, -60.0, 1e-6);  // -30° still hides the thumb
}

TEST(ContactWebSceneTest, GoldenEgl) { CheckContactWebView(render::RendererKind::kEgl, "contact_web_pick_and_place_egl"); }
TEST(ContactWebSceneTest, GoldenEmbree) { CheckContactWebView(render::RendererKind::kEmbree, "contact_web_pick_and_place_embree"); }

}  // namespace
}  // namespace pbd
