// Power grasp speed (issue 7 acceptance: one full power grasp < 200 ms): Kang §7.7's cylindrical
// power grasp {(0)(1)(2345)} (Fig. 76) of assets/objects/cylinder_r33mm.obj by each bundled hand
// (assets/robots, through LoadRobot), the approach tilted 15° and the hand turned 8° off it, as
// tests/io/power_grasp_mapping_test.cc. Timed: CalcPowerGrasp (alignment, approach, adjustment,
// wrapping, contacts and grasp quality); the object model, its oriented points and the hand's
// collision model are built once, outside the loop (they belong to the immutable models).
#include <cmath>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "core/functional_mapping.h"
#include "core/power_grasp.h"
#include "core/units.h"
#include "io/mesh_io.h"
#include "io/robot_description.h"

namespace {

const std::filesystem::path kAssets = std::filesystem::path(PBD_SOURCE_DIR) / "assets";

void BM_PowerGrasp(benchmark::State& state, const std::string& robot_file) {
  const pbd::RobotModel model = pbd::LoadRobot(kAssets / "robots" / robot_file);
  const pbd::RobotCollisionModel cm = pbd::RobotCollisionModel::Make(model);
  const pbd::TriangleMesh mesh = pbd::LoadMesh(kAssets / "objects" / "cylinder_r33mm.obj");
  const pbd::CollisionObject collision = pbd::CollisionObject::Make(mesh, "cylinder_r33mm.obj");
  pbd::SurfaceSamplingParams sp;
  sp.spacing = 0.0025;
  const std::vector<pbd::OrientedPoint> points = pbd::CalcOrientedSurfacePoints(mesh, sp);
  pbd::PowerGraspObject object;
  object.collision = &collision;
  object.points = &points;
  object.X_WO = Eigen::Translation3d(0, -0.5 * pbd::CalcMeshBounds(mesh).max.z(), 0) *
                Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX());
  const double tilt = pbd::DegToRad(15);
  const Eigen::Vector3d approach(std::sin(tilt), 0, std::cos(tilt));
  const Eigen::Isometry3d X_BP =
      model.CalcLinkPoses(pbd::CalcExtendedPosture(model))[model.hand()->pivot_link] * model.hand()->X_LP;
  const Eigen::Isometry3d X_WP = Eigen::Translation3d(-0.048 * approach) *
                                 Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(pbd::DegToRad(8), Eigen::Vector3d::UnitX());
  pbd::PowerGraspCue cue;
  cue.X_WH_grasp = X_WP * X_BP.inverse();
  cue.X_WH_before = cue.X_WH_grasp;
  cue.X_WH_before.translation() -= 0.02 * approach;
  pbd::VirtualFingerConfiguration config;
  config.vfs = {{{0}, 1.0}, {{1}, 1.0}, {{2, 3, 4, 5}, 0.8}};
  const pbd::FunctionalMapping mapping = pbd::MapVirtualFingers(*model.hand(), config);
  int iterations = 0;
  bool feasible = true;
  for (auto _ : state) {
    const pbd::MappedGrasp g = pbd::CalcPowerGrasp(cm, mapping, object, cue);
    iterations = g.iterations;
    feasible = feasible && g.feasible;
    benchmark::DoNotOptimize(g.q.data());
  }
  state.counters["planner_steps"] = iterations;
  state.counters["feasible"] = feasible ? 1 : 0;
  state.counters["object_points"] = static_cast<double>(points.size());
}
BENCHMARK_CAPTURE(BM_PowerGrasp, utah_mit_hand, std::string("utah_mit_hand.robot.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PowerGrasp, salisbury_hand, std::string("salisbury_hand.robot.json"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PowerGrasp, parallel_jaw_gripper, std::string("parallel_jaw_gripper.robot.json"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
