#include "core/repetitive_motion.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/task_synthesizer.h"
#include "core/units.h"

namespace pbd {
namespace {

TEST(RepetitiveMotionTest, SpectrogramOfSinusoidPeaksAtItsBin) {
  // 4 cycles per 19 frames: bin 4 of the 19-point transform.
  std::vector<double> x;
  for (int i = 0; i < 60; ++i) x.push_back(1.0 + 0.2 * std::sin(2 * kPi * 4.0 * i / 19.0));
  const Spectrogram s = CalcSpectrogram(x, 19);
  ASSERT_EQ(s.bins(), 10);
  ASSERT_EQ(s.magnitude.size(), 60u);
  const std::vector<double>& row = s.magnitude[30];
  int best = 0;
  for (int k = 0; k < s.bins(); ++k) {
    if (row[static_cast<size_t>(k)] > row[static_cast<size_t>(best)]) best = k;
  }
  EXPECT_EQ(best, 4);
  EXPECT_LT(row[0], 0.05 * row[4]);  // mean removed before the taper
  // Hann-tapered amplitude: |X_k| = A Σw / 2 for a bin-centred sinusoid (Σw = (W + 1) / 2 = 10).
  EXPECT_NEAR(row[4], 0.2 * 10 / 2, 0.02);
}

TEST(RepetitiveMotionTest, BadInputThrows) {
  EXPECT_THROW(CalcSpectrogram({1, 2, 3}, 18), InputError);
  try {
    CalcSpectrogram({1, std::nan(""), 3}, 19);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "area at frame 1: expected a finite number, got nan");
  }
}

TEST(RepetitiveMotionTest, FminRejectsTooFewCyclesInThePhase) {
  // A 30-frame phase with a 2-cycle oscillation: 2 / 30 < F_min = 3 / 30, never repetitive; the
  // same phase with 6 cycles (6/30 = 0.2 cycles per frame ≈ bin 3.8) is.
  for (const double cycles : {2.0, 6.0}) {
    std::vector<double> t, speed, area;
    for (int i = 0; i < 60; ++i) {
      t.push_back(i * 0.2);
      speed.push_back(0.1);
      const bool in = i >= 15 && i <= 44;
      area.push_back(0.004 + (in ? 0.0004 * std::sin(2 * kPi * cycles * (i - 15) / 30.0) : 0.0));
    }
    const MotionProfiles p = MakeMotionProfilesFromSeries(t, speed, area);
    const Segmentation seg = MakeSegmentation(p, {15, 44}, 0);
    const RepetitiveMotionResult r = FindRepetitiveMotion(p, seg);
    if (cycles < 3) {
      EXPECT_TRUE(r.intervals.empty());
    } else {
      ASSERT_EQ(r.intervals.size(), 1u);
      EXPECT_EQ(r.intervals[0].subtask, 1);
      EXPECT_NEAR(r.intervals[0].cycles_per_frame, 4.0 / 19.0, 1e-12);
      EXPECT_NEAR(r.intervals[0].frequency_hz, 4.0 / 19.0 / 0.2, 1e-9);
      EXPECT_GE(r.intervals[0].frames.size(), 10);
    }
  }
}

TEST(RepetitiveMotionTest, EmptySegmentationWarns) {
  const MotionProfiles p = MakeMotionProfilesFromSeries({0, 1, 2}, {0, 0, 0}, {1, 1, 1});
  const RepetitiveMotionResult r = FindRepetitiveMotion(p, Segmentation{});
  EXPECT_TRUE(r.intervals.empty());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0], "repetitive motion: no manipulation phase (empty segmentation)");
}

// Kang §6.7 acceptance: over a synthesized set, repetitive motion in every screwing subtask and in
// no pick-and-place one (counts printed for the report). Screw phases of 6–8 s so that the turning
// has at least P_min = 3 cycles within the phase (docs/task-analysis.md).
TEST(RepetitiveMotionTest, ScrewingDetectedAndPickAndPlaceNotOverSynthesizedSet) {
  int screw = 0, screw_found = 0, pick = 0, pick_found = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    RandomTaskOptions o;
    o.subtasks = 3;
    o.kinds = {ManipulationKind::kPickAndPlace, ManipulationKind::kScrew};
    o.seed = seed;
    TaskSynthesisParams p = MakeRandomTaskParams(o);
    for (size_t i = 0; i < p.subtasks.size(); ++i) {
      if (p.subtasks[i].kind == ManipulationKind::kScrew) p.subtasks[i].manipulation_s = 6.0 + 0.5 * static_cast<double>((seed + i) % 5);
    }
    p.track_objects = false;
    const SynthesizedTask task = MakeTaskDemonstration(p);
    const MotionProfiles prof = CalcMotionProfiles(task.demo, HandModel::Make(task.demo.hand));
    const Segmentation seg = MakeSegmentation(prof, task.truth.Breakpoints(), 0);
    const RepetitiveMotionResult r = FindRepetitiveMotion(prof, seg);
    const std::vector<ScrewSkillHint> hints = MakeScrewSkillHints(task.demo, r);
    for (size_t s = 0; s < task.truth.subtasks.size(); ++s) {
      bool found = false;
      for (const RepetitiveInterval& iv : r.intervals) found = found || iv.subtask == static_cast<int>(s) + 1;
      if (task.truth.subtasks[s].kind == ManipulationKind::kScrew) {
        ++screw;
        screw_found += found ? 1 : 0;
      } else {
        ++pick;
        pick_found += found ? 1 : 0;
      }
    }
    for (const ScrewSkillHint& h : hints) {
      // The wrist rolls about the vertical screw axis at about one cycle per second.
      EXPECT_GT(h.axis_W.z(), 0.95) << "seed " << seed;
      EXPECT_NEAR(h.frequency_hz, 1.0, 0.3) << "seed " << seed;
      EXPECT_GE(h.turns, 1.0);
      EXPECT_GT(h.duration_s, 0.5);
    }
  }
  std::printf("[ report   ] repetitive motion: screw %d/%d found, pick-and-place %d/%d found\n", screw_found, screw,
              pick_found, pick);
  EXPECT_GT(screw, 5);
  EXPECT_GT(pick, 5);
  EXPECT_EQ(screw_found, screw);
  EXPECT_EQ(pick_found, 0);
}

}  // namespace
}  // namespace pbd
