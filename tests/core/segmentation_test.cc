#include "core/segmentation.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/demo_synthesizer.h"
#include "core/error.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

// Seeded uniform / normal draws that do not depend on the standard library's distributions.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : engine_(seed) {}
  double Uniform(double lo, double hi) { return lo + (hi - lo) * (engine_() / 4294967296.0); }
  double Normal() {
    const double u1 = (engine_() + 1.0) / 4294967297.0;
    const double u2 = engine_() / 4294967296.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  int Index(int n) { return static_cast<int>(engine_() % static_cast<std::uint32_t>(n)); }

 private:
  std::mt19937 engine_;
};

// Test-local N-task profile generator (speed and fingertip area straight from the phase shapes):
// each subtask a reach (min-jerk bell speed, preshape opening to a peak at 75 % of the reach then
// closing onto the object, Kang §4.3.1), a grasp rest, a transport at a closed constant aperture, an
// ungrasp rest; then a depart. Ground truth: the frame nearest the middle of each rest.
struct GeneratedTask {
  MotionProfiles profiles;
  std::vector<int> truth;
};

double Bell(double tau) {  // min-jerk speed shape, peak 1 at τ = 0.5
  if (tau <= 0 || tau >= 1) return 0;
  return 16.0 * tau * tau * (1 - tau) * (1 - tau);
}
double Mj(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10 + t * (-15 + 6 * t));
}

struct GenParams {
  int subtasks = 1;
  double rate = 5;
  double speed_noise = 0.01;  // m/s
  double area_noise = 5e-5;   // m²
  std::uint32_t seed = 1;
  double pause_at = -1;       // fraction of the first reach with a momentary pause (−1: none)
  double pause_depth = 0.5;   // fraction of the speed removed at the pause
  double narrow_at = -1;      // fraction of the first reach at which the aperture narrows (§4.4.4)
};

GeneratedTask Generate(const GenParams& g) {
  Rng rng(g.seed);
  struct Piece {
    int kind;  // 0 reach, 1 rest, 2 transport, 3 depart
    double t0, t1, peak, a0, a1, a_open;
  };
  std::vector<Piece> pieces;
  std::vector<double> rest_mid;
  double t = 0, a_prev = 0.0035;
  for (int i = 0; i < g.subtasks; ++i) {
    const double reach = rng.Uniform(1.2, 2.0), rest = rng.Uniform(0.4, 0.6);
    const double move = rng.Uniform(1.0, 2.2), release = rng.Uniform(0.4, 0.6);
    const double a_grasp = rng.Uniform(0.0025, 0.0032), a_open = rng.Uniform(0.0055, 0.007);
    pieces.push_back({0, t, t + reach, rng.Uniform(0.6, 0.9), a_prev, a_grasp, a_open});
    t += reach;
    pieces.push_back({1, t, t + rest, 0, a_grasp, a_grasp, 0});
    rest_mid.push_back(t + rest / 2);
    t += rest;
    pieces.push_back({2, t, t + move, rng.Uniform(0.3, 0.5), a_grasp, a_grasp, 0});
    t += move;
    a_prev = rng.Uniform(0.0034, 0.0038);
    pieces.push_back({1, t, t + release, 0, a_grasp, a_prev, 0});
    rest_mid.push_back(t + release / 2);
    t += release;
  }
  pieces.push_back({3, t, t + 1.4, rng.Uniform(0.5, 0.7), a_prev, 0.0036, 0.0048});
  const double end = t + 1.4;
  std::vector<double> ts, speed, area;
  const int n = static_cast<int>(std::floor(end * g.rate)) + 1;
  size_t k = 0;
  for (int i = 0; i < n; ++i) {
    const double ti = i / g.rate;
    while (k + 1 < pieces.size() && ti > pieces[k].t1) ++k;
    const Piece& p = pieces[k];
    const double tau = (ti - p.t0) / (p.t1 - p.t0);
    double s = 0, a = p.a0;
    if (p.kind == 0 || p.kind == 3) {
      s = p.peak * Bell(tau);
      a = tau < 0.75 ? p.a0 + (p.a_open - p.a0) * Mj(tau / 0.75)
                     : p.a_open + (p.a1 - p.a_open) * Mj((tau - 0.75) / 0.25);
      if (k == 0 && g.pause_at > 0) s *= 1 - g.pause_depth * std::exp(-0.5 * std::pow((tau - g.pause_at) / 0.1, 2));
      if (k == 0 && g.narrow_at > 0) a -= 0.6 * (a - p.a1) * std::exp(-0.5 * std::pow((tau - g.narrow_at) / 0.06, 2));
    } else if (p.kind == 1) {
      a = p.a0 + (p.a1 - p.a0) * Mj(tau);
    } else {
      s = p.peak * Bell(tau);
    }
    ts.push_back(ti);
    speed.push_back(std::abs(s + g.speed_noise * rng.Normal()));
    area.push_back(a + g.area_noise * rng.Normal());
  }
  GeneratedTask out;
  out.profiles = MakeMotionProfilesFromSeries(ts, speed, area);
  for (double m : rest_mid) out.truth.push_back(static_cast<int>(std::lround(m * g.rate)));
  return out;
}

void ExpectWithinOneFrame(const Segmentation& seg, const std::vector<int>& truth) {
  ASSERT_EQ(testing::BreakpointFrames(seg).size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LE(std::abs(seg.breakpoints[i].frame - truth[i]), 1)
        << "breakpoint " << i << ": got frame " << seg.breakpoints[i].frame << ", truth " << truth[i];
  }
}

TEST(SegmentationTest, TableFormOfTable1) {
  // Kang Table 1 (task sequence 1, a 3-task of 45 frames): breakpoints 9, 14, 19, 26, 31, 38.
  const std::vector<double> t = [] {
    std::vector<double> v;
    for (int i = 0; i < 45; ++i) v.push_back(i / 4.5);
    return v;
  }();
  const MotionProfiles mp = MakeMotionProfilesFromSeries(t, std::vector<double>(45, 1.0),
                                                         std::vector<double>(45, 1.0));
  const Segmentation seg = MakeSegmentation(mp, {9, 14, 19, 26, 31, 38}, 0.5);
  ASSERT_EQ(seg.num_subtasks, 3);
  const int expect[3][6] = {{0, 8, 9, 10, 13, 14}, {15, 18, 19, 20, 25, 26}, {27, 30, 31, 32, 37, 38}};
  for (int i = 0; i < 3; ++i) {
    const SubtaskFrames& r = seg.subtasks[static_cast<size_t>(i)];
    EXPECT_EQ(r.pregrasp.first, expect[i][0]);
    EXPECT_EQ(r.pregrasp.last, expect[i][1]);
    EXPECT_EQ(r.grasp, expect[i][2]);
    EXPECT_EQ(r.manipulation.first, expect[i][3]);
    EXPECT_EQ(r.manipulation.last, expect[i][4]);
    EXPECT_EQ(r.ungrasp, expect[i][5]);
  }
  EXPECT_EQ(seg.depart.first, 39);
  EXPECT_EQ(seg.depart.last, 44);
  EXPECT_EQ(seg.frame_phase[9], Phase::kGrasp);
  EXPECT_EQ(seg.frame_phase[12], Phase::kManipulation);
  EXPECT_EQ(seg.frame_phase[14], Phase::kUngrasp);
  EXPECT_EQ(seg.frame_phase[40], Phase::kDepart);
  EXPECT_EQ(seg.breakpoints[3].kind, Phase::kUngrasp);
  EXPECT_EQ(seg.breakpoints[3].subtask, 2);
  // Fig. 10: P1 -g1-> M1 -u1-> P2 -g2-> M2 -u2-> P3 -g3-> M3 -u3-> D.
  ASSERT_EQ(seg.diagram.states.size(), 7u);
  ASSERT_EQ(seg.diagram.transitions.size(), 6u);
  EXPECT_EQ(seg.diagram.states[6].phase, Phase::kDepart);
  EXPECT_EQ(seg.diagram.states[6].subtask, 4);
  for (int i = 0; i < 6; ++i) {
    const StateTransition& tr = seg.diagram.transitions[static_cast<size_t>(i)];
    EXPECT_EQ(tr.from, i);
    EXPECT_EQ(tr.to, i + 1);
    EXPECT_EQ(tr.kind, i % 2 == 0 ? Phase::kGrasp : Phase::kUngrasp);
    EXPECT_EQ(tr.frame, seg.breakpoints[static_cast<size_t>(i)].frame);
  }
  EXPECT_THROW(MakeSegmentation(mp, {9, 14, 19}, 0), InputError);
  EXPECT_THROW(MakeSegmentation(mp, {14, 9}, 0), InputError);
  EXPECT_THROW(MakeSegmentation(mp, {0, 9}, 0), InputError);
}

TEST(SegmentationTest, ObjectiveRejectsViolatedConditions) {
  const GeneratedTask g = Generate({});
  EXPECT_TRUE(std::isfinite(CalcSegmentationObjective(g.profiles, g.truth)));
  EXPECT_TRUE(std::isnan(CalcSegmentationObjective(g.profiles, {g.truth[0]})));  // odd: condition 1
  // Breakpoints inside the first reach: a "manipulation" at the reach's peak breaks condition 2.
  const int peak = g.truth[0] / 2;
  EXPECT_TRUE(std::isnan(CalcSegmentationObjective(g.profiles, {peak - 1, peak + 1})));
}

TEST(SegmentationTest, FastEqualsExhaustiveOnGeneratedCases) {
  int non_empty = 0, compared_runner_up = 0;
  for (std::uint32_t seed = 1; seed <= 48; ++seed) {
    Rng rng(1000 + seed);
    GenParams gp;
    gp.subtasks = 1 + static_cast<int>(seed % 4);
    gp.rate = seed % 3 == 0 ? 4.5 : (seed % 3 == 1 ? 5.0 : 8.0);
    gp.seed = seed;
    gp.speed_noise = seed % 5 == 0 ? 0.08 : 0.02;  // some heavily noisy cases
    GeneratedTask g = Generate(gp);
    if (seed % 7 == 0) {  // also pure noise profiles: the conditions then reject most subsets
      for (size_t i = 0; i < g.profiles.t.size(); ++i) {
        g.profiles.speed[i] = rng.Uniform(0, 1);
        g.profiles.area[i] = rng.Uniform(0.5, 1);
      }
      g.profiles = MakeMotionProfilesFromSeries(g.profiles.t, g.profiles.speed, g.profiles.area);
    }
    const int n = g.profiles.size();
    const int K = std::min(n - 2, 2 + static_cast<int>(seed % 17));  // 2 .. 18 candidates
    std::vector<int> cand = g.truth;
    while (static_cast<int>(cand.size()) < K) {
      const int f = 1 + rng.Index(n - 2);
      if (std::find(cand.begin(), cand.end(), f) == cand.end()) cand.push_back(f);
    }
    cand.resize(static_cast<size_t>(K));
    std::sort(cand.begin(), cand.end());
    const SegmentationResult fast = FindSegmentation(g.profiles, cand);
    const SegmentationResult ref = FindSegmentationExhaustive(g.profiles, cand);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", K " + std::to_string(K));
    ASSERT_EQ(fast.best.empty(), ref.best.empty());
    if (ref.best.empty()) continue;
    ++non_empty;
    EXPECT_NEAR(fast.best.objective, ref.best.objective, 1e-12 * ref.best.objective);
    const bool distinct = !ref.runner_up ||
                          ref.runner_up->objective - ref.best.objective > 1e-9 * ref.best.objective;
    if (!distinct) continue;
    EXPECT_EQ(testing::BreakpointFrames(fast.best), testing::BreakpointFrames(ref.best));
    ASSERT_EQ(fast.runner_up.has_value(), ref.runner_up.has_value());
    if (ref.runner_up) {
      ++compared_runner_up;
      EXPECT_NEAR(fast.runner_up->objective, ref.runner_up->objective, 1e-12 * ref.runner_up->objective);
    }
    for (size_t j = 0; j < ref.best.breakpoints.size(); ++j) {
      const Breakpoint& a = fast.best.breakpoints[j];
      const Breakpoint& b = ref.best.breakpoints[j];
      if (std::isinf(b.delta_objective)) {
        EXPECT_TRUE(std::isinf(a.delta_objective));
      } else {
        EXPECT_NEAR(a.delta_objective, b.delta_objective, 1e-12 * ref.best.objective + 1e-15);
      }
      EXPECT_EQ(a.low_confidence, b.low_confidence);
    }
  }
  EXPECT_GE(non_empty, 30);
  EXPECT_GE(compared_runner_up, 25);
}

TEST(SegmentationTest, GeneratedNTasksAtThesisRate) {
  // 1-, 2- and 3-tasks at 4.5 Hz (Version 2 rates, Kang §4.4.3), 20 seeds each: the segmentation has
  // the right N with every breakpoint within ±1 frame of the rest centres in at least 95 % of them
  // (measured: 59 of 60; was 57 before δ = 0.5 s and the area margin).
  int good = 0, total = 0;
  for (int subtasks = 1; subtasks <= 3; ++subtasks) {
    for (std::uint32_t seed = 1; seed <= 20; ++seed) {
      GenParams gp;
      gp.subtasks = subtasks;
      gp.rate = 4.5;
      gp.seed = 1000 * static_cast<std::uint32_t>(subtasks) + seed;
      const GeneratedTask g = Generate(gp);
      const SegmentationResult r = FindSegmentation(g.profiles);
      bool ok = r.best.num_subtasks == subtasks;
      for (size_t i = 0; ok && i < g.truth.size(); ++i) ok = std::abs(r.best.breakpoints[i].frame - g.truth[i]) <= 1;
      good += ok ? 1 : 0;
      ++total;
    }
  }
  EXPECT_GE(good, 57) << good << " of " << total;
}

TEST(SegmentationTest, SynthesizedPickAndPlaceAtThesisRates) {
  for (double rate : {4.5, 5.0}) {
    PickAndPlaceParams params;
    params.rate = rate;
    const Demonstration demo = MakePickAndPlaceDemonstration(params);
    const HandModel model = HandModel::Make(demo.hand);
    const MotionProfiles mp = CalcMotionProfiles(demo, model);
    const SegmentationResult r = FindSegmentation(mp);
    SCOPED_TRACE("rate " + std::to_string(rate));
    ASSERT_EQ(r.best.num_subtasks, 1) << (r.warnings.empty() ? "" : r.warnings[0]);
    // Ground truth: the middle of the grasp rest (1.8–2.3 s) and of the ungrasp rest (4.2–4.7 s).
    const PickAndPlaceTiming& tm = params.timing;
    ExpectWithinOneFrame(r.best, {static_cast<int>(std::lround(0.5 * (tm.reach_end + tm.grasp_end) * rate)),
                                  static_cast<int>(std::lround(0.5 * (tm.transport_end + tm.release_end) * rate))});
    EXPECT_EQ(r.best.subtasks[0].pregrasp.first, 0);
    EXPECT_EQ(r.best.depart.last, mp.size() - 1);
  }
}

TEST(SegmentationTest, MidReachPauseIsNotABreakpoint) {
  int paused = 0;
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    GenParams gp;
    gp.rate = 5;
    gp.seed = seed;
    gp.pause_at = 0.4;     // the speed drops by 60 % at 40 % of the reach, the aperture keeps opening
    gp.pause_depth = 0.6;
    const GeneratedTask g = Generate(gp);
    const SegmentationResult r = FindSegmentation(g.profiles);
    SCOPED_TRACE("seed " + std::to_string(seed));
    // The pause is real: the speed has a local minimum inside the reach.
    const std::vector<double>& s = g.profiles.speed;
    for (int i = 2; i + 2 < g.truth[0]; ++i) {
      if (s[static_cast<size_t>(i)] < s[static_cast<size_t>(i - 1)] && s[static_cast<size_t>(i)] < s[static_cast<size_t>(i + 1)]) {
        ++paused;
        break;
      }
    }
    ASSERT_EQ(r.best.num_subtasks, 1);
    EXPECT_LE(std::abs(r.best.breakpoints[0].frame - g.truth[0]), 1);
  }
  EXPECT_GE(paused, 3);
}

TEST(SegmentationTest, ConfidencePointsAtTheAmbiguousBreakpoint) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    GenParams gp;
    gp.rate = 4.5;
    gp.seed = seed;
    const GeneratedTask g = Generate(gp);
    // Two candidates one frame apart in the ungrasp rest, one in the grasp rest.
    const std::vector<int> cand = {g.truth[0], g.truth[1], g.truth[1] + 1};
    const SegmentationResult r = FindSegmentation(g.profiles, cand);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ASSERT_EQ(r.best.num_subtasks, 1);
    // Without the grasp candidate no valid 1-task remains (the two others leave an empty manipulation).
    const Breakpoint& grasp = r.best.breakpoints[0];
    EXPECT_EQ(grasp.frame, g.truth[0]);
    EXPECT_TRUE(std::isinf(grasp.delta_objective));
    EXPECT_EQ(grasp.alternative_frame, -1);
    EXPECT_FALSE(grasp.low_confidence);
    // The ungrasp could be either frame: its alternative is the other one, at a small margin, and
    // the runner-up segmentation is exactly that alternative.
    const Breakpoint& ungrasp = r.best.breakpoints[1];
    const int other = ungrasp.frame == g.truth[1] ? g.truth[1] + 1 : g.truth[1];
    EXPECT_EQ(ungrasp.alternative_frame, other);
    EXPECT_GT(ungrasp.delta_objective, 0);
    EXPECT_LT(ungrasp.relative_margin, 0.2);
    ASSERT_TRUE(r.runner_up.has_value());
    EXPECT_EQ(testing::BreakpointFrames(*r.runner_up), (std::vector<int>{g.truth[0], other}));
    EXPECT_NEAR(r.runner_up->objective - r.best.objective, ungrasp.delta_objective, 1e-15);
  }
}

TEST(SegmentationTest, PhaseBoundsAreConditionsOfBothSearches) {
  GenParams gp;
  gp.rate = 5;
  gp.seed = 3;
  const GeneratedTask g = Generate(gp);
  // Four extra candidates early in the first reach (frames 1..4; the grasp is at frame 9).
  ASSERT_EQ(g.truth[0], 9);
  std::vector<int> cand = g.truth;
  for (int k = 1; k <= 4; ++k) cand.push_back(k);
  std::sort(cand.begin(), cand.end());
  SegmentationParams unbounded;
  unbounded.max_pregrasp_candidates = -1;
  const SegmentationResult free_fast = FindSegmentation(g.profiles, cand, unbounded);
  ASSERT_EQ(free_fast.best.num_subtasks, 1);
  EXPECT_EQ(testing::BreakpointFrames(free_fast.best), g.truth);
  // With at most 3 candidates inside a pregrasp phase, the true first reach (4 inside) is invalid
  // for both searches alike.
  SegmentationParams bounded;
  bounded.max_pregrasp_candidates = 3;
  const SegmentationResult fast = FindSegmentation(g.profiles, cand, bounded);
  const SegmentationResult ref = FindSegmentationExhaustive(g.profiles, cand, bounded);
  EXPECT_EQ(testing::BreakpointFrames(fast.best), testing::BreakpointFrames(ref.best));
  EXPECT_NE(testing::BreakpointFrames(fast.best), g.truth);
  // A span bound below the first reach's length (truth[0] / 5 s) leaves no valid segmentation.
  SegmentationParams short_reach;
  short_reach.max_pregrasp_s = 0.5 * g.truth[0] / gp.rate;
  const SegmentationResult none = FindSegmentation(g.profiles, g.truth, short_reach);
  EXPECT_TRUE(none.best.empty());
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_EQ(none.warnings[0], "segmentation: no combination of the 2 candidate breakpoints satisfies conditions 1-4 of Kang 4.4.2");
  EXPECT_TRUE(std::isnan(CalcSegmentationObjective(g.profiles, g.truth, short_reach)));
  EXPECT_TRUE(std::isfinite(CalcSegmentationObjective(g.profiles, g.truth)));
}

TEST(SegmentationTest, DegenerateInputsGiveEmptySegmentationWithWarning) {
  std::vector<double> t;
  for (int i = 0; i < 40; ++i) t.push_back(i * 0.2);
  {  // too few frames
    const std::vector<double> t5(t.begin(), t.begin() + 5);
    const SegmentationResult r =
        FindSegmentation(MakeMotionProfilesFromSeries(t5, {0, 1, 0, 1, 0}, {1, 1, 1, 1, 1}));
    EXPECT_TRUE(r.best.empty());
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0],
              "segmentation: the recording has 5 frames; a 1-task needs at least 11 (pregrasp, grasp, "
              "manipulation, ungrasp, depart)");
  }
  {  // constant profiles
    const SegmentationResult r = FindSegmentation(
        MakeMotionProfilesFromSeries(t, std::vector<double>(40, 0.3), std::vector<double>(40, 0.004)));
    EXPECT_TRUE(r.best.empty());
    EXPECT_TRUE(std::isnan(r.best.objective));
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0], "segmentation: 0 candidate breakpoint(s) in H0; a 1-task needs 2 (no pauses "
                             "in the speed and volume sweep rate profiles)");
    EXPECT_TRUE(FindSegmentationExhaustive(
                    MakeMotionProfilesFromSeries(t, std::vector<double>(40, 0.3), std::vector<double>(40, 0.004)))
                    .best.empty());
  }
  {  // all-NaN speed
    const SegmentationResult r = FindSegmentation(
        MakeMotionProfilesFromSeries(t, std::vector<double>(40, std::nan("")), std::vector<double>(40, 0.004)));
    EXPECT_TRUE(r.best.empty());
    ASSERT_EQ(r.warnings.size(), 1u);
    EXPECT_EQ(r.warnings[0], "segmentation: the hand speed is not finite at any frame");
  }
  {  // NaN inside an otherwise good recording: no phase may contain the NaN frame
    GeneratedTask g = Generate({});
    g.profiles.volume_sweep_rate[3] = std::nan("");
    const SegmentationResult r = FindSegmentation(g.profiles, g.truth);
    EXPECT_TRUE(r.best.empty());
    EXPECT_EQ(r.warnings.size(), 1u);
  }
  {  // mismatched sizes, bad candidates, too many for the exhaustive search
    MotionProfiles mp = MakeMotionProfilesFromSeries(t, std::vector<double>(40, 0.3), std::vector<double>(40, 0.004));
    mp.area.pop_back();
    EXPECT_THROW(FindSegmentation(mp), InputError);
    const MotionProfiles ok =
        MakeMotionProfilesFromSeries(t, std::vector<double>(40, 0.3), std::vector<double>(40, 0.004));
    try {
      FindSegmentation(ok, std::vector<int>{5, 3});
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_STREQ(e.what(), "segmentation: candidate 1: frame 3: expected more than the previous 5");
    }
    std::vector<int> many;
    for (int i = 1; i <= 23; ++i) many.push_back(i);
    EXPECT_THROW(FindSegmentationExhaustive(ok, many), InputError);
  }
}

}  // namespace
}  // namespace pbd
