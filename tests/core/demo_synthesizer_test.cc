#include "core/demo_synthesizer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/hand_contacts.h"
#include "core/primitive_shapes.h"
#include "core/units.h"

namespace pbd {
namespace {

TEST(DemoSynthesizerTest, MinimumJerkProfile) {
  EXPECT_DOUBLE_EQ(MinimumJerk(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinimumJerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinimumJerk(0.5), 0.5);
  EXPECT_NEAR(MinimumJerk(0.25), 10 * 0.015625 - 15 * 0.00390625 + 6 * 0.0009765625, 1e-15);
  EXPECT_DOUBLE_EQ(MinimumJerk(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(MinimumJerk(2.0), 1.0);
}

TEST(DemoSynthesizerTest, PickAndPlaceHasKnownPhases) {
  PickAndPlaceParams p;
  p.tremor_position = 0;
  p.tremor_angle = 0;
  const Demonstration demo = MakePickAndPlaceDemonstration(p);
  ASSERT_EQ(demo.frames.size(), 721u);  // 6 s at 120 Hz, both ends included
  EXPECT_DOUBLE_EQ(demo.frames[120].t, 1.0);
  ASSERT_EQ(demo.objects.size(), 1u);
  EXPECT_TRUE(demo.objects[0].X_WO_before->translation().isApprox(p.p_WO_start));
  EXPECT_TRUE(demo.objects[0].X_WO_after->translation().isApprox(p.p_WO_goal));

  const HandModel model = HandModel::Make(p.hand);
  const ValidationReport report = ValidateDemonstration(demo, model);
  EXPECT_TRUE(report.limit_violations.empty());

  // While grasped, the object is rigidly attached to the hand: X_HO constant.
  const auto X_HO = [&](size_t i) { return demo.frames[i].X_WH.inverse() * demo.frames[i].objects[0].X_WO; };
  const size_t grasp_end = static_cast<size_t>(p.timing.grasp_end * p.rate) + 1;
  const size_t transport_end = static_cast<size_t>(p.timing.transport_end * p.rate);
  for (size_t i = grasp_end; i <= transport_end; i += 17) {
    EXPECT_TRUE(X_HO(i).isApprox(X_HO(grasp_end), 1e-9)) << "frame " << i;
  }
  // Object stays put before the grasp and after the release.
  EXPECT_TRUE(demo.frames[10].objects[0].X_WO.translation().isApprox(p.p_WO_start));
  EXPECT_TRUE(demo.frames.back().objects[0].X_WO.translation().isApprox(p.p_WO_goal));

  // Reach speed is bell-shaped: the peak lies near the middle of the reach.
  double best = 0;
  size_t best_i = 0;
  const size_t reach_end = static_cast<size_t>(p.timing.reach_end * p.rate);
  for (size_t i = 1; i < reach_end; ++i) {
    const double v = (demo.frames[i].X_WH.translation() - demo.frames[i - 1].X_WH.translation()).norm();
    if (v > best) {
      best = v;
      best_i = i;
    }
  }
  EXPECT_NEAR(static_cast<double>(best_i) / static_cast<double>(reach_end), 0.5, 0.1);
  // Fingers flex more while grasping than during the approach.
  EXPECT_GT(demo.frames[grasp_end + 10].q[kMiddlePip], demo.frames[60].q[kMiddlePip] + 0.3);
}

// The wrap closes each finger until it touches the cylinder and never into it (Kang §7.7.3's
// wrapping applied to the human hand): every capsule clears the surface, every fingertip of the
// four fingers is within 3 mm of it; the palm and the thumb touch it.
TEST(DemoSynthesizerTest, GraspWrapsTheCylinderWithoutInterpenetration) {
  PickAndPlaceParams p;
  p.tremor_position = 0;
  p.tremor_angle = 0;
  const Demonstration demo = MakePickAndPlaceDemonstration(p);
  const HandModel model = HandModel::Make(p.hand);
  const Frame& f = demo.frames[static_cast<size_t>(3.0 * p.rate)];  // mid-transport
  const Eigen::Isometry3d X_OH = f.objects[0].X_WO.inverse() * f.X_WH;
  const HandPose pose = model.CalcForwardKinematics(f.q);
  double min_clearance = 1.0;
  for (const PosedSegment& s : pose.segments) {
    for (int k = 0; k <= 20; ++k) {
      const Eigen::Vector3d p_OQ = X_OH * (s.p_HA + (k / 20.0) * (s.p_HB - s.p_HA));
      if (p_OQ.z() < 0 || p_OQ.z() > p.object_height) continue;
      min_clearance = std::min(min_clearance, std::hypot(p_OQ.x(), p_OQ.y()) - p.object_radius - s.radius);
    }
  }
  EXPECT_GT(min_clearance, -0.001);
  for (int finger = 1; finger < kNumDigits; ++finger) {
    const PosedSegment& distal = pose.segments[static_cast<size_t>(finger * kSegmentsPerDigit + 2)];
    const Eigen::Vector3d p_OB = X_OH * distal.p_HB;
    EXPECT_LT(std::hypot(p_OB.x(), p_OB.y()) - p.object_radius - distal.radius, 0.003) << "finger " << finger + 1;
  }
  // A type 2 coal-hammer grasp (Kang §5.7.1): the palm and the abducted thumb touch the cylinder
  // too, within the §6.3.3 tolerance.
  const HandContacts c = CalcHandContacts(model, f.q, f.X_WH, CollisionObject::Make(MakeCylinder(p.object_radius, p.object_height), "cylinder"),
                                          f.objects[0].X_WO);
  EXPECT_TRUE(c.parts[0].touching);
  EXPECT_TRUE(c.parts[3].touching);  // the thumb's distal segment
  EXPECT_FALSE(c.penetrating);
  EXPECT_GT(c.thumb_abduction, DegToRad(45));
}

TEST(DemoSynthesizerTest, SeededTremorIsDeterministic) {
  PickAndPlaceParams p;
  const Demonstration a = MakePickAndPlaceDemonstration(p);
  const Demonstration b = MakePickAndPlaceDemonstration(p);
  p.seed = 2;
  const Demonstration c = MakePickAndPlaceDemonstration(p);
  EXPECT_EQ(a.frames[300].X_WH.matrix(), b.frames[300].X_WH.matrix());
  EXPECT_NE(a.frames[300].X_WH.matrix(), c.frames[300].X_WH.matrix());
}

TEST(DemoSynthesizerTest, RejectsBadTiming) {
  PickAndPlaceParams p;
  p.timing.grasp_end = 1.0;  // before reach_end
  EXPECT_THROW(MakePickAndPlaceDemonstration(p), InputError);
  p = PickAndPlaceParams{};
  p.rate = std::nan("");
  EXPECT_THROW(MakePickAndPlaceDemonstration(p), InputError);
}

}  // namespace
}  // namespace pbd
