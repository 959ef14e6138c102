#include "sessions/translation.h"

#include <filesystem>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/robot_collision.h"
#include "io/commands_json.h"
#include "sessions/batch.h"
#include "render/image.h"
#include "sessions/review.h"
#include "sessions/translation_views.h"
#include "sessions/workflow.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(RobotSystemTest, BundledPumaUsesTheClosedFormAndOffersThreeMounts) {
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load({});
  EXPECT_EQ(robot->arm_name(), "puma560");
  EXPECT_EQ(robot->hand_name(), "utah_mit_hand");
  // The bundled URDF reproduces Corke's DH kinematics (with its flange offset): closed-form IK.
  EXPECT_TRUE(robot->closed_form_ik());
  ASSERT_EQ(robot->mounts().size(), 3u);
  EXPECT_EQ(robot->mounts()[0].first, "wrist");
  EXPECT_EQ(robot->mounts()[1].first, "back");
  EXPECT_EQ(robot->mounts()[2].first, "thumb-side");
  // Each mount faces the flange's z onto the hand from its side: for "back" that is the pivot's z.
  const RobotHandDeclaration& hand = *robot->hand().hand();
  const Eigen::Isometry3d X_BP =
      robot->hand().CalcLinkPoses(robot->hand().MidPositions())[static_cast<std::size_t>(hand.pivot_link)] * hand.X_LP;
  const Eigen::Isometry3d X_BF_back = robot->mounts()[1].second.inverse();
  EXPECT_TRUE(X_BF_back.linear().col(2).isApprox(X_BP.linear().col(2), 1e-12));
  // The flange lies behind the palm: its offset from the pivot points against the pivot's z.
  EXPECT_LT((X_BF_back.translation() - X_BP.translation()).dot(X_BP.linear().col(2)), -0.03 + 1e-9);
  // The IK of the system reproduces a reachable flange pose.
  const ArmHandSystem system = robot->MakeArmHandSystem(Eigen::Isometry3d::Identity(), 0);
  Eigen::VectorXd q(6);
  q << 0.2, -0.6, 0.4, 0.3, -0.5, 0.7;
  const RobotArmDeclaration& arm = *robot->arm().arm();
  const Eigen::Isometry3d X_AF = robot->arm().CalcLinkPoses(q)[static_cast<std::size_t>(arm.flange_link)] * arm.X_LF;
  const std::optional<Eigen::VectorXd> back = system.ik(X_AF, q);
  ASSERT_TRUE(back.has_value());
  EXPECT_LT((*back - q).norm(), 1e-6);
}

TEST(RobotSystemTest, BadChoicesAreClearErrors) {
  RobotSystemOptions o;
  o.mount = "elbow";
  try {
    RobotSystem::Load(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot system: mount 'elbow': expected one of wrist, back, thumb-side");
  }
  RobotSystemOptions swapped;
  swapped.arm = "utah_mit_hand";  // a hand file where the arm goes
  try {
    RobotSystem::Load(swapped);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("utah_mit_hand.robot.json: arm: expected an arm declaration (flange link), got none"));
  }
  RobotSystemOptions missing;
  missing.hand = "no_such_hand";
  EXPECT_THROW(RobotSystem::Load(missing), InputError);
}

TEST(RobotSystemTest, HumanToRobotHandPutsThePivotOnThePalm) {
  // Kang §7.5, §7.7.1: the robot's pivot frame on the human palm's: origin on the palm's volar
  // plane between the fingers (the MCP row's middle, p_HP moved distally to it), z along the
  // outward volar normal.
  const HandModel human = HandModel::Make({});
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load({});
  const Eigen::Isometry3d X_HB = CalcHumanToRobotHand(human, robot->hand());
  const RobotHandDeclaration& hand = *robot->hand().hand();
  const Eigen::Isometry3d X_HP =
      X_HB * robot->hand().CalcLinkPoses(robot->hand().MidPositions())[static_cast<std::size_t>(hand.pivot_link)] *
      hand.X_LP;
  const HandPose pose = human.CalcForwardKinematics(HandJoints::Zero());
  const Eigen::Vector3d p_H_between(0.5 * (pose.p_HJ[1][0].x() + pose.p_HJ[4][0].x()), pose.p_HP.y(), pose.p_HP.z());
  EXPECT_LT((X_HP.translation() - p_H_between).norm(), 1e-12);
  EXPECT_NEAR(p_H_between.x() - pose.p_HP.x(), 0.0385, 0.0005);  // distal of the palm's centre, at HL 18.9 cm
  EXPECT_TRUE(X_HP.linear().col(2).isApprox(pose.n_HP.normalized(), 1e-12));
  // x runs from the thumb towards the fingers: positive along the hand's distal axis.
  EXPECT_GT(X_HP.linear().col(0).x(), 0.5);
}

// A session of the bundled pick-and-place in a folder of its own (ctest runs tests in parallel,
// each in its own process). `adjust`: with the §6.3.1 hand-pose adjustment, as `pbd analyze` runs —
// the grasp's contacts, hence a feasible robot grasp, depend on it; it is the slow part under the
// sanitizers, so only the tests that need a feasible plan use it.
class TranslationTest : public ::testing::Test {
 protected:
  void Analyze(bool adjust, std::vector<RobotTarget> robots = {}) {
    dir_ = testing::MakeTempDir(std::string("translation_") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    session_ = dir_ / "pick.session.json";
    std::filesystem::copy_file(testing::AssetDir() / "recordings/pick_and_place_cylinder.json",
                               dir_ / "pick_and_place_cylinder.json");
    AnalyzeOptions options;
    options.params.adjust_hand_pose = adjust;
    options.robots = std::move(robots);
    AnalyzeRecording(dir_ / "pick_and_place_cylinder.json", session_, options);
  }
  std::filesystem::path dir_, session_;
};

// docs/translator.md "The power grasp and the table": the human's reach came down onto the
// cylinder; with the palm turned to that approach (§7.7.2) the Salisbury hand's left finger ended
// 21.9 mm under the table. Aligned level instead, it wraps the cylinder clear of the table and the
// whole pick-and-place plans.
TEST_F(TranslationTest, ThePowerGraspLevelsItsPalmWhenTheTableIsInTheFingersWay) {
  Analyze(true);
  RobotSystemOptions options;
  options.hand = "salisbury_hand";
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load(options);
  const TaskTranslation t = TranslateSession(session_, *robot);
  ASSERT_EQ(t.subtasks.size(), 1u);
  const MappedGrasp& g = t.subtasks[0].grasp;
  ASSERT_TRUE(g.feasible) << g.reason;
  EXPECT_EQ(g.kind, RobotGraspKind::kPower);
  EXPECT_THAT(g.functional.notes, ::testing::Contains(HasSubstr("the approach's downward part removed")));
  EXPECT_GT(g.quality.epsilon, 0.1);
  for (const LinkCollisionShapes& link : robot->hand_collision().Pose(g.X_WB, g.q).links) {
    EXPECT_GE(CalcLinkSupportGap(link, 0.0), -1e-5);  // the table at z_W = 0
  }
  EXPECT_TRUE(t.plan.feasible) << t.plan.reason;
}

// An operator's arm base beside the table (0.8, 0, 0.3 m): the arm cannot put the hand 25 cm
// above the grasp there, so the start is the highest of 20, 15, 10 cm it can (docs/translator.md
// "Arm motion"); before, the start fell back to the arm's home posture, its hand 0.62 m down
// through the table, and the plan failed with a collision "in the pregrasp".
TEST_F(TranslationTest, AManualArmBaseStartsFromTheHighestReadyPoseItReaches) {
  Analyze(true);
  RobotSystemOptions options;
  options.hand = "utah_mit_hand";
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  X_WA.translation() = Eigen::Vector3d(0.8, 0.0, 0.3);
  options.X_WA = X_WA;
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load(options);
  const TaskTranslation t = TranslateSession(session_, *robot);
  ASSERT_TRUE(t.plan.feasible) << t.plan.reason;
  EXPECT_TRUE(t.X_WA.translation().isApprox(X_WA.translation()));
  ASSERT_EQ(t.subtasks.size(), 1u);
  const ArmHandSystem system = robot->MakeArmHandSystem(t.X_WA, t.mount_index);
  const double above = CalcHandBasePose(system, t.plan.points.front().q_arm).translation().z() -
                       t.subtasks[0].grasp.X_WB.translation().z();
  EXPECT_GE(above, 0.10 - 1e-6);
  EXPECT_LE(above, 0.20 + 1e-6);
}

TEST_F(TranslationTest, CylinderPowerGraspMapsOntoTheUtahMitHandAndEmits) {
  RobotTarget utah;
  utah.hand = "utah_mit_hand";
  Analyze(true, {utah});
  const std::unique_ptr<RobotSystem> robot = RobotSystem::Load({});
  // The session keeps the mapping and the plan; read back they are what `pbd plan` computes from
  // the saved session, to the bit (the translator plans from the results as the file holds them).
  const Session saved = LoadSession(session_).session;
  ASSERT_EQ(saved.results.robots.size(), 1u);
  const TaskTranslation& t = saved.results.robots[0];
  const TaskTranslation again = TranslateSession(session_, *robot);
  ASSERT_EQ(again.plan.points.size(), t.plan.points.size());
  for (std::size_t k = 0; k < t.plan.points.size(); ++k) {
    ASSERT_EQ(again.plan.points[k].t, t.plan.points[k].t) << k;
    ASSERT_EQ(again.plan.points[k].q_arm, t.plan.points[k].q_arm) << k;
  }
  ASSERT_EQ(t.subtasks.size(), 1u);
  const SubtaskTranslation& st = t.subtasks[0];
  EXPECT_EQ(st.object_id, "cylinder");
  EXPECT_EQ(st.grasp.kind, RobotGraspKind::kPower);  // a volar (power) label: Kang §7.7
  ASSERT_TRUE(st.grasp.feasible) << st.grasp.reason;
  EXPECT_EQ(st.grasp.max_penetration, 0.0);
  EXPECT_GT(st.grasp.quality.epsilon, 0.0);
  EXPECT_TRUE(st.grasp.quality.force_closure);
  for (const RobotContact& c : st.grasp.contacts) EXPECT_LE(c.gap, 0.002 + 1e-12);
  EXPECT_TRUE(robot->hand().WithinLimits(st.grasp.q));
  // The functional mapping assigns the human thumb's VF to the primary finger (Fig. 73).
  bool thumb_to_primary = false;
  for (const VirtualFingerAssignment& a : st.grasp.functional.assignments) {
    for (int rf : a.robot_fingers) {
      const bool has_thumb = std::find(a.human_fingers.begin(), a.human_fingers.end(), 1) != a.human_fingers.end();
      if (has_thumb && robot->hand().hand()->fingers[static_cast<std::size_t>(rf)].role == RobotFingerRole::kPrimary) {
        thumb_to_primary = true;
      }
    }
  }
  EXPECT_TRUE(thumb_to_primary);
  // The whole plan (Kang §7.5) is feasible: the PUMA placed automatically, the hand mounted at the
  // wrist, the phases in order, the grasp state at the mapped grasp carried with the object.
  ASSERT_TRUE(t.plan.feasible) << t.plan.reason;
  EXPECT_TRUE(t.arm_placed_automatically);
  EXPECT_EQ(t.mount, "wrist");
  std::vector<std::string> phases;
  for (const TrajectoryPoint& p : t.plan.points) {
    if (phases.empty() || phases.back() != p.phase) phases.push_back(p.phase);
  }
  EXPECT_EQ(phases, (std::vector<std::string>{"pregrasp", "approach", "grasp", "manipulation", "ungrasp", "depart"}));
  const ArmHandSystem system = robot->MakeArmHandSystem(t.X_WA, t.mount_index);
  const Eigen::VectorXd v_arm = robot->arm().VelocityLimits();
  for (std::size_t k = 1; k < t.plan.points.size(); ++k) {
    const TrajectoryPoint& a = t.plan.points[k - 1];
    const TrajectoryPoint& b = t.plan.points[k];
    ASSERT_GT(b.t, a.t);
    EXPECT_TRUE(robot->arm().WithinLimits(b.q_arm));
    EXPECT_TRUE(robot->hand().WithinLimits(b.q_hand));
    for (int j = 0; j < 6; ++j) EXPECT_LE(std::abs(b.q_arm[j] - a.q_arm[j]) / (b.t - a.t), v_arm[j] * (1 + 1e-9));
  }
  for (const TrajectoryPoint& p : t.plan.points) {
    if (p.phase != "grasp") continue;
    EXPECT_TRUE(p.q_hand.isApprox(st.grasp.q));
    break;
  }
  EXPECT_GT(t.plan.subtasks[0].checked_states, 100);
  EXPECT_GE(t.plan.subtasks[0].min_clearance, 0.0);

  // Accepted, `emit` writes the session's robot's block and the CSV.
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  const std::filesystem::path out = dir_ / "commands.json";
  EmitCommands(session_, out);
  const std::string json = testing::ReadFile(out);
  EXPECT_THAT(json, HasSubstr("\"arm\": \"puma560\""));
  EXPECT_THAT(json, HasSubstr("\"hand\": \"utah_mit_hand\""));
  EXPECT_THAT(json, HasSubstr("\"by\": \"ana\""));
  EXPECT_THAT(json, HasSubstr("\"phase\": \"manipulation\""));
  const std::string csv = testing::ReadFile(dir_ / "commands.csv");
  EXPECT_THAT(csv, StartsWith("t,subtask,phase,frame,joint1,joint2,joint3,joint4,joint5,joint6,"));
  EXPECT_THAT(csv, HasSubstr(",qd_joint1,"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n') > 100, true);
}


TEST_F(TranslationTest, EmitRefusesAnInfeasiblePlanAndAHandNotInTheSession) {
  RobotTarget far;
  far.hand = "utah_mit_hand";
  far.arm_base = Eigen::Vector3d(5.0, 5.0, 0.5);  // 7 m away: nothing is reachable
  Analyze(false, {far});
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  const std::filesystem::path out = dir_ / "commands.json";
  try {
    EmitCommands(session_, out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    // Without the hand-pose adjustment the grasp mapping may already fail; either way: refused.
    EXPECT_THAT(e.what(), HasSubstr("not emitted: the robot plan (puma560 + utah_mit_hand) is infeasible: "));
  }
  // A hand the session was not analysed with: its plan was never reviewed, so never emitted.
  try {
    EmitCommands(session_, out, "salisbury_hand");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the robot hand 'salisbury_hand' is not one of the session's robots (utah_mit_hand)"));
    EXPECT_THAT(e.what(), HasSubstr("--robot salisbury_hand"));
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "commands.csv"));
  // The robots are part of what was accepted: without them the acceptance is void until renewed;
  // then the task-level commands are written as before ("robot": null).
  const ChangeReport removed = RefreshSession(session_, std::vector<RobotTarget>{});
  EXPECT_THAT(removed.changes, ::testing::Contains("robot utah_mit_hand: removed"));
  EXPECT_THROW(EmitCommands(session_, out), InputError);
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  EmitCommands(session_, out);
  EXPECT_THAT(testing::ReadFile(out), HasSubstr("\"robot\": null"));
}

TEST_F(TranslationTest, EmitWithARobotIsGatedByAcceptance) {
  RobotTarget utah;
  utah.hand = "utah_mit_hand";
  Analyze(false, {utah});
  try {
    EmitCommands(session_, dir_ / "commands.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not emitted: the task is not accepted"));
    EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("robot plan")));  // the acceptance gate comes first
  }
}

TEST_F(TranslationTest, ReviewAndBatchWithRobots) {
  Analyze(true);
  ReviewOptions options;
  options.video = false;
  options.robots = {"utah_mit_hand", "parallel_jaw_gripper"};
  const ReviewResult r = WriteReviewReport(session_, dir_ / "report", options);
  ASSERT_EQ(r.robot_plans.size(), 2u);
  const RobotPlanSummary utah = ReadRobotPlanSummary(r.robot_plans[0]);
  EXPECT_EQ(utah.arm, "puma560");
  EXPECT_EQ(utah.hand, "utah_mit_hand");
  EXPECT_TRUE(utah.feasible) << utah.reason;
  EXPECT_GT(utah.states, 100);
  const RobotPlanSummary gripper = ReadRobotPlanSummary(r.robot_plans[1]);
  EXPECT_FALSE(gripper.feasible);
  EXPECT_THAT(gripper.reason, StartsWith("subtask 1: grasp mapping infeasible: "));
  const std::string html = testing::ReadFile(r.index);
  EXPECT_THAT(html, HasSubstr("Robot plan (puma560 + utah_mit_hand)"));
  EXPECT_THAT(html, HasSubstr("Robot grasp (utah_mit_hand)"));
  EXPECT_THAT(html, HasSubstr("robot_utah_mit_hand/subtask_1_grasp.png"));
  EXPECT_THAT(html, HasSubstr("Robot plan for puma560 + parallel_jaw_gripper is infeasible"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "report/robot_utah_mit_hand/subtask_1_robot.png"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "report/robot_parallel_jaw_gripper/subtask_1_robot.png"));
  // Kang Fig. 90: the feasible robot's execution — snapshots at the grasp, mid-manipulation and the
  // release, 320 × 240 each in one row; no video without the replay; nothing for the infeasible one.
  EXPECT_THAT(html, HasSubstr("Robot execution — puma560 + utah_mit_hand"));
  EXPECT_THAT(html, HasSubstr("href=\"#robot-utah_mit_hand\""));
  EXPECT_THAT(html, HasSubstr("robot_utah_mit_hand/execution.png"));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("Robot execution — puma560 + parallel_jaw_gripper")));
  const render::Image snapshots = render::LoadImageFile(dir_ / "report/robot_utah_mit_hand/execution.png");
  EXPECT_EQ(snapshots.width, 3 * 320);
  EXPECT_EQ(snapshots.height, 240);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "report/robot_utah_mit_hand/execution.webm"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "report/robot_parallel_jaw_gripper/execution.png"));

  // The session as an input (reviewed as is); two robots side by side in the index.
  BatchOptions batch;
  batch.robots = {"parallel_jaw_gripper"};
  std::ostringstream progress;
  const BatchResult b = RunBatch({session_}, dir_ / "batch", batch, &progress);
  EXPECT_EQ(b.failed, 0) << progress.str();
  const std::string index = testing::ReadFile(b.index);
  EXPECT_THAT(index, HasSubstr("<th>Robot plan: puma560 + parallel_jaw_gripper</th>"));
  EXPECT_THAT(index, HasSubstr(">infeasible: subtask 1: grasp mapping infeasible: "));
  // Resuming with other robots redoes the item (the robots are part of its stamp); the index then
  // has exactly the new robots (the old robot folders are gone).
  batch.robots = {"utah_mit_hand"};
  const BatchResult again = RunBatch({session_}, dir_ / "batch", batch, &progress);
  EXPECT_EQ(again.skipped, 0);
  EXPECT_EQ(again.done, 1);
  const std::string index2 = testing::ReadFile(again.index);
  EXPECT_THAT(index2, HasSubstr("<th>Robot plan: puma560 + utah_mit_hand</th>"));
  EXPECT_THAT(index2, HasSubstr(">feasible, "));
  EXPECT_THAT(index2, ::testing::Not(HasSubstr("parallel_jaw_gripper")));
}


TEST(ExecutionStateTest, InterpolatesBetweenTrajectoryPoints) {
  RobotPlan plan;
  for (int k = 0; k < 3; ++k) {
    TrajectoryPoint p;
    p.t = k * 2.0;
    p.q_arm = Eigen::VectorXd::Constant(2, k * 1.0);
    p.q_hand = Eigen::VectorXd::Constant(1, -k * 0.5);
    plan.points.push_back(p);
  }
  const ExecutionState mid = CalcExecutionState(plan, 3.0);
  EXPECT_EQ(mid.point, 1);
  EXPECT_NEAR(mid.q_arm[0], 1.5, 1e-12);
  EXPECT_NEAR(mid.q_hand[0], -0.75, 1e-12);
  const ExecutionState before = CalcExecutionState(plan, -1.0);
  EXPECT_EQ(before.point, 0);
  EXPECT_NEAR(before.q_arm[1], 0.0, 1e-12);
  const ExecutionState after = CalcExecutionState(plan, 9.0);
  EXPECT_EQ(after.point, 2);
  EXPECT_NEAR(after.q_arm[0], 2.0, 1e-12);
  const ExecutionState at = CalcExecutionState(plan, 2.0);
  EXPECT_EQ(at.point, 1);
  EXPECT_NEAR(at.q_arm[0], 1.0, 1e-12);
}

TEST(RobotPlanSummaryTest, BadFilesAreClearErrors) {
  const std::filesystem::path dir = testing::MakeTempDir("robot_plan_summary");
  testing::WriteFile(dir / "a.json", "{\"format\": \"pbd-commands\", \"version\": 1}");
  try {
    ReadRobotPlanSummary(dir / "a.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a.json: field 'format': expected \"pbd-robot-plan\""));
  }
  testing::WriteFile(dir / "b.json", "{\"format\": \"pbd-robot-plan\", \"version\": 1, \"robot\": {}}");
  EXPECT_THROW(ReadRobotPlanSummary(dir / "b.json"), InputError);
}

}  // namespace
}  // namespace pbd
