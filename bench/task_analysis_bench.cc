// Task analysis speed (issue 6): simulated 640×480 range image (< 20 ms), localisation of an object in
// a 640×480 range image (< 50 ms), spectrogram of a 500-frame area profile (< 1 ms). Results in
// docs/performance.md "Task analysis".
#include <cmath>

#include <benchmark/benchmark.h>

#include "core/localization.h"
#include "core/primitive_shapes.h"
#include "core/range_simulation.h"
#include "core/repetitive_motion.h"

namespace pbd {
namespace {

Eigen::Isometry3d Pose(double angle_z, double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle_z, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

struct Workspace {
  RayCastScene scene;
  RangeCamera camera;
  TriangleMesh box = MakeBox(0.08, 0.05, 0.04);
  TriangleMesh cylinder = MakeCylinder(0.033, 0.075);
  Eigen::Isometry3d X_WB = Pose(0.4, 0.42, -0.05, 0);
  Workspace() {
    scene.AddObject(MakeBox(1.5, 1.5, 0.02), Pose(0, 0.4, 0, -0.02), "table");
    scene.AddObject(box, X_WB, "box");
    scene.AddObject(cylinder, Pose(0, 0.5, 0.12, 0), "cylinder");
    scene.AddObject(MakeReceptacle(), Pose(0, 0.35, 0.1, 0), "receptacle");
    camera.width = 640;
    camera.height = 480;
    camera.intrinsics = {700, 700, 319.5, 239.5};
    camera.X_WC = MakeLookAtPose(Eigen::Vector3d(-0.2, 0.0, 0.75), Eigen::Vector3d(0.45, 0.0, 0.0));
  }
};

void BM_SimulateRangeImage640x480(benchmark::State& state) {
  Workspace w;
  const RangeSensorModel model =
      state.range(0) == 0 ? MakeIdealRangeModel() : (state.range(0) == 1 ? MakeMultibaselineStereoModel(1) : MakeLightStripeModel(1));
  int valid = 0;
  for (auto _ : state) {
    const RangeImage img = SimulateRangeImage(w.scene, w.camera, model);
    valid = CountValidPixels(img);
    benchmark::DoNotOptimize(img.depth.data());
  }
  state.counters["valid_pixels"] = valid;
  state.SetLabel(state.range(0) == 0 ? "ideal" : (state.range(0) == 1 ? "multibaseline stereo (shadows, noise)" : "light stripe (shadows, noise)"));
}
BENCHMARK(BM_SimulateRangeImage640x480)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_LocalizeBox640x480(benchmark::State& state) {
  Workspace w;
  const RangeImage img = SimulateRangeImage(w.scene, w.camera, MakeMultibaselineStereoModel(2));
  LocalizationParams p;
  const bool full = state.range(0) == 1;
  p.orthogonal_starts = full;
  p.check_flip = full;
  const Eigen::Isometry3d init = Pose(0.2, 0.435, -0.035, 0);
  double err = 0;
  for (auto _ : state) {
    const LocalizationResult r = LocalizeObjectInRangeImage(w.box, img, init, p);
    err = (r.X_WO.translation() - w.X_WB.translation()).norm();
    benchmark::DoNotOptimize(r.score);
  }
  state.counters["error_mm"] = 1e3 * err;
  state.SetLabel(full ? "3 orthogonal starts + 180 deg pass" : "one start (tracking refinement)");
}
BENCHMARK(BM_LocalizeBox640x480)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_Spectrogram500Frames(benchmark::State& state) {
  std::vector<double> area;
  for (int i = 0; i < 500; ++i) area.push_back(0.004 + 0.0003 * std::sin(0.9 * i) + 0.0001 * std::cos(0.13 * i));
  for (auto _ : state) {
    const Spectrogram s = CalcSpectrogram(area, 19);
    benchmark::DoNotOptimize(s.magnitude.data());
  }
}
BENCHMARK(BM_Spectrogram500Frames)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pbd
