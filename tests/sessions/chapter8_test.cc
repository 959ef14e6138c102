// The bundled Chapter 8 demonstration (assets/recordings/chapter8_peg_insertion.json, Kang §8):
// its grasps are synthesised as the thesis's — the receptacle's four-fingered disc grasp and the
// peg's five-fingered prismatic grasp (§8.5) — and the analysis recognises them; the translator
// maps both onto every bundled hand and plans the whole task for the gripper.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/grasp_taxonomy.h"
#include "core/robot_collision.h"
#include "core/virtual_finger.h"
#include "sessions/review.h"
#include "sessions/translation.h"
#include "sessions/workflow.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

class Chapter8Test : public ::testing::Test {
 protected:
  // Analyses the bundled recording in this test's own folder.
  Session Analyze(bool adjust, std::vector<RobotTarget> robots = {}) {
    dir_ = testing::MakeTempDir(std::string("chapter8_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    session_ = dir_ / "chapter8.session.json";
    std::filesystem::copy_file(testing::AssetDir() / "recordings/chapter8_peg_insertion.json",
                               dir_ / "chapter8_peg_insertion.json");
    AnalyzeOptions options;
    options.params.adjust_hand_pose = adjust;
    options.robots = std::move(robots);
    return AnalyzeRecording(dir_ / "chapter8_peg_insertion.json", session_, options).session;
  }
  std::filesystem::path dir_, session_;
};

TEST_F(Chapter8Test, RecognisesTheGraspsOfSection85) {
  const Session s = Analyze(true);
  // §8.2: a 2-task, the receptacle picked and placed, then the peg inserted into it.
  ASSERT_EQ(s.results.subtasks.size(), 2u);
  const SubtaskResult& receptacle = s.results.subtasks[0];
  const SubtaskResult& peg = s.results.subtasks[1];
  EXPECT_EQ(receptacle.object.id, "receptacle");
  EXPECT_EQ(peg.object.id, "peg");
  ASSERT_TRUE(receptacle.grasp.has_value());
  ASSERT_TRUE(peg.grasp.has_value());
  // §8.5, first grasp: "Contact code is 011110 (no contact with palm and last finger)", N0 = N1
  // = 4, non-volar, the contacts on a circle (disc fit far below the prismatic fit): "FOUR-FINGERED
  // DISC GRASP". After the §6.3.1 adjustment the index's middle phalanx comes within the 1 cm
  // tolerance but only through its distal joint, behind the fingertip, so it is not a contact of
  // its own (core/hand_contacts.h behind_tip); counted, it made the grasp a disc pinch (N1 = 5).
  // The thesis's VFs are {0}{1}{2 3} (0-based) = {(1)(2)(34)}, C_eff 0.488; on our synthetic
  // receptacle the index, middle and ring contacts are cohesive enough to form one VF.
  EXPECT_EQ(receptacle.grasp->contact_code, "011110");
  EXPECT_FALSE(receptacle.grasp->volar);
  EXPECT_EQ(receptacle.grasp->n0, 4);
  EXPECT_EQ(receptacle.grasp->n1, 4);
  EXPECT_EQ(FormatVirtualFingers(receptacle.grasp->best.vfs), "{(1)(234)}");
  EXPECT_EQ(receptacle.label.type, GraspType::kDiscPrecision);
  EXPECT_EQ(GraspLabelName(receptacle.label), "FOUR-FINGERED DISC GRASP");
  // §8.5, second grasp: "Contact code is 111110 (no contact with palm)", N0 = N1 = 5, VFs
  // {0}{1 2 3 4} = {(1)(2345)}: "FIVE-FINGERED PRISMATIC GRASP".
  EXPECT_EQ(peg.grasp->contact_code, "111110");
  EXPECT_EQ(peg.grasp->n0, 5);
  EXPECT_EQ(peg.grasp->n1, 5);
  EXPECT_EQ(FormatVirtualFingers(peg.grasp->best.vfs), "{(1)(2345)}");
  EXPECT_EQ(peg.label.type, GraspType::kPrismaticPrecision);
  EXPECT_EQ(peg.label.n_fingers, 5);
  EXPECT_EQ(GraspLabelName(peg.label), "FIVE-FINGERED PRISMATIC GRASP");
}

TEST_F(Chapter8Test, WithoutTheAdjustmentTheReceptacleIsTheFourFingeredDiscGrasp) {
  const Session s = Analyze(false);
  ASSERT_EQ(s.results.subtasks.size(), 2u);
  const SubtaskResult& receptacle = s.results.subtasks[0];
  ASSERT_TRUE(receptacle.grasp.has_value());
  EXPECT_EQ(receptacle.grasp->contact_code, "011110");
  EXPECT_EQ(receptacle.grasp->n0, 4);
  EXPECT_EQ(receptacle.grasp->n1, 4);
  EXPECT_EQ(GraspLabelName(receptacle.label), "FOUR-FINGERED DISC GRASP");
  EXPECT_EQ(GraspLabelName(s.results.subtasks[1].label), "FIVE-FINGERED PRISMATIC GRASP");
}

// The report's override editor offers each label as that subtask would take it: an N-fingered
// precision label with the N fingers its grasp has in contact (never "ZERO-FINGERED").
TEST_F(Chapter8Test, TheOverrideEditorNamesEachLabelWithTheSubtasksFingers) {
  Analyze(true);
  ReviewOptions options;
  options.video = false;
  const ReviewResult r = WriteReviewReport(session_, dir_ / "report", options);
  std::ifstream in(r.index);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto row = [&html](int subtask) {
    const std::size_t begin = html.find("<select id=\"label-" + std::to_string(subtask) + "\">");
    return begin == std::string::npos ? std::string() : html.substr(begin, html.find("</select>", begin) - begin);
  };
  EXPECT_THAT(row(1), ::testing::HasSubstr("<option value=\"disc_precision\" selected>FOUR-FINGERED DISC GRASP</option>"));
  EXPECT_THAT(row(1), ::testing::HasSubstr("<option value=\"prismatic_precision\">FOUR-FINGERED PRISMATIC GRASP</option>"));
  EXPECT_THAT(row(2), ::testing::HasSubstr("<option value=\"prismatic_precision\" selected>FIVE-FINGERED PRISMATIC GRASP</option>"));
  EXPECT_THAT(row(2), ::testing::HasSubstr("<option value=\"tripod\">TRIPOD GRASP</option>"));
  EXPECT_EQ(html.find("ZERO-FINGERED"), std::string::npos);
}

TEST_F(Chapter8Test, BothGraspsMapOntoEveryBundledHandAndTheGripperPlansTheTask) {
  Analyze(true);
  std::optional<Eigen::Isometry3d> gripper_base;
  for (const char* hand : {"parallel_jaw_gripper", "utah_mit_hand", "salisbury_hand"}) {
    RobotSystemOptions options;
    options.hand = hand;
    // The larger hands plan from the gripper's base (one attempt: docs/translator.md "Status").
    if (gripper_base) {
      options.X_WA = gripper_base;
      options.mount = "wrist";
    }
    const std::unique_ptr<RobotSystem> robot = RobotSystem::Load(options);
    const TaskTranslation t = TranslateSession(session_, *robot);
    ASSERT_EQ(t.subtasks.size(), 2u) << hand;
    const bool gripper = std::string(hand) == "parallel_jaw_gripper";
    for (const SubtaskTranslation& st : t.subtasks) {
      // Precision labels: Kang §7.8's fingertip precision grasp, every contact on the surface.
      EXPECT_EQ(st.grasp.kind, RobotGraspKind::kPrecision) << hand << " subtask " << st.subtask;
      if (!gripper && st.subtask == 2) {
        // The larger hands cannot hold the peg where the human did and let go of it in the
        // receptacle: their fingers, 1.4 times a human's, would reach into it at the release
        // (the mapping keeps the hand clear of the table and the other objects at the grasp and
        // at the release; docs/translator.md "Precision grasps and the scene").
        EXPECT_FALSE(st.grasp.feasible) << hand;
        EXPECT_THAT(st.grasp.reason, ::testing::HasSubstr("meets object 'receptacle' at the release")) << hand;
        continue;
      }
      ASSERT_TRUE(st.grasp.feasible) << hand << " subtask " << st.subtask << ": " << st.grasp.reason;
      EXPECT_TRUE(robot->hand().WithinLimits(st.grasp.q)) << hand;
      EXPECT_LE(st.grasp.max_penetration, 0.0005) << hand;
      for (const RobotContact& c : st.grasp.contacts) EXPECT_LE(std::abs(c.gap), 0.002) << hand;
      EXPECT_GT(st.grasp.quality.epsilon, 0.0) << hand << " subtask " << st.subtask;
      // Above the table at the grasp (z_W = 0 here), by the search's 3 mm margin.
      const PosedRobotHand posed = robot->hand_collision().Pose(st.grasp.X_WB, st.grasp.q);
      for (const LinkCollisionShapes& link : posed.links) EXPECT_GE(CalcLinkSupportGap(link, 0.0), 0.0) << hand;
    }
    if (gripper) {
      // The whole 2-task plan (Kang §7.5) for the gripper on the PUMA, placed automatically.
      ASSERT_TRUE(t.plan.feasible) << t.plan.reason;
      EXPECT_TRUE(t.arm_placed_automatically);
      ASSERT_EQ(t.plan.subtasks.size(), 2u);
      for (const auto& sp : t.plan.subtasks) {
        EXPECT_GE(sp.min_clearance, 0.0);
      }
      gripper_base = t.X_WA;
    } else {
      // An infeasible plan that says why in one line, never a partial one.
      EXPECT_FALSE(t.plan.feasible) << hand;
      EXPECT_THAT(t.plan.reason, ::testing::HasSubstr("subtask 2: grasp mapping infeasible")) << hand;
      EXPECT_EQ(t.plan.reason.find('\n'), std::string::npos) << hand;
      EXPECT_TRUE(t.plan.points.empty()) << hand;
    }
  }
}

// Issue 8's "a label change re-runs that subtask's mapping": the session keeps each subtask's
// mapping keyed by what it read; a label override maps that subtask again and reuses the other's,
// a refresh with nothing changed reuses everything (the plan too), and the results so made are
// bit-identical to a run from scratch (the emit gate's check passes).
TEST_F(Chapter8Test, ALabelChangeMapsOnlyThatSubtaskAgain) {
  RobotTarget gripper;
  gripper.hand = "parallel_jaw_gripper";
  // The base the automatic placement finds for this task (one attempt: quick under the sanitizers).
  gripper.arm_base = Eigen::Vector3d(-0.189, -0.2, 0.3);
  gripper.mount = "wrist";
  const Session analysed = Analyze(true, {gripper});
  ASSERT_EQ(analysed.results.robots.size(), 1u);
  const TaskTranslation& before = analysed.results.robots[0];
  ASSERT_TRUE(before.plan.feasible) << before.plan.reason;
  ASSERT_EQ(before.subtasks.size(), 2u);

  OverrideEdit edit;
  OverrideEdit::Subtask peg;
  peg.subtask = 2;
  peg.grasp_label = std::optional<GraspType>(GraspType::kTripod);
  edit.subtasks.push_back(peg);
  const ChangeReport changed = ApplyOverrides(session_, edit);
  EXPECT_TRUE(changed.run.recomputed.empty());  // no recognition re-runs for a label
  ASSERT_EQ(changed.robots.size(), 1u);
  EXPECT_EQ(changed.robots[0].first, "parallel_jaw_gripper");
  EXPECT_EQ(changed.robots[0].second.remapped, std::vector<int>{2});
  EXPECT_EQ(changed.robots[0].second.reused, std::vector<int>{1});
  EXPECT_TRUE(changed.robots[0].second.replanned);
  const Session relabelled = LoadSession(session_).session;
  const TaskTranslation& after = relabelled.results.robots[0];
  EXPECT_EQ(after.subtasks[0].input_digest, before.subtasks[0].input_digest);
  EXPECT_EQ(after.subtasks[0].grasp.X_WB.matrix(), before.subtasks[0].grasp.X_WB.matrix());
  EXPECT_NE(after.subtasks[1].input_digest, before.subtasks[1].input_digest);
  EXPECT_EQ(after.subtasks[1].grasp_label, "tripod");
  EXPECT_NE(after.plan_digest, before.plan_digest);

  // Nothing changed: everything reused, the session's results as they were.
  const ChangeReport same = RefreshSession(session_);
  ASSERT_EQ(same.robots.size(), 1u);
  EXPECT_TRUE(same.robots[0].second.remapped.empty());
  EXPECT_EQ(same.robots[0].second.reused, (std::vector<int>{1, 2}));
  EXPECT_FALSE(same.robots[0].second.replanned);
  EXPECT_TRUE(same.changes.empty());

  // Made by reuse, the results are what a run from scratch gives, to the bit: the gate passes.
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  const StoredSession stored = LoadSession(session_);
  EXPECT_THAT(CheckEmitGate(stored, LoadSessionInputs(stored)), ::testing::IsEmpty());
}

}  // namespace
}  // namespace pbd
