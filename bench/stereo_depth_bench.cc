// Multibaseline stereo depth (issue 9: "depth for four 640×480 images over 64 depth planes < 1 s
// on this machine; say how it scales with depth planes and cameras"; Kang Appendix C.4): the
// Version 2 rig of tests/vision/stereo_depth_test.cc looking at a plane and a cylinder under the
// sinusoidal projector. The images are rendered once, outside the loop; the test image rendering
// itself is measured too. Results in docs/performance.md.
#include <benchmark/benchmark.h>

#include "core/primitive_shapes.h"
#include "core/ray_casting.h"
#include "vision/active_light.h"
#include "vision/stereo_depth.h"

namespace pbd {
namespace {

CameraRig MakeRig() {
  const CameraIntrinsics K{800, 800, 319.5, 239.5};
  return MakeVergedRig({0, 0, 1.0}, {1, 0, 0}, {0.0, 0.15, 0.35, 0.6}, {0.3, 2.5, 1.0}, K, 640, 480);
}

ActiveProjector MakeProjector() {
  ActiveProjector p;
  p.X_WP = MakeLookAtPose({0.3, 0.0, 1.25}, {0.3, 2.5, 1.0});
  return p;
}

const RayCastScene& Scene() {
  static const RayCastScene* scene = [] {
    auto* s = new RayCastScene();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.6, 3.2, 0.0);
    s->AddObject(MakeBox(2.0, 0.02, 2.0), X, "wall");
    X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0.2, 2.2, 0.4);
    s->AddObject(MakeCylinder(0.15, 1.2, 128), X, "cylinder");
    return s;
  }();
  return *scene;
}

const std::vector<GrayImage>& Images() {
  static const std::vector<GrayImage> images = RenderActiveStereoImages(Scene(), MakeRig(), MakeProjector());
  return images;
}

// Args: planes, cameras.
void BM_StereoDepth(benchmark::State& state) {
  const int planes = static_cast<int>(state.range(0));
  const std::size_t cameras = static_cast<std::size_t>(state.range(1));
  CameraRig rig = MakeRig();
  rig.cameras.resize(cameras);
  const std::vector<GrayImage> images(Images().begin(), Images().begin() + static_cast<std::ptrdiff_t>(cameras));
  StereoDepthParams params;
  params.planes = planes;
  StereoDepthStats stats;
  for (auto _ : state) {
    const RangeImage depth = RecoverStereoDepth(rig, images, params, &stats);
    benchmark::DoNotOptimize(depth.depth.data());
  }
  state.counters["valid_fraction"] = static_cast<double>(stats.valid) / (640.0 * 480.0);
}
BENCHMARK(BM_StereoDepth)
    ->ArgNames({"planes", "cameras"})
    ->Args({64, 4})
    ->Args({32, 4})
    ->Args({128, 4})
    ->Args({256, 4})
    ->Args({64, 3})
    ->Args({64, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RenderActiveImages(benchmark::State& state) {
  const CameraRig rig = MakeRig();
  for (auto _ : state) {
    const std::vector<GrayImage> images = RenderActiveStereoImages(Scene(), rig, MakeProjector());
    benchmark::DoNotOptimize(images.data());
  }
}
BENCHMARK(BM_RenderActiveImages)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pbd
