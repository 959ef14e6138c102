#include "core/object_motion.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/task_synthesizer.h"
#include "core/units.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

TEST(ObjectMotionTest, PalmReferenceFollowsTheHandExactly) {
  // Hand rotates 90° about z and moves 10 cm along x over three frames; the object starts 5 cm in
  // front of the hand (+x of H) and must keep that offset in the hand's frame.
  std::vector<Eigen::Isometry3d> X_WH{testing::PoseAboutZ(0, 0, 0, 0.1), testing::PoseAboutZ(kPi / 8, 0.02, 0, 0.1), testing::PoseAboutZ(kPi / 4, 0.05, 0, 0.1),
                                      testing::PoseAboutZ(kPi / 2, 0.1, 0, 0.1)};
  const Eigen::Isometry3d X_WO0 = testing::PoseAboutZ(0, 0.05, 0, 0.1);
  const ManipulationMotion m = CalcManipulationMotion(X_WH, MotionProfiles{}, 1, 0, 3, "obj", X_WO0, HandReference::kPalm);
  ASSERT_EQ(m.X_WO.size(), 4u);
  // Frame 3: hand at (0.1, 0, 0.1) facing +y, so the object is at (0.1, 0.05, 0.1).
  EXPECT_NEAR((m.X_WO[3].translation() - Eigen::Vector3d(0.1, 0.05, 0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(m.X_WO[3].linear()).angle(), kPi / 2, 1e-12);
  for (size_t j = 0; j < 4; ++j) {
    EXPECT_TRUE(m.distal[j].isApprox(Eigen::Isometry3d::Identity(), 1e-12));  // palm reference: all proximal
    EXPECT_TRUE(m.total[j].isApprox(m.proximal[j], 1e-12));
  }
  EXPECT_TRUE(m.warnings.empty());
}

TEST(ObjectMotionTest, TotalIsDistalTimesProximalAndPhaseErrors) {
  std::vector<Eigen::Isometry3d> X_WH{testing::PoseAboutZ(0, 0, 0, 0), testing::PoseAboutZ(0.1, 0.01, 0, 0), testing::PoseAboutZ(0.2, 0.03, 0.01, 0)};
  MotionProfiles p;
  p.X_WA = {testing::PoseAboutZ(0, 0.1, 0, 0), testing::PoseAboutZ(0.3, 0.12, 0, 0.01), testing::PoseAboutZ(0.5, 0.1, 0.02, 0)};
  const ManipulationMotion m =
      CalcManipulationMotion(X_WH, p, 2, 0, 2, "obj", testing::PoseAboutZ(0, 1, 0, 0), HandReference::kFingertipPolygon);
  const ManipulationMotion palm = CalcManipulationMotion(X_WH, p, 2, 0, 2, "obj", testing::PoseAboutZ(0, 1, 0, 0));
  for (size_t j = 0; j < 3; ++j) {
    EXPECT_TRUE((m.distal[j] * m.proximal[j]).isApprox(m.total[j], 1e-12));
    EXPECT_TRUE(m.total[j].isApprox(p.X_WA[j] * p.X_WA[0].inverse(), 1e-12));
    EXPECT_TRUE(palm.total[j].isApprox(X_WH[j] * X_WH[0].inverse(), 1e-12));
    EXPECT_TRUE(palm.distal[j].isApprox(m.distal[j], 1e-12));
  }
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0], "subtask 2: manipulation phase of 1 frame(s); the object motion rests on the grasp and ungrasp frames only");
  try {
    CalcManipulationMotion(X_WH, p, 2, 1, 1, "obj", testing::PoseAboutZ(0, 0, 0, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "subtask 2: grasp 1, ungrasp 1: expected grasp < ungrasp");
  }
  EXPECT_THROW(CalcManipulationMotion(X_WH, p, 1, 0, 5, "obj", testing::PoseAboutZ(0, 0, 0, 0)), InputError);
}

TEST(ObjectMotionTest, RecoversSynthesizedPickAndPlaceFinalPose) {
  // Noise-free synthesis: the object rides rigidly with the palm, so the palm-referenced motion
  // carries X_WO_before exactly to X_WO_after. The fingertip-polygon reference also moves with the
  // fingers closing (grasp rest) and opening (ungrasp rest), several cm here (docs/task-analysis.md).
  TaskSynthesisParams p;
  p.subtasks = {SubtaskSpec{}, SubtaskSpec{}};
  p.joint_noise = p.position_noise = p.orientation_noise = 0;
  p.rate = 10;
  const SynthesizedTask task = MakeTaskDemonstration(p);
  const MotionProfiles prof = CalcMotionProfiles(task.demo, HandModel::Make(task.demo.hand));
  std::vector<ManipulationMotion> motions;
  for (size_t s = 0; s < task.truth.subtasks.size(); ++s) {
    const SubtaskTruth& st = task.truth.subtasks[s];
    for (const HandReference ref : {HandReference::kPalm, HandReference::kFingertipPolygon}) {
      const ManipulationMotion m = CalcManipulationMotion(CollectHandPoses(task.demo), prof, static_cast<int>(s) + 1,
                                                          st.grasp_frame, st.ungrasp_frame, st.object_id, st.X_WO_before, ref);
      const double err = (m.X_WO.back().translation() - st.X_WO_after.translation()).norm();
      if (ref == HandReference::kPalm) {
        EXPECT_LT(err, 1e-9) << "subtask " << s;
      } else {
        EXPECT_GT(err, 0.01) << "subtask " << s;
      }
      if (ref == HandReference::kPalm) motions.push_back(m);
    }
  }
  const auto traj = CalcObjectTrajectories(task.demo, motions);
  ASSERT_EQ(traj.size(), task.demo.objects.size());
  for (size_t i = 0; i < traj.size(); ++i) {
    EXPECT_TRUE(traj[i].front().isApprox(*task.demo.objects[i].X_WO_before, 1e-12));
    EXPECT_NEAR((traj[i].back().translation() - task.demo.objects[i].X_WO_after->translation()).norm(), 0, 1e-9);
  }
  EXPECT_THROW(FindObjectPose(task.demo, "nothing", 0), InputError);
}

}  // namespace
}  // namespace pbd
