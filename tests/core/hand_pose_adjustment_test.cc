#include "core/hand_pose_adjustment.h"

#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/contact_web.h"
#include "core/error.h"
#include "core/grasp_synthesizer.h"
#include "core/virtual_finger.h"
#include "tests/test_support.h"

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
    const Eigen::Vector3d p_W_sensor = testing::BackOfHandSensor(g.X_WH);
    int recovered = 0, trials = 0, penalised = 0;
    double worst_residual = 0;
    for (const Eigen::Matrix3d& R : testing::InjectedOrientationErrors()) {
      const Eigen::Isometry3d X = testing::RotateAboutPoint(g.X_WH, R, p_W_sensor);
      const HandPoseAdjustment a = AdjustHandPose(model, g.q, X, p_W_sensor, obj, g.X_WO);
      ++trials;
      EXPECT_EQ(a.orientations_evaluated, 1 + 80 * 52);
      if (a.found) {
        EXPECT_EQ(a.penetration_after, 0.0);
        if (!a.penetrating_before) {
          EXPECT_LE(a.objective_after, a.objective_before + 1e-12);
        }
      } else {
        // Every orientation interpenetrates (a wrap grasp): interpenetration penalised, shallower than the input.
        ++penalised;
        EXPECT_TRUE(a.penetrating_before);
        EXPECT_LT(a.penetration_after, a.penetration_before);
      }
      // The sensor point does not move.
      EXPECT_NEAR(((a.X_WH * X.inverse()) * p_W_sensor - p_W_sensor).norm(), 0.0, 1e-9);
      worst_residual = std::max(worst_residual, Eigen::AngleAxisd(a.X_WH.linear() * g.X_WH.linear().transpose()).angle());
      if (Label(model, g.q, a.X_WH, obj, g.X_WO) == g.intended.type) ++recovered;
    }
    std::printf("[ report   ] hand-pose adjustment, %s: label recovered after %d of %d injected errors; worst residual "
                "orientation error %.2f°; %d penetration-penalised results\n",
                SyntheticGraspKindName(kind), recovered, trials, RadToDeg(worst_residual), penalised);
    // Every one, for every kind. The fingertip grasps' tips touch end-on, 1.5 mm off (their middle
    // phalanges within the 1 cm tolerance behind them, no contacts of their own:
    // core/hand_contacts.h behind_tip); before that rule the tips stood 3 mm off to keep the middle
    // phalanges beyond the tolerance, the adjustment brought them nearer, and the tripod came
    // back 7/8, the prismatic 6/8 (docs/grasp-recognition.md "Hand-pose adjustment").
    EXPECT_EQ(recovered, trials) << SyntheticGraspKindName(kind);
    // The cylinders fix the orientation (the sphere and the plates leave rotations that slide the
    // hand over them): the injected 5-10° come back to within a few degrees.
    const bool cylinder = kind == SyntheticGraspKind::kCylindricalPower || kind == SyntheticGraspKind::kCoalHammerType1 ||
                          kind == SyntheticGraspKind::kCoalHammerType2;
    if (cylinder) {
      EXPECT_LT(worst_residual, DegToRad(6.0)) << SyntheticGraspKindName(kind);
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
