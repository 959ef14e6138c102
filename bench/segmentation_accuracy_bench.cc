// Accuracy study of the temporal segmentation (Kang §4.4.2) on synthesised demonstrations with
// ground truth (core/task_synthesizer.h), issue 3's acceptance: per sampling rate, breakpoint recall
// and precision within ±1 frame (and within ±0.222 s, one frame of the Version 2 system, the same
// tolerance in time at every rate), mean absolute error in frames and seconds, over N = 1..8, three
// noise levels and all manipulation kinds; and the speed and growth of profiles + segmentation at
// 120 Hz. Results as counters and as a Markdown table on stdout (docs/performance.md).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/motion_profiles.h"
#include "core/segmentation.h"
#include "core/task_synthesizer.h"

namespace pbd {
namespace {

struct Tally {
  int demos = 0, demos_correct = 0, demos_right_n = 0;
  int truth = 0, found_frame = 0, found_time = 0;      // true breakpoints matched within tolerance
  int detected = 0, correct_frame = 0, correct_time = 0;  // detected breakpoints near a true one
  double err_frames = 0, err_s = 0;
  int err_count = 0;
  int correct_flagged = 0, wrong = 0, wrong_flagged = 0;  // low_confidence of the found breakpoints
  void Add(const Tally& o) {
    correct_flagged += o.correct_flagged;
    wrong += o.wrong;
    wrong_flagged += o.wrong_flagged;
    demos += o.demos;
    demos_correct += o.demos_correct;
    demos_right_n += o.demos_right_n;
    truth += o.truth;
    found_frame += o.found_frame;
    found_time += o.found_time;
    detected += o.detected;
    correct_frame += o.correct_frame;
    correct_time += o.correct_time;
    err_frames += o.err_frames;
    err_s += o.err_s;
    err_count += o.err_count;
  }
};

constexpr double kTimeTolerance = 1 / 4.5 + 1e-9;  // s, one frame at 4.5 Hz

// Nearest breakpoint of the same kind (grasp ↔ grasp, ungrasp ↔ ungrasp): index into `frames`, −1 none.
int Nearest(const std::vector<int>& frames, size_t parity, int target) {
  int best = -1;
  for (size_t j = parity; j < frames.size(); j += 2) {
    if (best < 0 || std::abs(frames[j] - target) < std::abs(frames[static_cast<size_t>(best)] - target)) {
      best = static_cast<int>(j);
    }
  }
  return best;
}

Tally Score(const MotionProfiles& mp, const std::vector<int>& truth, const Segmentation& seg) {
  Tally t;
  t.demos = 1;
  std::vector<int> got;
  for (const Breakpoint& b : seg.breakpoints) got.push_back(b.frame);
  auto dt = [&](int a, int b) { return std::abs(mp.t[static_cast<size_t>(a)] - mp.t[static_cast<size_t>(b)]); };
  bool all = got.size() == truth.size();
  t.demos_right_n = all ? 1 : 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    ++t.truth;
    const int j = Nearest(got, i % 2, truth[i]);
    if (j < 0) {
      all = false;
      continue;
    }
    const int g = got[static_cast<size_t>(j)];
    t.found_frame += std::abs(g - truth[i]) <= 1 ? 1 : 0;
    t.found_time += dt(g, truth[i]) <= kTimeTolerance ? 1 : 0;
    t.err_frames += std::abs(g - truth[i]);
    t.err_s += dt(g, truth[i]);
    ++t.err_count;
    if (all && std::abs(got[i] - truth[i]) > 1) all = false;
  }
  for (size_t j = 0; j < got.size(); ++j) {
    ++t.detected;
    const int i = Nearest(truth, j % 2, got[j]);
    if (i < 0) {
      ++t.wrong;
      t.wrong_flagged += seg.breakpoints[j].low_confidence ? 1 : 0;
      continue;
    }
    t.correct_frame += std::abs(truth[static_cast<size_t>(i)] - got[j]) <= 1 ? 1 : 0;
    const bool right = dt(truth[static_cast<size_t>(i)], got[j]) <= kTimeTolerance;
    const bool flagged = seg.breakpoints[j].low_confidence;
    t.correct_flagged += right && flagged ? 1 : 0;
    t.wrong += right ? 0 : 1;
    t.wrong_flagged += !right && flagged ? 1 : 0;
    t.correct_time += dt(truth[static_cast<size_t>(i)], got[j]) <= kTimeTolerance ? 1 : 0;
  }
  t.demos_correct = all ? 1 : 0;
  return t;
}

const double kNoiseLevels[] = {0.5, 1.0, 2.0};

// One demonstration of the study: N subtasks of all kinds, a mid-reach pause in a quarter of the
// reaches; noise level 2 also drops 5 % of the samples and drifts the tracker by 2 mm/s. At 1.5 Hz
// the demonstration is 3× slower (the Version 1 operators' tempo: Table 1 has ~9 frames per reach).
Tally RunOne(double rate, double noise, int subtasks, std::uint32_t seed) {
  RandomTaskOptions o;
  o.subtasks = subtasks;
  o.kinds = {ManipulationKind::kPickAndPlace, ManipulationKind::kInsert, ManipulationKind::kScrew};
  o.rate = rate;
  o.noise_scale = noise;
  o.pause_probability = 0.25;
  o.drop_probability = noise > 1.5 ? 0.05 : 0;
  o.drift_rate = noise > 1.5 ? 0.002 : 0;
  o.duration_scale = rate < 2 ? 3 : 1;
  o.track_objects = false;
  o.seed = seed;
  const SynthesizedTask task = MakeTaskDemonstration(MakeRandomTaskParams(o));
  const HandModel model = HandModel::Make(task.demo.hand);
  const MotionProfiles mp = CalcMotionProfiles(task.demo, model);
  const SegmentationResult r = FindSegmentation(mp);
  return Score(mp, task.truth.Breakpoints(), r.best);
}

double Ratio(int a, int b) { return b > 0 ? static_cast<double>(a) / b : std::numeric_limits<double>::quiet_NaN(); }

void PrintRow(const char* label, double rate, const Tally& t) {
  std::printf("| %s | %g Hz | %d | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.2f | %.3f | %.1f %% | %.1f %% | %d / %d |\n",
              label, rate,
              t.demos, 100 * Ratio(t.found_frame, t.truth), 100 * Ratio(t.correct_frame, t.detected),
              100 * Ratio(t.found_time, t.truth), 100 * Ratio(t.correct_time, t.detected),
              t.err_count > 0 ? t.err_frames / t.err_count : 0.0, t.err_count > 0 ? t.err_s / t.err_count : 0.0,
              100 * Ratio(t.demos_correct, t.demos), 100 * Ratio(t.correct_flagged, t.correct_time),
              t.wrong_flagged, t.wrong);
  std::fflush(stdout);
}

// 8 N × 3 noise levels × 3 seeds = 72 demonstrations per rate (360 over the five rates).
void BM_SegmentationAccuracy(benchmark::State& state) {
  const double rate = static_cast<double>(state.range(0)) / 10.0;
  Tally all, by_noise[3];
  for (auto _ : state) {
    for (int subtasks = 1; subtasks <= 8; ++subtasks) {
      for (int level = 0; level < 3; ++level) {
        for (std::uint32_t seed = 1; seed <= 3; ++seed) {
          const Tally t = RunOne(rate, kNoiseLevels[level], subtasks, 100 * static_cast<std::uint32_t>(subtasks) + seed);
          by_noise[level].Add(t);
          all.Add(t);
        }
      }
    }
  }
  state.counters["demos"] = all.demos;
  state.counters["recall_1frame"] = Ratio(all.found_frame, all.truth);
  state.counters["precision_1frame"] = Ratio(all.correct_frame, all.detected);
  state.counters["recall_default_noise"] = Ratio(by_noise[1].found_frame, by_noise[1].truth);
  state.counters["recall_0.22s"] = Ratio(all.found_time, all.truth);
  state.counters["mae_frames"] = all.err_count > 0 ? all.err_frames / all.err_count : 0.0;
  state.counters["demos_correct"] = Ratio(all.demos_correct, all.demos);
  std::printf("\n| noise | rate | demos | recall ±1 frame | precision ±1 frame | recall ±0.22 s | precision ±0.22 s "
              "| MAE (frames) | MAE (s) | demos all within ±1 | right (±0.22 s) flagged | wrong flagged / wrong |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const char* labels[] = {"0.5×", "1× (default)", "2× + drops + drift"};
  for (int level = 0; level < 3; ++level) PrintRow(labels[level], rate, by_noise[level]);
  PrintRow("all", rate, all);
}
BENCHMARK(BM_SegmentationAccuracy)->Arg(15)->Arg(45)->Arg(50)->Arg(300)->Arg(1200)->Iterations(1)->Unit(benchmark::kSecond);

// Speed and growth: profiles + FindSegmentation of an N-task (default noise, all kinds) at 4.5 Hz
// (N = 23 is ~500 frames, the Version 2 system's limit, §6.6) and at 120 Hz.
void ProfileAndSegment(benchmark::State& state, double rate) {
  RandomTaskOptions o;
  o.subtasks = static_cast<int>(state.range(0));
  o.kinds = {ManipulationKind::kPickAndPlace, ManipulationKind::kInsert, ManipulationKind::kScrew};
  o.rate = rate;
  o.track_objects = false;
  const SynthesizedTask task = MakeTaskDemonstration(MakeRandomTaskParams(o));
  const HandModel model = HandModel::Make(task.demo.hand);
  size_t candidates = 0;
  for (auto _ : state) {
    const MotionProfiles mp = CalcMotionProfiles(task.demo, model);
    const SegmentationResult r = FindSegmentation(mp);
    candidates = r.candidates.size();
    benchmark::DoNotOptimize(r.best.objective);
  }
  state.counters["frames"] = static_cast<double>(task.demo.frames.size());
  state.counters["candidates"] = static_cast<double>(candidates);
}
void BM_ProfileAndSegment4_5Hz(benchmark::State& state) { ProfileAndSegment(state, 4.5); }
void BM_ProfileAndSegment120Hz(benchmark::State& state) { ProfileAndSegment(state, 120); }
BENCHMARK(BM_ProfileAndSegment4_5Hz)->Arg(1)->Arg(5)->Arg(10)->Arg(20)->Arg(23)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ProfileAndSegment120Hz)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

// The 20,000-frame, 40-subtask recording (120 Hz, about 3 minutes): profiles + the full
// FindSegmentation (runner-up and per-breakpoint confidence included), and profiles alone.
void BM_ProfileAndSegment40Task120Hz(benchmark::State& state) {
  RandomTaskOptions o;
  o.subtasks = 40;
  o.kinds = {ManipulationKind::kPickAndPlace, ManipulationKind::kInsert, ManipulationKind::kScrew};
  o.rate = 120;
  o.track_objects = false;
  const SynthesizedTask task = MakeTaskDemonstration(MakeRandomTaskParams(o));
  const HandModel model = HandModel::Make(task.demo.hand);
  const bool segment = state.range(0) != 0;
  size_t candidates = 0;
  int found = 0;
  for (auto _ : state) {
    const MotionProfiles mp = CalcMotionProfiles(task.demo, model);
    if (segment) {
      const SegmentationResult r = FindSegmentation(mp);
      candidates = r.candidates.size();
      found = r.best.num_subtasks;
    }
    benchmark::DoNotOptimize(mp.speed.data());
  }
  state.counters["frames"] = static_cast<double>(task.demo.frames.size());
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["subtasks_found"] = found;
}
BENCHMARK(BM_ProfileAndSegment40Task120Hz)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pbd
