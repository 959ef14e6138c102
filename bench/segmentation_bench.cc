// Motion profiles + temporal segmentation (Kang §4.3–4.4): a 500-frame recording (the Version 2
// system's limit, §6.6), growth with frames, and growth of the exact search with the candidates.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "core/demo_synthesizer.h"
#include "core/motion_profiles.h"
#include "core/segmentation.h"

namespace pbd {
namespace {

Demonstration MakeDemo(int frames) {
  PickAndPlaceParams params;
  params.rate = (frames - 1) / params.timing.end;  // frames over the 6 s pick-and-place
  return MakePickAndPlaceDemonstration(params);
}

void BM_ProfilesAndSegmentation(benchmark::State& state) {
  const Demonstration demo = MakeDemo(static_cast<int>(state.range(0)));
  const HandModel model = HandModel::Make(demo.hand);
  for (auto _ : state) {
    const MotionProfiles mp = CalcMotionProfiles(demo, model);
    const SegmentationResult r = FindSegmentation(mp);
    benchmark::DoNotOptimize(r.best.objective);
  }
  state.counters["frames"] = static_cast<double>(demo.frames.size());
}
BENCHMARK(BM_ProfilesAndSegmentation)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

// Repeating reach / rest / transport / rest bells at 5 Hz; K candidates spread over the rests and
// the bells, so the search has real work (many subsets satisfy conditions 1–4).
MotionProfiles MakeSeries(int subtasks) {
  std::vector<double> t, s, a;
  const double rate = 5;
  const double period = 4.0;  // s per subtask: 1.5 reach, 0.5 rest, 1.5 transport, 0.5 rest
  const int n = static_cast<int>(subtasks * period * rate + 1.5 * rate);
  for (int i = 0; i < n; ++i) {
    const double ti = i / rate;
    const double ph = std::fmod(ti, period);
    double speed = 0, area = 0.003;
    if (ph < 1.5 || ti > subtasks * period) {
      const double tau = std::min(ph, 1.5) / 1.5;
      speed = 0.8 * 16 * tau * tau * (1 - tau) * (1 - tau);
      area = 0.003 + 0.003 * std::sin(3.14159 * tau);
    } else if (ph >= 2.0 && ph < 3.5) {
      const double tau = (ph - 2.0) / 1.5;
      speed = 0.4 * 16 * tau * tau * (1 - tau) * (1 - tau);
    }
    t.push_back(ti);
    s.push_back(speed + 0.01 * std::abs(std::sin(7.3 * i)));
    a.push_back(area + 1e-5 * std::sin(3.1 * i));
  }
  return MakeMotionProfilesFromSeries(t, s, a);
}

std::vector<int> SpreadCandidates(int n, int k) {
  std::vector<int> c;
  for (int i = 0; i < k; ++i) c.push_back(1 + static_cast<int>((i + 0.5) * (n - 2) / k));
  return c;
}

void BM_FastSearch(benchmark::State& state) {
  const MotionProfiles mp = MakeSeries(4);
  const std::vector<int> cand = SpreadCandidates(mp.size(), static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const SegmentationResult r = FindSegmentation(mp, cand);
    benchmark::DoNotOptimize(r.best.objective);
  }
}
BENCHMARK(BM_FastSearch)->DenseRange(6, 18, 4)->Arg(24)->Arg(32)->Arg(48)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_ExhaustiveSearch(benchmark::State& state) {
  const MotionProfiles mp = MakeSeries(4);
  const std::vector<int> cand = SpreadCandidates(mp.size(), static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const SegmentationResult r = FindSegmentationExhaustive(mp, cand);
    benchmark::DoNotOptimize(r.best.objective);
  }
}
BENCHMARK(BM_ExhaustiveSearch)->DenseRange(6, 18, 4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pbd
