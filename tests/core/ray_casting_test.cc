#include "core/ray_casting.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/primitive_shapes.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

TEST(RayCastingTest, HitsTopOfBoxAtHandComputedDistance) {
  RayCastScene scene;
  const int box = scene.AddObject(MakeBox(0.1, 0.1, 0.05), testing::TranslationTo(0.2, 0, 0), "box");
  const RayHit hit = scene.CastRay(Eigen::Vector3d(0.2, 0, 1.0), Eigen::Vector3d(0, 0, -2));
  ASSERT_TRUE(hit.hit());
  EXPECT_EQ(hit.object, box);
  EXPECT_NEAR(hit.distance, 0.95, 1e-6);
  EXPECT_NEAR(hit.n_W.z(), 1.0, 1e-9);
  EXPECT_FALSE(scene.CastRay(Eigen::Vector3d(0.5, 0, 1.0), Eigen::Vector3d(0, 0, -1)).hit());
  EXPECT_FALSE(scene.CastRay(Eigen::Vector3d(0.2, 0, 1.0), Eigen::Vector3d(0, 0, -1), 0.9).hit());
}

TEST(RayCastingTest, NearerObjectOccludesAndPosesMove) {
  RayCastScene scene;
  scene.AddObject(MakeBox(0.1, 0.1, 0.05), testing::TranslationTo(0, 0, 0), "low");
  const int high = scene.AddObject(MakeBox(0.02, 0.02, 0.02), testing::TranslationTo(0, 0, 0.2), "high");
  RayHit hit = scene.CastRay(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(hit.object, high);
  EXPECT_NEAR(hit.distance, 0.78, 1e-6);
  scene.SetPose(high, testing::TranslationTo(0.3, 0, 0.2));
  hit = scene.CastRay(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(hit.object, 0);
  EXPECT_NEAR(hit.distance, 0.95, 1e-6);
  scene.SetEnabled(0, false);
  EXPECT_FALSE(scene.CastRay(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, -1)).hit());
}

TEST(RayCastingTest, BatchMatchesSingleRays) {
  RayCastScene scene;
  scene.AddObject(MakeCylinder(0.03, 0.1), testing::TranslationTo(0, 0, 0), "cyl");
  std::vector<RayQuery> rays;
  for (int i = 0; i < 600; ++i) {
    RayQuery q;
    q.origin_W = Eigen::Vector3f(-0.05f + 0.0002f * static_cast<float>(i), -0.5f, 0.05f);
    q.direction_W = Eigen::Vector3f(0, 1, 0);
    rays.push_back(q);
  }
  std::vector<RayBatchHit> hits;
  scene.CastRays(rays, &hits);
  ASSERT_EQ(hits.size(), rays.size());
  int n_hit = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const RayHit one = scene.CastRay(rays[i].origin_W.cast<double>(), rays[i].direction_W.cast<double>());
    EXPECT_EQ(one.object, hits[i].object);
    if (one.hit()) {
      ++n_hit;
      EXPECT_NEAR(one.distance, hits[i].distance, 1e-6);
      EXPECT_LT(hits[i].cos_incidence, 0.0f);
    }
  }
  EXPECT_GT(n_hit, 250);  // the 6 cm wide cylinder is 300 of the 600 rays at 0.2 mm
  EXPECT_LT(n_hit, 310);
}

TEST(RayCastingTest, ClosestPointOnBoxFacesEdgesAndInside) {
  RayCastScene scene;
  scene.AddObject(MakeBox(0.1, 0.1, 0.1), testing::TranslationTo(1, 0, 0), "box");  // x ∈ [0.95, 1.05], z ∈ [0, 0.1]
  ClosestPoint c = scene.FindClosestPoint(0, Eigen::Vector3d(1, 0, 0.3));
  ASSERT_TRUE(c.found());
  EXPECT_NEAR(c.distance, 0.2, 1e-6);
  EXPECT_NEAR((c.p_W - Eigen::Vector3d(1, 0, 0.1)).norm(), 0, 1e-6);
  c = scene.FindClosestPoint(0, Eigen::Vector3d(1.08, 0, 0.14));  // off the top edge
  EXPECT_NEAR(c.distance, 0.05, 1e-6);
  EXPECT_FALSE(scene.FindClosestPoint(0, Eigen::Vector3d(1, 0, 0.3), 0.1).found());
  EXPECT_NEAR(scene.FindClosestPoint(0, Eigen::Vector3d(1.04, 0, 0.05)).distance, 0.01, 1e-6);
  EXPECT_TRUE(scene.IsInside(0, Eigen::Vector3d(1.04, 0, 0.05)));
  EXPECT_FALSE(scene.IsInside(0, Eigen::Vector3d(1.06, 0, 0.05)));
}

TEST(RayCastingTest, BadInputThrows) {
  RayCastScene scene;
  TriangleMesh empty;
  EXPECT_THROW(scene.AddObject(empty, testing::TranslationTo(0, 0, 0), "empty"), InputError);
  Eigen::Isometry3d bad = testing::TranslationTo(0, 0, 0);
  bad.linear() *= 2;
  EXPECT_THROW(scene.AddObject(MakeBox(0.1, 0.1, 0.1), bad, "scaled"), InputError);
  try {
    scene.FindClosestPoint(3, Eigen::Vector3d::Zero());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ray-cast scene: FindClosestPoint: object index 3 out of range [0, 0)");
  }
}

}  // namespace
}  // namespace pbd
