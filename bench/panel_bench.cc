// Review panels (docs/rendering.md "Panels", docs/performance.md "Review panels"): the profile panel
// of the bundled pick-and-place recording (721 frames, 3 series, bands, breakpoints) at 1280×720 —
// the target is < 30 ms on llvmpipe — plus the same at scale 2 and the composed review
// screen. "CPU" is the whole process (llvmpipe rasterises on its own threads).
#include <benchmark/benchmark.h>

#include <filesystem>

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

}  // namespace
}  // namespace pbd
