// Fingertip precision grasp speed (issue 7 acceptance: the precision-grasp optimisation < 500 ms):
// CalcPrecisionGrasp — contact estimation (§7.8.2), F_c, the feasibility search and the two-level
// Nelder–Mead / null-space optimisation (§7.8.1, §7.8.3) and the quality measures — on the bundled
// Utah/MIT (16 DOF, redundant fingers: the inner level runs) and Salisbury (9 DOF) hands, the Fig. 78
// block pinch and the Chapter 8 peg. The object's sampling and collision model are built once
// outside the timed loop (they belong to the object model, not to the mapping).
#include <cmath>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "core/functional_mapping.h"
#include "core/precision_grasp.h"
#include "core/primitive_shapes.h"
#include "io/robot_description.h"

namespace {

pbd::ContactPoint HumanTip(int finger, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  pbd::ContactPoint c;
  c.finger = finger;
  c.segment = 2;
  c.p_WQ = p;
  c.n_W = n.normalized();
  return c;
}

pbd::RobotModel LoadHand(const std::string& file) {
  return pbd::LoadRobot(std::filesystem::path(PBD_SOURCE_DIR) / "assets" / "robots" / file);
}

pbd::FunctionalMapping MapGrasp(const pbd::RobotModel& hand, const std::vector<std::vector<int>>& vfs) {
  pbd::VirtualFingerConfiguration config;
  for (const std::vector<int>& fingers : vfs) {
    pbd::VirtualFinger vf;
    vf.fingers = fingers;
    vf.cohesive_index = fingers.size() == 1 ? 1.0 : 0.9;
    config.vfs.push_back(vf);
  }
  return pbd::MapVirtualFingers(*hand.hand(), config);
}

struct Case {
  pbd::RobotModel hand;
  pbd::FunctionalMapping mapping;
  std::vector<pbd::ContactPoint> human;
  pbd::CollisionObject object;
  std::vector<pbd::OrientedPoint> points;
  Eigen::Isometry3d X_WO;
  Eigen::Vector3d p_O_centre;
};

Eigen::Isometry3d ObjectPose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.1, 0.02);
  X.linear() = Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

std::vector<pbd::OrientedPoint> Sample(const pbd::TriangleMesh& mesh) {
  pbd::SurfaceSamplingParams sampling;
  sampling.spacing = 0.0025;
  return pbd::CalcOrientedSurfacePoints(mesh, sampling);
}

// Fig. 78: a 6 × 3 × 6 cm block, thumb on −y against index + middle on +y, 4 cm up.
Case BlockCase(const std::string& file) {
  pbd::RobotModel hand = LoadHand(file);
  pbd::FunctionalMapping mapping = MapGrasp(hand, {{1}, {2, 3}});
  const pbd::TriangleMesh mesh = pbd::MakeBox(0.06, 0.03, 0.06);
  const Eigen::Isometry3d X = ObjectPose();
  const Eigen::Matrix3d R = X.linear();
  std::vector<pbd::ContactPoint> human = {
      HumanTip(1, X * Eigen::Vector3d(0, -0.015, 0.04), R * Eigen::Vector3d(0, -1, 0)),
      HumanTip(2, X * Eigen::Vector3d(-0.01, 0.015, 0.04), R * Eigen::Vector3d(0, 1, 0)),
      HumanTip(3, X * Eigen::Vector3d(0.01, 0.015, 0.04), R * Eigen::Vector3d(0, 1, 0))};
  return Case{std::move(hand), std::move(mapping), std::move(human), pbd::CollisionObject::Make(mesh, "block"),
              Sample(mesh), X, Eigen::Vector3d(0, 0, 0.03)};
}

// Fig. 89: the Chapter 8 peg upright, thumb on one side, four fingers along the axis on the other.
Case PegCase() {
  pbd::RobotModel hand = LoadHand("utah_mit_hand.robot.json");
  pbd::FunctionalMapping mapping = MapGrasp(hand, {{1}, {2, 3, 4, 5}});
  const pbd::TriangleMesh mesh = pbd::MakePeg();
  const Eigen::Isometry3d X = ObjectPose();
  const Eigen::Matrix3d R = X.linear();
  const double r = 0.0125;
  std::vector<pbd::ContactPoint> human = {HumanTip(1, X * Eigen::Vector3d(-r, 0, 0.045), R * Eigen::Vector3d(-1, 0, 0))};
  for (int f = 2; f <= 5; ++f) {
    const double a = 0.15 * (f - 3.5);
    const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
    human.push_back(HumanTip(f, X * (Eigen::Vector3d(0, 0, 0.075 - 0.018 * (f - 2)) + r * n), R * n));
  }
  return Case{std::move(hand), std::move(mapping), std::move(human), pbd::CollisionObject::Make(mesh, "peg"),
              Sample(mesh), X, Eigen::Vector3d(0, 0, 0.045)};
}

void Run(benchmark::State& state, const Case& c, const pbd::PrecisionGraspParams& params = {}) {
  pbd::PrecisionGraspResult r;
  for (auto _ : state) {
    r = pbd::CalcPrecisionGrasp(c.hand, c.mapping, c.human, c.object, c.points, c.X_WO, c.p_O_centre, params);
    benchmark::DoNotOptimize(r);
  }
  state.counters["feasible"] = r.grasp.feasible ? 1 : 0;
  state.counters["evaluations"] = r.evaluations;
  state.counters["C0"] = r.initial_compatibility;
  state.counters["C"] = r.compatibility;
  state.counters["epsilon"] = r.grasp.quality.epsilon;
}

void BM_PrecisionGraspUtahMitBlock(benchmark::State& state) {
  static const Case c = BlockCase("utah_mit_hand.robot.json");
  Run(state, c);
}
BENCHMARK(BM_PrecisionGraspUtahMitBlock)->Unit(benchmark::kMillisecond);

void BM_PrecisionGraspSalisburyBlock(benchmark::State& state) {
  static const Case c = BlockCase("salisbury_hand.robot.json");
  Run(state, c);
}
BENCHMARK(BM_PrecisionGraspSalisburyBlock)->Unit(benchmark::kMillisecond);

// The same block with the scene the translator passes (docs/translator.md "Precision grasps and
// the scene"): the table at the block's base, and a release 10 cm along x_W with another block
// standing 2 cm beside it there.
void BM_PrecisionGraspUtahMitBlockInAScene(benchmark::State& state) {
  static const Case c = BlockCase("utah_mit_hand.robot.json");
  static const pbd::CollisionObject other = pbd::CollisionObject::Make(pbd::MakeBox(0.06, 0.03, 0.06), "other block");
  pbd::PrecisionGraspParams params;
  params.support_z = c.X_WO.translation().z();
  Eigen::Isometry3d X_release = c.X_WO;
  X_release.translation().x() += 0.10;
  Eigen::Isometry3d X_other = X_release;
  X_other.translation() += X_release.linear() * Eigen::Vector3d(0.08, 0, 0);
  params.obstacles = {{&other, X_other, "other block"}};
  params.also_X_WO = {{X_release, "release", {{&other, X_other, "other block"}}}};
  Run(state, c, params);
}
BENCHMARK(BM_PrecisionGraspUtahMitBlockInAScene)->Unit(benchmark::kMillisecond);

void BM_PrecisionGraspUtahMitPeg(benchmark::State& state) {
  static const Case c = PegCase();
  Run(state, c);
}
BENCHMARK(BM_PrecisionGraspUtahMitPeg)->Unit(benchmark::kMillisecond);

}  // namespace
