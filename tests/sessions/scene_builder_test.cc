// Hand + object scenes from a demonstration, and their golden images on both renderers.
#include "sessions/scene_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/mesh_io.h"
#include "io/recording.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "tests/render/golden.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

struct PickAndPlaceScene {
  Demonstration demo;
  std::vector<LoadedObject> objects;
  int grasp_frame = 0;
};

PickAndPlaceScene LoadPickAndPlace() {
  const auto path = testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json";
  PickAndPlaceScene p;
  p.demo = LoadRecording(path);
  p.objects = LoadSceneObjects(p.demo, path.parent_path());
  p.grasp_frame = FindNearestFrame(p.demo, 3.0);
  return p;
}

render::Image RenderGraspView(render::RendererKind kind) {
  const PickAndPlaceScene p = LoadPickAndPlace();
  const render::Scene scene = MakeHandObjectScene(p.demo, p.grasp_frame, p.objects);
  const render::Camera camera =
      render::MakeFramingCamera(render::CalcSceneBounds(scene), render::CameraPreset::kIso, double(kWidth) / kHeight);
  render::RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  return render::Renderer::Make(kind)->Render(scene, camera, options);
}

TEST(SceneBuilderTest, HandSceneHasSegmentsPalmFingertipsAndObject) {
  const PickAndPlaceScene p = LoadPickAndPlace();
  EXPECT_NEAR(p.demo.frames[p.grasp_frame].t, 3.0, 1e-9);
  const render::Scene scene = MakeHandObjectScene(p.demo, p.grasp_frame, p.objects);
  ASSERT_EQ(scene.capsules.size(), 15u);
  ASSERT_EQ(scene.points.size(), 5u);
  const HandModel model = HandModel::Make(p.demo.hand);
  ASSERT_EQ(scene.meshes.size(), model.palm().size() + 1);
  // Fingertips are FK posed by X_WH.
  const Frame& f = p.demo.frames[p.grasp_frame];
  const HandPose pose = model.CalcForwardKinematics(f.q);
  for (int d = 0; d < kNumDigits; ++d) EXPECT_LT((scene.points[d].p_W - f.X_WH * pose.p_HF[d]).norm(), 1e-12);
  EXPECT_LT((scene.capsules[4].p_WA - f.X_WH * pose.segments[4].p_HA).norm(), 1e-12);
  // The cylinder is drawn at its tracked pose in that frame.
  const render::SceneMesh& cylinder = scene.meshes.back();
  EXPECT_EQ(cylinder.name, "cylinder");
  ASSERT_FALSE(f.objects.empty());
  EXPECT_TRUE(cylinder.X_WM.isApprox(f.objects[0].X_WO));
  EXPECT_EQ(cylinder.triangles.size(), p.objects[0].mesh.triangles.size());
  EXPECT_THAT([&] { MakeHandObjectScene(p.demo, static_cast<int>(p.demo.frames.size()), p.objects); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(": expected 0..")));
}

TEST(SceneBuilderTest, ConvexHullOfABoxIsTwelveOutwardTriangles) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back((i & 1) ? 0.02 : 0.0, (i & 2) ? 0.03 : 0.0, (i & 4) ? 0.01 : 0.0);
  corners.emplace_back(0.01, 0.015, 0.005);  // an interior point is not on the hull
  const render::SceneMesh hull = MakeConvexHullMesh(corners, "box");
  ASSERT_EQ(hull.triangles.size(), 12u);
  const Eigen::Vector3f centre(0.01f, 0.015f, 0.005f);
  double volume = 0;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3f a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    EXPECT_GT((b - a).cross(c - a).dot(a - centre), 0.0f);  // outward, counter-clockwise
    volume += a.cast<double>().dot(b.cast<double>().cross(c.cast<double>())) / 6.0;
    for (int k = 0; k < 3; ++k) EXPECT_NE(t[k], 8);
  }
  EXPECT_NEAR(volume, 0.02 * 0.03 * 0.01, 1e-12);
  EXPECT_THROW(MakeConvexHullMesh({corners[0], corners[1], corners[2], corners[3]}, "flat"), InputError);
}

TEST(SceneBuilderGoldenTest, PickAndPlaceGraspEgl) {
  testing::ExpectMatchesGolden(RenderGraspView(render::RendererKind::kEgl), "pick_and_place_grasp_egl");
}

TEST(SceneBuilderGoldenTest, PickAndPlaceGraspEmbree) {
  testing::ExpectMatchesGolden(RenderGraspView(render::RendererKind::kEmbree), "pick_and_place_grasp_embree");
}

TEST(SceneBuilderGoldenTest, YcbTexturedObjectEgl) {
  PBD_REQUIRE_SHARED_DATA("objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  LoadedObject can;
  can.id = "can";
  can.mesh = LoadMesh(testing::SharedDataDir() / "objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj");
  ASSERT_FALSE(can.mesh.texture_path.empty());
  can.texture = std::make_shared<const render::Image>(render::LoadImageFile(can.mesh.texture_path));
  Demonstration demo;
  demo.name = "ycb";
  demo.objects.push_back({"can", "unused", Eigen::Isometry3d::Identity(), std::nullopt});
  Frame frame;
  frame.X_WH = Eigen::Translation3d(0.0, -0.12, 0.06) * Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitZ());
  demo.frames.push_back(frame);
  const render::Scene scene = MakeHandObjectScene(demo, 0, {can});
  const render::Camera camera =
      render::MakeFramingCamera(render::CalcSceneBounds(scene), render::CameraPreset::kIso, double(kWidth) / kHeight);
  render::RenderOptions options;
  options.width = kWidth;
  options.height = kHeight;
  testing::ExpectMatchesGolden(render::Renderer::Make(render::RendererKind::kEgl)->Render(scene, camera, options),
                               "ycb_tomato_soup_can_egl");
}

}  // namespace
}  // namespace pbd

namespace pbd {
namespace {

// A position-only object (no model, e.g. the DAPG door handle) loads without a mesh and is drawn
// as a marker at its tracked position.
TEST(SceneBuilderTest, ObjectWithoutModelIsAMarker) {
  Demonstration demo;
  demo.objects.push_back({"handle", "", std::nullopt, std::nullopt});
  Frame f;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0.3, -0.1, 0.2);
  f.objects.push_back({"handle", X_WO});
  demo.frames.push_back(f);
  const std::vector<LoadedObject> objects = LoadSceneObjects(demo, ".");
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_TRUE(objects[0].mesh.triangles.empty());
  HandObjectSceneOptions options;
  const render::Scene scene = MakeHandObjectScene(demo, 0, objects, options);
  for (const render::SceneMesh& m : scene.meshes) EXPECT_NE(m.name, "handle");
  ASSERT_EQ(scene.points.size(), static_cast<size_t>(kNumDigits) + 1);  // fingertips + the marker
  EXPECT_TRUE(scene.points.back().p_W.isApprox(X_WO.translation()));
  EXPECT_DOUBLE_EQ(scene.points.back().radius, options.marker_radius);
}

}  // namespace
}  // namespace pbd
