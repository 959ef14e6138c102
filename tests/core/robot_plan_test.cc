#include "core/robot_plan.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/robot_commands.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

RobotJoint MakeJoint(const std::string& name, RobotJointType type, int parent, int child, const Eigen::Vector3d& axis,
                     double lower, double upper, double velocity) {
  RobotJoint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.axis_J = axis;
  j.lower = lower;
  j.upper = upper;
  j.velocity_limit = velocity;
  return j;
}

// A gantry arm: x, y, z slides then a z-y-x wrist; its inverse kinematics is exact in closed form.
RobotModel MakeGantryArm() {
  std::vector<RobotLink> links(7);
  const char* names[] = {"base", "sx", "sy", "sz", "rz", "ry", "rx"};
  for (int i = 0; i < 7; ++i) links[static_cast<std::size_t>(i)].name = names[i];
  std::vector<RobotJoint> joints;
  joints.push_back(MakeJoint("x", RobotJointType::kPrismatic, 0, 1, Eigen::Vector3d::UnitX(), -2, 2, 0.5));
  joints.push_back(MakeJoint("y", RobotJointType::kPrismatic, 1, 2, Eigen::Vector3d::UnitY(), -2, 2, 0.5));
  joints.push_back(MakeJoint("z", RobotJointType::kPrismatic, 2, 3, Eigen::Vector3d::UnitZ(), -0.5, 2, 0.5));
  joints.push_back(MakeJoint("yaw", RobotJointType::kRevolute, 3, 4, Eigen::Vector3d::UnitZ(), -3.2, 3.2, 2.0));
  joints.push_back(MakeJoint("pitch", RobotJointType::kRevolute, 4, 5, Eigen::Vector3d::UnitY(), -1.5, 1.5, 2.0));
  joints.push_back(MakeJoint("roll", RobotJointType::kRevolute, 5, 6, Eigen::Vector3d::UnitX(), -3.2, 3.2, 2.0));
  RobotArmDeclaration arm;
  arm.flange_link = 6;
  return RobotModel::Make("gantry", links, joints, std::nullopt, arm, "gantry");
}

std::optional<Eigen::VectorXd> GantryIk(const Eigen::Isometry3d& X_AF, const Eigen::VectorXd& q_near) {
  const Eigen::Vector3d p = X_AF.translation();
  const Eigen::Matrix3d R = X_AF.linear();
  // R = Rz(a) Ry(b) Rx(c).
  const double b = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double a = std::atan2(R(1, 0), R(0, 0));
  const double c = std::atan2(R(2, 1), R(2, 2));
  Eigen::VectorXd q(6);
  q << p.x(), p.y(), p.z(), a, b, c;
  for (int i = 3; i < 6; i += 2) {  // unwrap towards q_near
    while (q[i] - q_near[i] > M_PI) q[i] -= 2 * M_PI;
    while (q[i] - q_near[i] < -M_PI) q[i] += 2 * M_PI;
  }
  if (p.z() < -0.5 || p.z() > 2 || std::abs(p.x()) > 2 || std::abs(p.y()) > 2 || std::abs(q[3]) > 3.2 ||
      std::abs(q[5]) > 3.2 || std::abs(b) > 1.5) {
    return std::nullopt;
  }
  return q;
}

// A two-finger hand: a palm and two one-joint fingers (primary and secondary) along +z.
RobotModel MakeTwoFingerHand() {
  std::vector<RobotLink> links(3);
  links[0].name = "palm";
  links[1].name = "thumb";
  links[2].name = "finger";
  std::vector<RobotJoint> joints;
  RobotJoint t = MakeJoint("thumb_flex", RobotJointType::kRevolute, 0, 1, Eigen::Vector3d::UnitY(), 0, 1.5, 1.0);
  t.X_PJ.translation() = Eigen::Vector3d(-0.03, 0, 0.02);
  RobotJoint f = MakeJoint("finger_flex", RobotJointType::kRevolute, 0, 2, -Eigen::Vector3d::UnitY(), 0, 1.5, 1.0);
  f.X_PJ.translation() = Eigen::Vector3d(0.03, 0, 0.02);
  joints = {t, f};
  RobotHandDeclaration hand;
  RobotFinger thumb;
  thumb.name = "thumb";
  thumb.role = RobotFingerRole::kPrimary;
  thumb.links = {1};
  thumb.positions = {0};
  thumb.tip_link = 1;
  thumb.p_LT = Eigen::Vector3d(0, 0, 0.06);
  RobotFinger finger = thumb;
  finger.name = "finger";
  finger.role = RobotFingerRole::kSecondary;
  finger.links = {2};
  finger.positions = {1};
  finger.tip_link = 2;
  hand.fingers = {thumb, finger};
  hand.palm_links = {0};
  hand.pivot_link = 0;
  hand.X_LP.translation() = Eigen::Vector3d(0, 0, 0.02);
  return RobotModel::Make("two_finger", links, joints, hand, std::nullopt, "two_finger");
}

class RobotPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    arm_ = std::make_unique<RobotModel>(MakeGantryArm());
    hand_ = std::make_unique<RobotModel>(MakeTwoFingerHand());
    system_.arm = arm_.get();
    system_.hand = hand_.get();
    system_.ik = GantryIk;
    system_.q_arm_home = Eigen::VectorXd::Zero(6);
    system_.q_arm_home[2] = 0.8;
    // 40 frames at 10 Hz: the hand moves down to the object at (0.5, 0, 0.1), carries it 0.3 m in y.
    const int n = 40;
    for (int f = 0; f < n; ++f) {
      input_.t.push_back(0.1 * f);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // palm facing down
      if (f <= 15) {
        X.translation() = Eigen::Vector3d(0.5, 0, 0.6 - 0.5 * f / 15.0);
      } else if (f <= 30) {
        X.translation() = Eigen::Vector3d(0.5, 0.3 * (f - 15) / 15.0, 0.1);
      } else {
        X.translation() = Eigen::Vector3d(0.5, 0.3, 0.1 + 0.05 * (f - 30));
      }
      input_.X_WH.push_back(X);
    }
    SubtaskPlanInput sub;
    sub.subtask = 1;
    sub.grasp_frame = 15;
    sub.ungrasp_frame = 30;
    sub.object_id = "block";
    sub.grasp.feasible = true;
    sub.grasp.X_WB = input_.X_WH[15];
    sub.grasp.X_WB.translation().z() += 0.02;  // the robot hand sits 2 cm above the human palm
    sub.grasp.q = Eigen::Vector2d(0.6, 0.6);
    sub.q_hand_open = Eigen::Vector2d(0, 0);
    for (int f = 15; f <= 30; ++f) {
      Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
      X_WO.translation() = input_.X_WH[static_cast<std::size_t>(f)].translation() - Eigen::Vector3d(0, 0, 0.05);
      sub.X_WO.push_back(X_WO);
    }
    input_.subtasks.push_back(sub);
  }

  std::unique_ptr<RobotModel> arm_, hand_;
  ArmHandSystem system_;
  PlanInput input_;
  ClearanceFunction free_ = [](const Eigen::VectorXd&, const Eigen::VectorXd&, int, bool, Eigen::Vector3d*) { return 1.0; };
};

TEST_F(RobotPlanTest, FeasiblePlanReachesTheGraspAndFollowsTheObject) {
  const RobotPlan plan = PlanRobotTask(system_, input_, free_);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  ASSERT_EQ(plan.subtasks.size(), 1u);
  EXPECT_EQ(plan.arm_joint_names, (std::vector<std::string>{"x", "y", "z", "yaw", "pitch", "roll"}));
  EXPECT_EQ(plan.hand_joint_names, (std::vector<std::string>{"thumb_flex", "finger_flex"}));
  // Phases in the order of Kang §4.2 / §7.5.
  std::vector<std::string> phases;
  for (const TrajectoryPoint& p : plan.points) {
    if (phases.empty() || phases.back() != p.phase) phases.push_back(p.phase);
  }
  EXPECT_EQ(phases, (std::vector<std::string>{"pregrasp", "approach", "grasp", "manipulation", "ungrasp", "depart"}));
  for (std::size_t k = 1; k < plan.points.size(); ++k) EXPECT_GT(plan.points[k].t, plan.points[k - 1].t);
  // The grasp state puts the hand base exactly at the mapped grasp, fingers closed on it.
  const SubtaskPlanInput& sub = input_.subtasks[0];
  bool saw_grasp = false;
  for (const TrajectoryPoint& p : plan.points) {
    if (p.phase == "grasp") {
      saw_grasp = true;
      EXPECT_TRUE(CalcHandBasePose(system_, p.q_arm).isApprox(sub.grasp.X_WB, 1e-9));
      EXPECT_TRUE(p.q_hand.isApprox(sub.grasp.q));
    }
    if (p.phase == "manipulation") {
      // Kang §7.5: the manipulation follows the object: X_WB = X_WO(f) X_OB.
      const Eigen::Isometry3d X_OB = sub.X_WO.front().inverse() * sub.grasp.X_WB;
      const Eigen::Isometry3d expected = sub.X_WO[static_cast<std::size_t>(p.frame - sub.grasp_frame)] * X_OB;
      EXPECT_LT((CalcHandBasePose(system_, p.q_arm).translation() - expected.translation()).norm(), 1e-9);
    }
  }
  EXPECT_TRUE(saw_grasp);
  // The approach starts 5 cm back along the pivot's z (palm facing down: z_pivot = −z_W).
  for (const TrajectoryPoint& p : plan.points) {
    if (p.phase == "approach") {
      const Eigen::Vector3d d = CalcHandBasePose(system_, p.q_arm).translation() - sub.grasp.X_WB.translation();
      EXPECT_NEAR(d.z(), 0.05, 1e-9);
      break;
    }
  }
  // The departure ends 5 cm above the release pose.
  EXPECT_EQ(plan.points.back().phase, "depart");
  EXPECT_NEAR(plan.points.back().q_arm[2] - plan.points[plan.points.size() - 2].q_arm[2], 0.05, 1e-9);
}

TEST_F(RobotPlanTest, TimingRespectsTheJointVelocityLimits) {
  PlanParams params;
  params.velocity_scale = 0.8;
  const RobotPlan plan = PlanRobotTask(system_, input_, free_, params);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  const Eigen::VectorXd v_arm = arm_->VelocityLimits() * 0.8;
  const Eigen::VectorXd v_hand = hand_->VelocityLimits() * 0.8;
  for (std::size_t k = 1; k < plan.points.size(); ++k) {
    const double dt = plan.points[k].t - plan.points[k - 1].t;
    const Eigen::VectorXd va = (plan.points[k].q_arm - plan.points[k - 1].q_arm).cwiseAbs() / dt;
    const Eigen::VectorXd vh = (plan.points[k].q_hand - plan.points[k - 1].q_hand).cwiseAbs() / dt;
    for (int j = 0; j < va.size(); ++j) EXPECT_LE(va[j], v_arm[j] * (1 + 1e-9)) << "segment " << k << " joint " << j;
    for (int j = 0; j < vh.size(); ++j) EXPECT_LE(vh[j], v_hand[j] * (1 + 1e-9)) << "segment " << k;
    for (int j = 0; j < va.size(); ++j) EXPECT_LE(std::abs(plan.points[k].qd_arm[j]), v_arm[j] * (1 + 1e-9));
  }
  EXPECT_TRUE(plan.points.front().qd_arm.isZero());
  EXPECT_TRUE(plan.points.back().qd_arm.isZero());
  EXPECT_DOUBLE_EQ(plan.duration, plan.points.back().t);
  // The human took 0.1 s per frame; a frame-following segment is never faster than the human.
  for (std::size_t k = 1; k < plan.points.size(); ++k) {
    if (plan.points[k].phase == "manipulation" && plan.points[k - 1].phase == "manipulation") {
      EXPECT_GE(plan.points[k].t - plan.points[k - 1].t, 0.1 - 1e-12);
    }
  }
}

TEST_F(RobotPlanTest, ScrewHintBecomesASkillCallInsteadOfARawReplay) {
  ScrewHint hint;
  hint.first_frame = 18;
  hint.last_frame = 26;
  hint.turns = 2.5;
  hint.frequency_hz = 1.2;
  hint.axis_W = Eigen::Vector3d::UnitZ();
  input_.subtasks[0].screw_hints.push_back(hint);
  const RobotPlan plan = PlanRobotTask(system_, input_, free_);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  ASSERT_EQ(plan.skills.size(), 1u);
  const SkillCall& call = plan.skills[0];
  EXPECT_EQ(call.name, "turn_screw");
  EXPECT_EQ(call.subtask, 1);
  EXPECT_DOUBLE_EQ(call.turns, 2.5);
  EXPECT_DOUBLE_EQ(call.frequency_hz, 1.2);
  EXPECT_NEAR(call.duration, 0.8, 1e-12);
  EXPECT_TRUE(call.axis_W.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(call.point_W.isApprox(input_.subtasks[0].X_WO[3].translation()));
  int skill_points = 0;
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    const TrajectoryPoint& p = plan.points[k];
    EXPECT_FALSE(p.frame > 18 && p.frame < 26) << "frame " << p.frame << " replayed inside the skill";
    if (p.phase == "skill") {
      ++skill_points;
      EXPECT_EQ(p.frame, 26);
      EXPECT_NEAR(p.t - plan.points[k - 1].t, 0.8, 1e-9);  // the skill's time, held
      EXPECT_DOUBLE_EQ(call.t_start, plan.points[k - 1].t);
      EXPECT_TRUE(p.qd_arm.isZero());
      EXPECT_TRUE(plan.points[k - 1].qd_arm.isZero());
    }
  }
  EXPECT_EQ(skill_points, 1);
}

TEST_F(RobotPlanTest, UnreachableGraspIsInfeasibleWithTheReason) {
  input_.subtasks[0].grasp.X_WB.translation().x() = 3.0;  // beyond the x slide
  const RobotPlan plan = PlanRobotTask(system_, input_, free_);
  EXPECT_FALSE(plan.feasible);
  EXPECT_THAT(plan.reason, HasSubstr("subtask 1: grasp pose unreachable by the arm (hand base at 3.000, 0.000, 0.120 m)"));
  EXPECT_TRUE(plan.points.empty());
  ASSERT_EQ(plan.subtasks.size(), 1u);
  EXPECT_FALSE(plan.subtasks[0].feasible);
}

TEST_F(RobotPlanTest, InfeasibleGraspMappingIsPassedOn) {
  input_.subtasks[0].grasp.feasible = false;
  input_.subtasks[0].grasp.reason = "palm never reached the object";
  const RobotPlan plan = PlanRobotTask(system_, input_, free_);
  EXPECT_FALSE(plan.feasible);
  EXPECT_EQ(plan.reason, "subtask 1: grasp mapping infeasible: palm never reached the object");
}

TEST_F(RobotPlanTest, CollisionOnTheStraightApproachIsFoundAtOneCentimetre) {
  // An obstacle slab 1 cm thick at z in [0.145, 0.155] only at the grasp's (x, y): the straight
  // approach from z 0.17 down to 0.12 crosses it; states 1 cm apart must not step over it.
  const RobotModel* arm = arm_.get();
  ClearanceFunction slab = [arm](const Eigen::VectorXd& q, const Eigen::VectorXd&, int, bool, Eigen::Vector3d*) {
    (void)arm;
    const double z = q[2];
    if (std::abs(q[0] - 0.5) < 0.01 && std::abs(q[1]) < 0.01 && z > 0.145 && z < 0.155) return -0.001;
    return 0.05;
  };
  const RobotPlan plan = PlanRobotTask(system_, input_, slab);
  EXPECT_FALSE(plan.feasible);
  EXPECT_THAT(plan.reason, HasSubstr("subtask 1: collision in the approach"));
  EXPECT_GT(plan.subtasks[0].checked_states, 5);
}

TEST_F(RobotPlanTest, CollidingHumanWaypointIsRepulsedAlongTheApproach) {
  // The human comes in diagonally (x 0.2 → 0.5 while z 0.6 → 0.1); the robot's hand, 2 cm above the
  // human's, would clip a block at x < 0.4, z < 0.35: those waypoints are pushed back (up, against the
  // approach direction) until clear, at most 10 cm; the segment from frame 9 (pushed) to frame 10
  // (clear itself, at x = 0.4) still cuts the block's corner, so frame 10 is pushed with it.
  for (int f = 0; f <= 15; ++f) {
    input_.X_WH[static_cast<std::size_t>(f)].translation() = Eigen::Vector3d(0.2 + 0.02 * f, 0, 0.6 - 0.5 * f / 15.0);
  }
  ClearanceFunction block = [](const Eigen::VectorXd& q, const Eigen::VectorXd&, int, bool, Eigen::Vector3d*) {
    if (q[0] < 0.4 - 1e-9 && q[2] < 0.35) return -0.002;
    return 0.05;
  };
  const RobotPlan plan = PlanRobotTask(system_, input_, block);
  ASSERT_TRUE(plan.feasible) << plan.reason;
  // Frame 9 alone needs 3 cm (z 0.32 → 0.35); the corner adds more, within the 10 cm limit.
  EXPECT_GT(plan.subtasks[0].max_repulsion, 0.03 + 1e-9);
  EXPECT_LE(plan.subtasks[0].max_repulsion, 0.10 + 1e-9);
  int pushed = 0;
  for (const TrajectoryPoint& p : plan.points) {
    if (p.phase == "pregrasp" && p.frame >= 9 && p.frame <= 10) {
      ++pushed;
      const double human_z = 0.6 - 0.5 * p.frame / 15.0 + 0.02;
      EXPECT_GE(p.q_arm[2], p.frame == 9 ? 0.35 : human_z + 0.01 - 1e-9) << "frame " << p.frame;
      EXPECT_NEAR(p.q_arm[0], 0.2 + 0.02 * p.frame, 1e-9);  // only moved along the approach axis
    }
  }
  EXPECT_EQ(pushed, 2);
  // The summary's smallest clearance is the trajectory's, not that of the positions the repulsion
  // tried and rejected (it read -2 mm before 2026-12-22).
  EXPECT_NEAR(plan.subtasks[0].min_clearance, 0.05, 1e-12);
  // Beyond 10 cm the waypoint is dropped rather than kept colliding.
  ClearanceFunction wall = [](const Eigen::VectorXd& q, const Eigen::VectorXd&, int, bool, Eigen::Vector3d*) {
    if (q[0] > 0.33 && q[0] < 0.35) return -0.002;
    return 0.05;
  };
  const RobotPlan dropped = PlanRobotTask(system_, input_, wall);
  ASSERT_FALSE(dropped.feasible);  // the wall cuts every path to the grasp
  EXPECT_THAT(dropped.reason, HasSubstr("subtask 1: collision in the pregrasp"));
}

// The transit from the start to the human's path (docs/translator.md "Arm motion"): of the lifted
// moves (15 cm, then 7.5 cm over the higher pose), the direct move and the fold through the home
// posture, the first whose segments are clear. A ceiling 10 cm above the start (z slide 0.8 m)
// rules out the 15 cm lift (0.95 m): the 7.5 cm one serves; at 5 cm neither lift does, the direct
// move serves. Before, the 15 cm lift was taken whatever it met.
TEST_F(RobotPlanTest, TheTransitTakesTheFirstClearOfItsCandidateMoves) {
  for (const double ceiling : {0.9, 0.85}) {
    const ClearanceFunction below = [ceiling](const Eigen::VectorXd& q, const Eigen::VectorXd&, int, bool, Eigen::Vector3d*) {
      return ceiling - q[2];
    };
    const RobotPlan plan = PlanRobotTask(system_, input_, below);
    ASSERT_TRUE(plan.feasible) << "ceiling " << ceiling << ": " << plan.reason;
    double highest = 0;
    for (const TrajectoryPoint& p : plan.points) highest = std::max(highest, p.q_arm[2]);
    EXPECT_LE(highest, ceiling) << ceiling;
    // 0.9: the 7.5 cm lift over the start (0.8 m) reaches 0.875 m; 0.85: no lift, the start is the highest.
    EXPECT_NEAR(highest, ceiling == 0.9 ? 0.875 : 0.8, 1e-9) << ceiling;
  }
}

// A start configuration inside an obstacle is reported as such, not as a collision later on.
TEST_F(RobotPlanTest, AStartInCollisionIsNamed) {
  const ClearanceFunction above = [](const Eigen::VectorXd& q, const Eigen::VectorXd&, int, bool, Eigen::Vector3d*) {
    return q[2] - 0.85;
  };
  const RobotPlan plan = PlanRobotTask(system_, input_, above);
  EXPECT_FALSE(plan.feasible);
  EXPECT_EQ(plan.reason, "subtask 1: collision at the start configuration (clearance -50.0 mm)");
}

TEST_F(RobotPlanTest, BadInputIsAnError) {
  PlanInput bad = input_;
  bad.subtasks[0].ungrasp_frame = 10;
  try {
    PlanRobotTask(system_, bad, free_);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot plan: subtask 1: frames: expected 2 ≤ g < u < 40, got g 15, u 10");
  }
  bad = input_;
  bad.subtasks[0].X_WO.pop_back();
  EXPECT_THROW(PlanRobotTask(system_, bad, free_), InputError);
  bad = input_;
  bad.t[5] = bad.t[4];
  EXPECT_THROW(PlanRobotTask(system_, bad, free_), InputError);
  ArmHandSystem no_ik = system_;
  no_ik.ik = nullptr;
  EXPECT_THROW(PlanRobotTask(no_ik, input_, free_), InputError);
}

TEST_F(RobotPlanTest, CommandsAreRefusedForAnUnacceptedOrInfeasiblePlan) {
  const RobotPlan plan = PlanRobotTask(system_, input_, free_);
  ASSERT_TRUE(plan.feasible);
  PlanApproval approval;
  try {
    MakeRobotCommands("gantry", "two_finger", plan, {input_.subtasks[0].grasp}, approval);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot commands: plan approval: expected an accepted plan, got one that is not accepted");
  }
  approval.accepted = true;
  approval.by = "ana";
  approval.at = "2026-12-12T10:00:00Z";
  approval.results_digest = "xxh3-128:00000000000000000000000000000000";
  const RobotCommands commands = MakeRobotCommands("gantry", "two_finger", plan, {input_.subtasks[0].grasp}, approval);
  EXPECT_EQ(commands.plan.points.size(), plan.points.size());
  EXPECT_THROW(MakeRobotCommands("gantry", "two_finger", plan, {}, approval), InputError);
  RobotPlan infeasible = plan;
  infeasible.feasible = false;
  infeasible.reason = "subtask 1: collision in the approach";
  EXPECT_THROW(MakeRobotCommands("gantry", "two_finger", infeasible, {input_.subtasks[0].grasp}, approval),
               InputError);
}

}  // namespace
}  // namespace pbd
