#include "core/fingertip_grasp.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/hand_contacts.h"
#include "core/primitive_shapes.h"
#include "core/units.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// The synthesizer's start for the receptacle: the claw, the little finger curled out of the way.
HandJoints Claw() {
  HandJoints q = MakeClawPosture();
  q[kLittleMcp] = DegToRad(75);
  q[kLittlePip] = DegToRad(95);
  q[kLittleDip] = EstimateDipFromPip(DegToRad(95));
  return q;
}

// Kang §8.5's first grasp on the Chapter 8 receptacle (Ø 8 cm, 4 cm tall), laid out as the
// synthesizer does: thumb, index, middle and ring round the wall 1.4 cm below the top.
std::vector<FingertipTarget> ReceptacleDisc() {
  std::vector<FingertipTarget> targets;
  const double angles[4] = {DegToRad(130), DegToRad(50), DegToRad(10), DegToRad(-30)};
  for (int digit = 0; digit < 4; ++digit) {
    const Eigen::Vector3d n(std::cos(angles[digit]), std::sin(angles[digit]), 0.0);
    targets.push_back({digit, Eigen::Vector3d(0, 0, 0.026) + 0.04 * n, n});
  }
  return targets;
}

TEST(FingertipGraspTest, PosesTheReceptacleDiscGraspWithOnlyTheFingertipsWithinTheTolerance) {
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(MakeReceptacle(), "receptacle");
  FingertipGraspParams params;
  params.tip_clearance = 0.003;
  params.reach_tolerance = 0.0015;
  params.max_evaluations = 1000;
  params.support_O = Eigen::Hyperplane<double, 3>(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
  const std::vector<FingertipTarget> targets = ReceptacleDisc();
  const FingertipGrasp g = SolveFingertipGrasp(model, object, targets, Claw(), params);
  ASSERT_TRUE(g.found) << g.reason;
  EXPECT_TRUE(g.reason.empty());
  EXPECT_LE(g.max_tip_error, params.reach_tolerance);
  EXPECT_GE(g.clearance, params.tolerance + params.margin);
  EXPECT_GT(g.evaluations, 0);
  for (int j = 0; j < kNumHandDofs; ++j) {
    EXPECT_GE(g.q[j], model.limit(j).lower - 1e-12);
    EXPECT_LE(g.q[j], model.limit(j).upper + 1e-12);
  }
  // What grasp recognition sees at its 1 cm tolerance: exactly the four distal segments, none
  // penetrating (N0 = N1 = 4: a fingertip grasp; contact code 011110).
  HandContactParams cp;
  cp.tolerance = 0.01;
  const HandContacts c = CalcHandContacts(model, g.q, g.X_OH, object, Eigen::Isometry3d::Identity(), cp);
  EXPECT_FALSE(c.penetrating);
  ASSERT_EQ(c.contacts.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(c.contacts[k].finger, static_cast<int>(k) + 1);
    EXPECT_EQ(c.contacts[k].segment, 2);
  }
  // Each fingertip cap stands the clearance off its point (within the reach tolerance).
  const HandPose pose = model.CalcForwardKinematics(g.q);
  for (const FingertipTarget& t : targets) {
    const PosedSegment& distal = pose.segments[static_cast<size_t>(t.digit * kSegmentsPerDigit + 2)];
    const Eigen::Vector3d tip_O = g.X_OH * distal.p_HB;
    EXPECT_NEAR((tip_O - (t.p_O + (distal.radius + params.tip_clearance) * t.n_O)).norm(), 0.0, params.reach_tolerance);
  }
}

TEST(FingertipGraspTest, UnreachableTargetsAreReportedNotForced) {
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(MakeBox(0.4, 0.05, 0.05), "plank");
  // Thumb and fingers 40 cm apart, at the plank's two ends.
  const std::vector<FingertipTarget> targets = {
      {0, Eigen::Vector3d(-0.2, 0, 0), -Eigen::Vector3d::UnitX()},
      {1, Eigen::Vector3d(0.2, 0.01, 0), Eigen::Vector3d::UnitX()},
      {2, Eigen::Vector3d(0.2, -0.01, 0), Eigen::Vector3d::UnitX()}};
  FingertipGraspParams params;
  params.max_evaluations = 60;
  const FingertipGrasp g = SolveFingertipGrasp(model, object, targets, Claw(), params);
  EXPECT_FALSE(g.found);
  EXPECT_THAT(g.reason, StartsWith("no hand pose found in "));
  EXPECT_THAT(g.reason, HasSubstr("short of its point"));
}

TEST(FingertipGraspTest, BadTargetsAreClearErrors) {
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(MakeReceptacle(), "receptacle");
  std::vector<FingertipTarget> targets = ReceptacleDisc();
  auto message = [&](const std::vector<FingertipTarget>& t) {
    try {
      SolveFingertipGrasp(model, object, t, Claw());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({targets[0], targets[1]}), "fingertip grasp: targets: expected at least 3, got 2");
  std::vector<FingertipTarget> repeated = targets;
  repeated[2].digit = 1;
  EXPECT_EQ(message(repeated), "fingertip grasp: the index has two targets");
  std::vector<FingertipTarget> outside = targets;
  outside[2].digit = 5;
  EXPECT_EQ(message(outside), "fingertip grasp: digit: expected 0 (thumb) to 4 (little), got 5");
  std::vector<FingertipTarget> skewed = targets;
  skewed[1].n_O *= 2.0;
  EXPECT_EQ(message(skewed), "fingertip grasp: the index's target: expected a finite point and a unit normal");
  std::vector<FingertipTarget> nan = targets;
  nan[0].p_O.x() = std::nan("");
  EXPECT_EQ(message(nan), "fingertip grasp: the thumb's target: expected a finite point and a unit normal");
}

}  // namespace
}  // namespace pbd
