// The legends and labels over the report's 3-D views (sessions/view_legends.h, SceneDrawer::
// DrawAnnotated) and the goldens of the robot views (the mapped grasp beside the human's, Kang
// Figs. 88/89; the arm and hand executing the task, Fig. 90) on the bundled Chapter 8 task with the
// parallel-jaw gripper, through both renderers.
#include "sessions/view_legends.h"

#include <memory>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "render/camera.h"
#include "render/renderer.h"
#include "sessions/contact_web_scene.h"
#include "sessions/review.h"
#include "sessions/scene_drawer.h"
#include "sessions/translation.h"
#include "sessions/translation_views.h"
#include "tests/render/golden.h"
#include "tests/sessions/analysed_recording.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::ElementsAre;
using ::testing::Field;
using Fixture = testing::AnalysedRecording;

const Fixture& Chapter8() { return testing::AnalyseBundledRecording("chapter8_peg_insertion"); }

std::vector<std::string> Texts(const render::ViewLegend& legend) {
  std::vector<std::string> out;
  for (const render::LegendEntry& e : legend.entries) out.push_back(e.text);
  return out;
}

// The receptacle's {(1)(234)} (tests/sessions/chapter8_test.cc) — one entry per virtual finger in
// its colour, then the web's strokes and the object; no palm entry (the palm does not touch).
TEST(ViewLegendsTest, ContactWebLegendNamesEveryVirtualFinger) {
  const Fixture& f = Chapter8();
  const SubtaskResult& receptacle = f.results.subtasks.at(0);
  ASSERT_TRUE(receptacle.grasp.has_value());
  ASSERT_EQ(receptacle.grasp->best.notation, "{(1)(234)}");
  const render::ViewLegend legend = MakeContactWebLegend(*receptacle.grasp, "receptacle");
  EXPECT_EQ(legend.title, "Contact web \xC2\xB7 frame " + std::to_string(receptacle.grasp->frame) + " \xC2\xB7 {(1)(234)}");
  EXPECT_EQ(legend.corner, render::LegendCorner::kAuto);
  EXPECT_THAT(Texts(legend), ElementsAre("VF1: thumb", "VF2: index, middle, ring", "contact web edges", "object normals",
                                         "hand (bone axes)", "receptacle"));
  for (int k = 0; k < 2; ++k) EXPECT_EQ(legend.entries[static_cast<std::size_t>(k)].color, VirtualFingerColor(k));
  // A palm contact adds the palm point, in its virtual finger's colour.
  GraspRecognition with_palm = *receptacle.grasp;
  with_palm.contacts.push_back(with_palm.contacts.front());
  with_palm.contacts.back().finger = 0;
  with_palm.contacts.back().segment = 0;
  with_palm.best.vfs.push_back({{5}, 1.0});  // a third VF, so that the palm's is the fourth
  with_palm.best.vfs.push_back({{0}, 1.0});
  const render::ViewLegend palm = MakeContactWebLegend(with_palm, "receptacle");
  EXPECT_EQ(palm.entries.at(4).text, "palm's effective contact point");
  EXPECT_EQ(palm.entries.at(4).marker, render::LegendMarker::kLargeDot);
  EXPECT_EQ(palm.entries.at(4).color, VirtualFingerColor(3 /* grey: a fourth VF is not coloured */));
}

// The object-motion view: frame tags at the poses shown, the legend's stationary objects.
TEST(ViewLegendsTest, ObjectMotionLegendAndFrameTags) {
  const Fixture& f = Chapter8();
  const SubtaskResult& peg = f.results.subtasks.at(1);
  std::vector<int> frames;
  const render::Scene scene = MakeObjectMotionScene(f.demo, peg, f.inputs.objects, 5, &frames);
  ASSERT_EQ(frames.size(), 5u);
  ASSERT_EQ(scene.labels.size(), 5u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(scene.labels[i].text, "frame " + std::to_string(frames[i]));
    EXPECT_EQ(scene.labels[i].p_W, scene.points[i].p_W);
  }
  const render::ViewLegend legend = MakeObjectMotionLegend(peg, frames, scene);
  EXPECT_EQ(legend.title, "peg \xC2\xB7 frames " + std::to_string(frames.front()) + " \xE2\x86\x92 " + std::to_string(frames.back()));
  EXPECT_THAT(Texts(legend), ElementsAre("the peg at 5 frames, light \xE2\x86\x92 deep", "path of its centre",
                                         "receptacle (stationary)"));
  EXPECT_EQ(legend.entries[0].marker, render::LegendMarker::kGradient);
  EXPECT_TRUE(MakeObjectMotionLegend(peg, {}, scene).entries.empty());
}

// The annotated contact web as the report writes it (EGL: the legend needs the panel renderer).
TEST(ViewLegendsTest, AnnotatedContactWebGolden) {
  const Fixture& f = Chapter8();
  const SubtaskResult& receptacle = f.results.subtasks.at(0);
  const render::Scene web = MakeContactWebScene(f.demo, receptacle, f.inputs.objects);
  SceneDrawer drawer(render::RendererKind::kEgl, 1);
  const render::Image image = drawer.DrawAnnotated(web, MakeContactWebCamera(web, *receptacle.grasp, 640.0 / 480.0, 1.02), 640, 480,
                                                   MakeContactWebLegend(*receptacle.grasp, "receptacle"));
  EXPECT_TRUE(drawer.annotation_note().empty()) << drawer.annotation_note();
  testing::ExpectMatchesGolden(image, "contact_web_chapter8_receptacle_annotated");
}

// ---- the robot views -----------------------------------------------------------------------

struct GripperTask {
  std::unique_ptr<RobotSystem> robot;
  TaskTranslation translation;
};

// The gripper on the PUMA at the base its automatic placement finds for this task (one attempt).
const GripperTask& Gripper() {
  static const GripperTask task = [] {
    RobotSystemOptions options;
    options.hand = "parallel_jaw_gripper";
    Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
    X_WA.translation() = Eigen::Vector3d(-0.189, -0.2, 0.3);
    options.X_WA = X_WA;
    options.mount = "wrist";
    GripperTask t;
    t.robot = RobotSystem::Load(options);
    t.translation = TranslateTask(*t.robot, Chapter8().inputs, Chapter8().results);
    return t;
  }();
  return task;
}

const Eigen::Isometry3d& PoseAt(const Demonstration& demo, int frame, const std::string& id) {
  for (const ObjectPose& p : demo.frames.at(static_cast<std::size_t>(frame)).objects) {
    if (p.object_id == id) return p.X_WO;
  }
  throw std::runtime_error("no pose of " + id);
}

const LoadedObject& Object(const std::string& id) {
  for (const LoadedObject& o : Chapter8().inputs.objects) {
    if (o.id == id) return o;
  }
  throw std::runtime_error("no object " + id);
}

render::Scene PegGraspScene() {
  const SubtaskTranslation& st = Gripper().translation.subtasks.at(1);
  return MakeRobotGraspScene(*Gripper().robot, st.grasp, Object("peg"), PoseAt(Chapter8().demo, st.grasp_frame, "peg"));
}

render::Scene MidInsertionScene() {
  const GripperTask& g = Gripper();
  const RobotPlan& plan = g.translation.plan;
  double t = -1;
  for (const TrajectoryPoint& p : plan.points) {
    if (p.subtask == 2 && p.phase == "manipulation" && t < 0) t = p.t;
  }
  const ArmHandSystem system = g.robot->MakeArmHandSystem(g.translation.X_WA, g.translation.mount_index);
  return MakeExecutionScene(*g.robot, system, g.translation, CalcExecutionState(plan, t), Chapter8().demo,
                            Chapter8().inputs.objects);
}

TEST(RobotViewsTest, TheGripperPlansTheTaskAndItsLegendsSayWhatIsShown) {
  const GripperTask& g = Gripper();
  ASSERT_TRUE(g.translation.plan.feasible) << g.translation.plan.reason;
  const SubtaskTranslation& st = g.translation.subtasks.at(1);
  ASSERT_TRUE(st.grasp.feasible) << st.grasp.reason;
  const render::ViewLegend robot = MakeRobotGraspLegend("parallel_jaw_gripper", st, "peg");
  EXPECT_EQ(robot.title, "parallel_jaw_gripper \xC2\xB7 precision grasp");
  ASSERT_EQ(robot.entries.size(), 3u);
  EXPECT_EQ(robot.entries[1].text, std::to_string(st.grasp.contacts.size()) + " contacts with their normals");
  EXPECT_THAT(robot.entries[2].text, ::testing::StartsWith("peg, \xCE\xB5 = 0.0"));
  const render::ViewLegend human = MakeHumanGraspLegend(Chapter8().results.subtasks.at(1), st.grasp_frame, "peg");
  EXPECT_EQ(human.title, "Human \xC2\xB7 FIVE-FINGERED PRISMATIC GRASP");
  // A snapshot tile names the subtask, the plan's phase and the time.
  const RobotPlan& plan = g.translation.plan;
  for (const TrajectoryPoint& p : plan.points) {
    if (p.subtask == 2 && p.phase == "grasp") {
      EXPECT_THAT(MakeExecutionLegend(plan, p.t).title, ::testing::StartsWith("Subtask 2 \xC2\xB7 grasp \xC2\xB7 t = "));
      break;
    }
  }
  // The execution scene: the arm, the gripper and the objects.
  const render::Scene mid = MidInsertionScene();
  const auto find = [&](const std::string& name) -> const render::SceneMesh* {
    for (const render::SceneMesh& m : mid.meshes)
      if (m.name == name) return &m;
    return nullptr;
  };
  const render::SceneMesh* receptacle = find("receptacle");
  const render::SceneMesh* peg = find("peg");
  const render::SceneMesh* left = find("left_jaw box");
  const render::SceneMesh* right = find("right_jaw box");
  ASSERT_TRUE(receptacle && peg && left && right);
  int arm_links = 0;
  for (const render::SceneMesh& m : mid.meshes) arm_links += m.name.rfind("link_", 0) == 0 ? 1 : 0;
  EXPECT_GE(arm_links, 7);  // the PUMA's links 0-6, some of several pieces
  // The manipulation's first state: the peg, grasped where it lay, between the two jaws — its
  // axis (z of its frame, here along y_W) crosses the segment joining the jaws' centres inside its
  // middle half.
  const auto centre_W = [](const render::SceneMesh& m) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3f& v : m.vertices) c += v.cast<double>();
    return Eigen::Vector3d(m.X_WM * (c / static_cast<double>(m.vertices.size())));
  };
  const Eigen::Vector3d a = centre_W(*left), u = centre_W(*right) - a;
  const Eigen::Vector3d o = peg->X_WM.translation(), d = peg->X_WM.linear().col(2);
  const Eigen::Vector3d n = u.cross(d).normalized();  // the common perpendicular of jaw segment and axis
  EXPECT_LT(std::abs((o - a).dot(n)), 0.03);           // the axis passes within 3 cm of the jaw segment
  // Where the axis crosses the jaws' line, in the plane of both: solve a + s u = o + r d.
  Eigen::Matrix<double, 3, 2> A;
  A << u, -d;
  const Eigen::Vector2d sr = A.colPivHouseholderQr().solve(o - a);
  EXPECT_GT(sr[0], 0.25);
  EXPECT_LT(sr[0], 0.75);
  EXPECT_GT(u.norm(), 0.02);  // the jaws open round the peg
}

void CheckRobotView(const render::Scene& scene, render::RendererKind kind, const std::string& golden, double margin) {
  const render::Camera camera = FrameOn(scene, render::CameraPreset::kIso, 640.0 / 480.0, margin);
  testing::ExpectMatchesGolden(render::Renderer::Make(kind)->Render(scene, camera, {}), golden);
}

TEST(RobotViewsTest, GraspGoldenEgl) { CheckRobotView(PegGraspScene(), render::RendererKind::kEgl, "robot_grasp_chapter8_peg_egl", 1.05); }
TEST(RobotViewsTest, GraspGoldenEmbree) {
  CheckRobotView(PegGraspScene(), render::RendererKind::kEmbree, "robot_grasp_chapter8_peg_embree", 1.05);
}
TEST(RobotViewsTest, ExecutionGoldenEgl) {
  CheckRobotView(MidInsertionScene(), render::RendererKind::kEgl, "robot_execution_chapter8_egl", 1.02);
}
TEST(RobotViewsTest, ExecutionGoldenEmbree) {
  CheckRobotView(MidInsertionScene(), render::RendererKind::kEmbree, "robot_execution_chapter8_embree", 1.02);
}

}  // namespace
}  // namespace pbd
