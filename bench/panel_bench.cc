// Review panels (docs/rendering.md "Panels", docs/performance.md "Review panels"): the profile panel
// of the bundled pick-and-place recording (721 frames, 3 series, bands, breakpoints) at 1280×720 —
// the target is < 30 ms on llvmpipe — plus the same at scale 2 and the composed review
// screen. "CPU" is the whole process (llvmpipe rasterises on its own threads).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "render/panels.h"
#include "sessions/review_panels.h"
#include "sessions/segment_report.h"

namespace pbd {
namespace {

const SegmentReport& Report() {
  static const SegmentReport r = CalcSegmentReport(
      std::filesystem::path(PBD_SOURCE_DIR) / "assets" / "recordings" / "pick_and_place_cylinder.json", {}, {});
  return r;
}

render::PanelRenderer& Panels() {
  static std::unique_ptr<render::PanelRenderer> r = render::PanelRenderer::Make();
  return *r;
}

void BM_ProfilePanel1280x720(benchmark::State& state) {
  const render::ProfilePanelData d = MakeProfilePanelData(Report().profiles, Report().result);
  Panels().RenderProfiles(d, {1280, 720, 1});  // font atlas and framebuffer outside the loop
  for (auto _ : state) benchmark::DoNotOptimize(Panels().RenderProfiles(d, {1280, 720, 1}));
}
BENCHMARK(BM_ProfilePanel1280x720)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();

// The fixed cost: the same panel with 2 frames (clear, text, readback; almost no geometry).
void BM_ProfilePanel1280x720TwoFrames(benchmark::State& state) {
  const render::ProfilePanelData d = MakeProfilePanelData(MakeMotionProfilesFromSeries({0, 1}, {0, 1}, {1, 1}), {});
  Panels().RenderProfiles(d, {1280, 720, 1});
  for (auto _ : state) benchmark::DoNotOptimize(Panels().RenderProfiles(d, {1280, 720, 1}));
}
BENCHMARK(BM_ProfilePanel1280x720TwoFrames)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();

void BM_ProfilePanel640x360Scale2(benchmark::State& state) {
  const render::ProfilePanelData d = MakeProfilePanelData(Report().profiles, Report().result);
  Panels().RenderProfiles(d, {640, 360, 2});
  for (auto _ : state) benchmark::DoNotOptimize(Panels().RenderProfiles(d, {640, 360, 2}));
}
BENCHMARK(BM_ProfilePanel640x360Scale2)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();

void BM_ReviewScreen1440x900(benchmark::State& state) {
  const SegmentReport& r = Report();
  render::Image view = render::Image::Make(640, 520, 200, 205, 215);
  const render::ReviewScreenData d =
      MakeReviewScreenData("pick_and_place_cylinder.json", r.profiles, r.result, view, MakeTextPanelData(FormatSegmentReport(r), "Printout"));
  Panels().RenderReviewScreen(d, {1440, 900, 1});
  for (auto _ : state) benchmark::DoNotOptimize(Panels().RenderReviewScreen(d, {1440, 900, 1}));
}
BENCHMARK(BM_ReviewScreen1440x900)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();

// A legend of seven entries and five tags over a 640 × 480 view (what the report does per view).
void BM_AnnotateView640x480(benchmark::State& state) {
  render::Image view = render::Image::Make(640, 480, 200, 205, 215);
  render::ViewAnnotationData d;
  d.legend.title = "Contact web \xC2\xB7 frame 10 \xC2\xB7 {(1)(2)(34)}";
  for (int k = 0; k < 7; ++k) d.legend.entries.push_back({"entry " + std::to_string(k), render::PanelSeriesColor(k), render::LegendMarker::kDot});
  d.legend.corner = render::LegendCorner::kAuto;
  d.camera.p_WE = Eigen::Vector3d(0.6, -0.7, 0.5);
  for (int k = 0; k < 5; ++k) d.labels.push_back({Eigen::Vector3d(0.02 * k, 0, 0.05), "frame " + std::to_string(10 * k), {0.1f, 0.2f, 0.5f, 1}});
  for (int k = 0; k < 8000; ++k) d.keep_clear.emplace_back(0.1 * std::sin(k), 0.1 * std::cos(k), 0.001 * (k % 100));
  Panels().AnnotateView(view, d);
  for (auto _ : state) benchmark::DoNotOptimize(Panels().AnnotateView(view, d));
}
BENCHMARK(BM_AnnotateView640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace
}  // namespace pbd
