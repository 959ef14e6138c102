#include "core/hand_pose_adjustment.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "core/contact_web.h"
#include "core/error.h"
#include "core/grasp_synthesizer.h"
#include "core/virtual_finger.h"

namespace pbd {
namespace {

TEST(HandPoseAdjustmentTest, EightyUnitAxesInAntipodalPairs) {
  const std::vector<Eigen::Vector3d>& axes = IcosahedronAxes();
  ASSERT_EQ(axes.size(), 80u);
  for (const Eigen::Vector3d& a : axes) {
    EXPECT_NEAR(a.norm(), 1.0, 1e-12);
    int antipodes = 0;
    double nearest = 4;
    for (const Eigen::Vector3d& b : axes) {
      if ((a + b).norm() < 1e-9) ++antipodes;
      if (&a != &b) nearest = std::min(nearest, (a - b).norm());
    }
    EXPECT_EQ(antipodes, 1);
    EXPECT_GT(nearest, 0.2);  // well spread (face centres ~14° apart)
  }
}

GraspType Label(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH, const CollisionObject& obj,
                const Eigen::Isometry3d& X_WO) {
  const HandContacts c = CalcHandContacts(model, q, X_WH, obj, X_WO);
  if (c.contacts.empty()) return GraspType::kTripod;
  const ContactWeb web = MakeContactWeb(c.contacts);
  return ClassifyGrasp(web, CalcVirtualFingerMapping(web), c.thumb_abduction).label.type;
}

TEST(HandPoseAdjustmentTest, InjectedOrientationErrorsUpTo10DegreesAreUndone) {
  const HandModel model = HandModel::Make({});
  for (SyntheticGraspKind kind : AllSyntheticGraspKinds()) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind);
    const CollisionObject obj = CollisionObject::Make(g.mesh, "object");
    // The tracker sensor on the back of the hand (Kang §3: moved there from the wrist).
    const Eigen::Vector3d p_W_sensor = g.X_WH * Eigen::Vector3d(0.06, 0, 0.02);
    int recovered = 0, trials = 0;
    for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1).normalized(),
                                        Eigen::Vector3d(-1, 1, 0).normalized(), Eigen::Vector3d(0, 0, 1)}) {
      for (double deg : {5.0, 10.0}) {
        const Eigen::Matrix3d R = Eigen::AngleAxisd(DegToRad(deg), axis).toRotationMatrix();
        Eigen::Isometry3d X = g.X_WH;
        X.linear() = R * g.X_WH.linear();
        X.translation() = p_W_sensor + R * (g.X_WH.translation() - p_W_sensor);
        const HandPoseAdjustment a = AdjustHandPose(model, g.q, X, p_W_sensor, obj, g.X_WO);
        ++trials;
        EXPECT_TRUE(a.found);
        EXPECT_EQ(a.orientations_evaluated, 1 + 80 * 52);
        if (!a.penetrating_before) {
          EXPECT_LE(a.objective_after, a.objective_before + 1e-12);
        }
        // The sensor point does not move.
        EXPECT_NEAR(((a.X_WH * X.inverse()) * p_W_sensor - p_W_sensor).norm(), 0.0, 1e-9);
        if (Label(model, g.q, a.X_WH, obj, g.X_WO) == g.intended.type) ++recovered;
      }
    }
    std::printf("[ report   ] hand-pose adjustment, %s: label recovered after %d of %d injected errors\n",
                SyntheticGraspKindName(kind), recovered, trials);
    // Every one for the grasps whose recognition has margin; the coal-hammers' C_eff sit near the τ
    // boundaries and the fingertip grasps' middle phalanges near the 1 cm tolerance (the adjustment
    // restores the contacts, not their count): at least 6 of 8 (docs/grasp-recognition.md).
    const bool exact = kind == SyntheticGraspKind::kCylindricalPower || kind == SyntheticGraspKind::kSphericalPower ||
                       kind == SyntheticGraspKind::kLateralPinch;
    if (exact) {
      EXPECT_EQ(recovered, trials) << SyntheticGraspKindName(kind);
    } else {
      EXPECT_GE(recovered, 6) << SyntheticGraspKindName(kind);
    }
  }
}

TEST(HandPoseAdjustmentTest, BadInputThrows) {
  const HandModel model = HandModel::Make({});
  const SyntheticGrasp g = MakeSyntheticGrasp(model, SyntheticGraspKind::kSphericalPower);
  const CollisionObject obj = CollisionObject::Make(g.mesh, "object");
  EXPECT_THROW(AdjustHandPose(model, g.q, g.X_WH, Eigen::Vector3d::Constant(std::nan("")), obj, g.X_WO), InputError);
  HandPoseAdjustmentParams p;
  p.angle_step = 0;
  EXPECT_THROW(AdjustHandPose(model, g.q, g.X_WH, Eigen::Vector3d::Zero(), obj, g.X_WO, p), InputError);
  Eigen::Isometry3d scaled = g.X_WH;
  scaled.linear() *= 1.01;
  EXPECT_THROW(AdjustHandPose(model, g.q, scaled, Eigen::Vector3d::Zero(), obj, g.X_WO), InputError);
}

}  // namespace
}  // namespace pbd
