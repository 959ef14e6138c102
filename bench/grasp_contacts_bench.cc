// Hand contacts and hand-pose adjustment speed (issue 4 acceptance: contacts at a frame against a
// 20k-triangle mesh < 1 ms; the full adjustment search, ~4,000 orientations, < 100 ms on one core).
// The grasp is the synthetic cylindrical power grasp (core/grasp_synthesizer.h), evaluated against
// a 21,000-triangle cylinder of the same size and, when ../shared/data is present, the scanned YCB
// soup can (16,384 triangles).
#include <cmath>
#include <filesystem>
#include <memory>

#include <benchmark/benchmark.h>

#include "core/grasp_synthesizer.h"
#include "core/hand_contacts.h"
#include "core/hand_pose_adjustment.h"
#include "core/primitive_shapes.h"
#include "core/units.h"
#include "io/mesh_io.h"

namespace {

struct Scene {
  pbd::HandModel model = pbd::HandModel::Make({});
  pbd::SyntheticGrasp grasp;
  std::unique_ptr<pbd::CollisionObject> object;
  Eigen::Vector3d p_W_sensor;
  Eigen::Isometry3d X_WH_perturbed;
};

// The synthetic grasp of `kind` (on `mesh`, or on the kind's own object), its orientation off by
// `degrees` about `axis` (W) about the sensor point on the back of the hand.
Scene MakeScene(const pbd::TriangleMesh& mesh, bool synthesize_on_mesh,
                pbd::SyntheticGraspKind kind = pbd::SyntheticGraspKind::kCylindricalPower, double degrees = 8,
                const Eigen::Vector3d& axis = Eigen::Vector3d(0, 1, 1).normalized()) {
  Scene s;
  s.grasp = synthesize_on_mesh ? pbd::MakeSyntheticGrasp(s.model, kind, mesh) : pbd::MakeSyntheticGrasp(s.model, kind);
  s.object = std::make_unique<pbd::CollisionObject>(pbd::CollisionObject::Make(mesh, "bench mesh"));
  s.p_W_sensor = s.grasp.X_WH * Eigen::Vector3d(0.06, 0, 0.02);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(pbd::DegToRad(degrees), axis).toRotationMatrix();
  s.X_WH_perturbed = s.grasp.X_WH;
  s.X_WH_perturbed.linear() = R * s.grasp.X_WH.linear();
  s.X_WH_perturbed.translation() = s.p_W_sensor + R * (s.grasp.X_WH.translation() - s.p_W_sensor);
  return s;
}

// The 3.3 cm × 15 cm cylinder tessellated finely: 500 sides × 20 rings (20,000 side triangles)
// plus two 500-triangle cap fans, 21,000 triangles, counter-clockwise from outside.
pbd::TriangleMesh MakeFineCylinder() {
  constexpr int kAround = 500, kRings = 20;
  constexpr double kRadius = 0.033, kHeight = 0.15;
  pbd::TriangleMesh m;
  for (int r = 0; r <= kRings; ++r) {
    for (int k = 0; k < kAround; ++k) {
      const double a = 2 * 3.14159265358979323846 * k / kAround;
      m.vertices.emplace_back(kRadius * std::cos(a), kRadius * std::sin(a), kHeight * r / kRings);
    }
  }
  const auto at = [](int r, int k) { return r * kAround + (k % kAround); };
  for (int r = 0; r < kRings; ++r) {
    for (int k = 0; k < kAround; ++k) {
      m.triangles.emplace_back(at(r, k), at(r, k + 1), at(r + 1, k + 1));
      m.triangles.emplace_back(at(r, k), at(r + 1, k + 1), at(r + 1, k));
    }
  }
  const int bottom = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 0);
  m.vertices.emplace_back(0, 0, kHeight);
  for (int k = 0; k < kAround; ++k) {
    m.triangles.emplace_back(bottom, at(0, k + 1), at(0, k));
    m.triangles.emplace_back(bottom + 1, at(kRings, k), at(kRings, k + 1));
  }
  return m;
}

Scene& Cylinder20k() {
  static Scene s = MakeScene(MakeFineCylinder(), false);
  return s;
}

Scene* SoupCan() {
  static std::unique_ptr<Scene> s = [] {
    const std::filesystem::path p =
        std::filesystem::path(PBD_SHARED_DATA_DIR) / "objects/ycb/005_tomato_soup_can/005_tomato_soup_can.obj";
    if (!std::filesystem::exists(p)) return std::unique_ptr<Scene>();
    pbd::TriangleMesh can = pbd::LoadMesh(p);
    for (Eigen::Vector3d& v : can.vertices) v += Eigen::Vector3d(0.01, -0.084, -0.002);
    return std::make_unique<Scene>(MakeScene(can, true));
  }();
  return s.get();
}

// `smallest_first`: the pipeline's order of the palm's pieces (HandContactParams::palm_smallest_first).
void RunContacts(benchmark::State& state, Scene& s, bool smallest_first = false) {
  state.counters["triangles"] = static_cast<double>(s.object->mesh().triangles.size());
  pbd::HandContactParams params;
  params.palm_smallest_first = smallest_first;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        pbd::CalcHandContacts(s.model, s.grasp.q, s.grasp.X_WH, *s.object, s.grasp.X_WO, params));
  }
}

void RunAdjustment(benchmark::State& state, Scene& s) {
  // The distance grid is built once per object model, on first use: not part of the search.
  benchmark::DoNotOptimize(s.object->CalcApproxSignedDistance(Eigen::Vector3d::Zero()));
  int orientations = 0;
  for (auto _ : state) {
    const pbd::HandPoseAdjustment a =
        pbd::AdjustHandPose(s.model, s.grasp.q, s.X_WH_perturbed, s.p_W_sensor, *s.object, s.grasp.X_WO);
    orientations = a.orientations_evaluated;
    benchmark::DoNotOptimize(a);
  }
  state.counters["orientations"] = orientations;
}

void BM_HandContacts_Cylinder20k(benchmark::State& state) { RunContacts(state, Cylinder20k()); }
BENCHMARK(BM_HandContacts_Cylinder20k)->Unit(benchmark::kMicrosecond);

void BM_HandContacts_Cylinder20k_PipelineOrder(benchmark::State& state) { RunContacts(state, Cylinder20k(), true); }
BENCHMARK(BM_HandContacts_Cylinder20k_PipelineOrder)->Unit(benchmark::kMicrosecond);

void BM_AdjustHandPose_Cylinder20k(benchmark::State& state) { RunAdjustment(state, Cylinder20k()); }
BENCHMARK(BM_AdjustHandPose_Cylinder20k)->Unit(benchmark::kMillisecond);

// The worst case: every orientation interpenetrates (the type 2 coal-hammer wrapped round its
// cylinder, 10° about x_W), so all 4,161 are tested, then the penalised pass runs.
void BM_AdjustHandPose_AllOrientationsPenetrate(benchmark::State& state) {
  static Scene s = MakeScene(pbd::MakeSyntheticGraspObject(pbd::SyntheticGraspKind::kCoalHammerType2), false,
                             pbd::SyntheticGraspKind::kCoalHammerType2, 10, Eigen::Vector3d::UnitX());
  RunAdjustment(state, s);
}
BENCHMARK(BM_AdjustHandPose_AllOrientationsPenetrate)->Unit(benchmark::kMillisecond);

void BM_HandContacts_SoupCan(benchmark::State& state) {
  if (SoupCan() == nullptr) {
    state.SkipWithError("shared data absent");
    return;
  }
  RunContacts(state, *SoupCan());
}
BENCHMARK(BM_HandContacts_SoupCan)->Unit(benchmark::kMicrosecond);

// As the pipeline evaluates a frame: the palm's pieces smallest first.
void BM_HandContacts_SoupCan_PipelineOrder(benchmark::State& state) {
  if (SoupCan() == nullptr) {
    state.SkipWithError("shared data absent");
    return;
  }
  RunContacts(state, *SoupCan(), true);
}
BENCHMARK(BM_HandContacts_SoupCan_PipelineOrder)->Unit(benchmark::kMicrosecond);

void BM_AdjustHandPose_SoupCan(benchmark::State& state) {
  if (SoupCan() == nullptr) {
    state.SkipWithError("shared data absent");
    return;
  }
  RunAdjustment(state, *SoupCan());
}
BENCHMARK(BM_AdjustHandPose_SoupCan)->Unit(benchmark::kMillisecond);

// Building the object model: the FCL hierarchy, the point tree, and the adjustment's distance grid.
void BM_BuildCollisionObjectWithGrid_SoupCan(benchmark::State& state) {
  if (SoupCan() == nullptr) {
    state.SkipWithError("shared data absent");
    return;
  }
  const pbd::TriangleMesh& mesh = SoupCan()->object->mesh();
  for (auto _ : state) {
    const pbd::CollisionObject o = pbd::CollisionObject::Make(mesh, "bench");
    benchmark::DoNotOptimize(o.CalcApproxSignedDistance(Eigen::Vector3d::Zero()));
  }
}
BENCHMARK(BM_BuildCollisionObjectWithGrid_SoupCan)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
