#pragma once
// Temporal segmentation of a demonstration into an N-task (Kang §4.4): candidate breakpoints
// H0 = L(S) ∩ L_exp,δ(VSR), the global search under conditions 1–4 minimising the objective E of
// §4.4.2, the frame classification of Tables 1–2 and the state-transition structure of Figs. 9–10.
// Two searches return the same minimum: FindSegmentationExhaustive enumerates every even subset of
// the candidates, as the thesis does; FindSegmentation is exact too: Dinkelbach's iteration on the
// ratio E = Σ D_i / (N_M + 2), each step an additive shortest path over candidate pairs. docs/segmentation.md states every choice the thesis leaves
// open (δ and smoothing in seconds, interval membership, Gaussian model, tie-breaks, the proof).

#include <optional>
#include <string>
#include <vector>

#include "core/motion_profiles.h"

namespace pbd {

/// Phases of a task (Kang §4.2, §4.4.1). Grasp and ungrasp are the single breakpoint frames.
enum class Phase { kPregrasp, kGrasp, kManipulation, kUngrasp, kDepart };

/// "pregrasp", "grasp", "manipulation", "ungrasp", "depart".
const char* PhaseName(Phase phase);

struct SegmentationParams {
  /// δ of L_exp,δ (s): a speed minimum is a candidate when a volume-sweep-rate minimum lies within
  /// ±δ of it in time (Kang §4.4.2, the latency between hand and finger pauses). 0.5 s, the length
  /// of a grasp rest: the fingers close or open during the rest, so the VSR minimum can sit at
  /// either end of it while the speed minimum lies anywhere inside (docs/segmentation.md).
  double delta_s = 0.5;
  /// σ (s) of the Gaussian kernel, on the actual timestamps, smoothing speed and volume sweep rate
  /// before their local minima are taken (not used for the fits or conditions). ≤ 0: none.
  double smoothing_sigma_s = 0.08;
  /// One pause, one candidate: H0 candidates closer in time than this (s) to the previous one of
  /// their run are merged into the run's frame of least smoothed speed (ties: the earliest), which
  /// then moves to the middle of the frames within this time of it whose smoothed speed is at most
  /// twice its own. At the thesis's rates (≤ 5 Hz) two local minima are ≥ 0.4 s apart, so nothing
  /// merges; at 30–120 Hz sensor noise splits one grasp rest into several minima
  /// (docs/segmentation.md). ≤ 0: neither step.
  double merge_window_s = 0.35;
  /// Non-maximum suppression of candidates (s): after merging, a candidate is dropped when another
  /// candidate closer than this in time has a smaller smoothed speed (equal: the earlier one stays).
  /// A grasp or ungrasp rest is the slowest part of its neighbourhood; sub-movement dips inside a
  /// manipulation (a lift arc, an insert's approach, a screw roll's turnaround) or a mid-reach
  /// slow-down next to a rest are not. Must stay below the shortest phase between two breakpoints.
  /// ≤ 0: no suppression — the default: with 0.6 s it removed ~20 % of the candidates but cost
  /// accuracy (docs/segmentation.md), and the phase bounds already keep the search fast.
  double suppression_window_s = 0;
  /// Longest pregrasp (and first reach, and depart) phase, and longest manipulation phase: span in
  /// seconds between the bounding breakpoints (the recording's first / last frame for the first
  /// and last phase). Bounding the phases makes the exact search linear in the recording's length
  /// (docs/segmentation.md); both searches enforce it as a condition. ≤ 0: unbounded.
  double max_pregrasp_s = 20;
  double max_manipulation_s = 40;
  /// Most candidates strictly inside one pregrasp phase / one manipulation phase (< 0: unbounded).
  /// A reach holds at most a mid-reach pause or two, a manipulation a few sub-movement dips; the
  /// count bound is rate- and tempo-independent and, with the span bounds, keeps the search linear.
  int max_pregrasp_candidates = 3;
  int max_manipulation_candidates = 8;
  /// Smallest pregrasp / depart phase: frames strictly between its breakpoints (the Gaussian fit has
  /// 3 parameters, so at least 4), and its span in seconds between the bounding breakpoints.
  int min_pregrasp_frames = 4;
  double min_pregrasp_s = 0.4;
  /// Smallest manipulation phase: frames strictly between its grasp and ungrasp frames, and span (s).
  int min_manipulation_frames = 1;
  double min_manipulation_s = 0.2;
  /// Also reject a manipulation phase whose peak fingertip polygon area is not below the peak of the
  /// reach just before it (the premise §4.4.2 states for the volume sweep rate's use; not one of its
  /// numbered conditions — docs/segmentation.md). false: conditions 1–4 only.
  bool manipulation_area_below_reach = true;
  /// With manipulation_area_below_reach: the manipulation's peak area must be below
  /// (1 − margin) × the reach's peak area. 0: the premise as stated.
  double manipulation_area_margin = 0.1;
  /// FindSegmentationExhaustive refuses more candidates than this (2^K subsets).
  int max_exhaustive_candidates = 22;
  /// A breakpoint is low-confidence when E worsens by less than this fraction of E without it
  /// (and the alternative moves it to another pause; see Breakpoint::low_confidence).
  double low_confidence_margin = 0.05;
  /// Also flag a breakpoint low-confidence when an adjacent phase holds a stiller candidate
  /// (Breakpoint::stiller_candidate).
  bool flag_stiller_candidates = true;
  /// Candidates closer than this (s) to a breakpoint are its own rest, not a stiller moment; an
  /// alternative closer than this is a shift within the same rest.
  double stiller_separation_s = 0.6;
};

/// Inclusive frame range; empty when last < first.
struct FrameRange {
  int first = 0;
  int last = -1;
  bool empty() const { return last < first; }
  int size() const { return empty() ? 0 : last - first + 1; }
};

/// One row of Tables 1–2: subtask i's pregrasp frames P_i, grasp frame g_i, manipulation M_i, ungrasp u_i.
struct SubtaskFrames {
  FrameRange pregrasp;
  int grasp = 0;
  FrameRange manipulation;
  int ungrasp = 0;
};

struct Breakpoint {
  int frame = 0;
  double t = 0;                 // s
  Phase kind = Phase::kGrasp;   // kGrasp or kUngrasp
  int subtask = 1;              // 1-based
  /// E(best segmentation not using this frame as a breakpoint) − E(this segmentation); +inf when no
  /// other valid segmentation exists. Larger is surer.
  double delta_objective = 0;
  double relative_margin = 0;   // delta_objective / E(alternative); 1 when there is no alternative
  /// The nearest breakpoint frame of that alternative segmentation (-1 when none).
  int alternative_frame = -1;
  /// An H0 candidate inside one of the two phases next to this breakpoint, at least
  /// params.stiller_separation_s away from every breakpoint (else it is that breakpoint's pause), where the hand is slower (smoothed speed) than at
  /// the breakpoint itself (-1 when none; the slowest such when several). §4.4.2 places a breakpoint
  /// where the hand is stationary; a stiller moment inside an adjacent phase means that phase
  /// hides a rest — the signature of §4.4.4's misleading demonstration, where E itself prefers
  /// the wrong breakpoint (docs/segmentation.md).
  int stiller_candidate = -1;
  /// relative_margin < params.low_confidence_margin with an alternative_frame in another pause
  /// (at least params.stiller_separation_s away; a shift within the same rest is not a weak
  /// place), or stiller_candidate ≥ 0 (when params.flag_stiller_candidates).
  bool low_confidence = false;
};

/// Figs. 9–10: states are the pregrasp phases P_i, manipulation phases M_i and the depart D; grasp
/// g_i (P_i → M_i) and ungrasp u_i (M_i → P_{i+1}, or → D after the last subtask) are transitions.
struct TaskState {
  Phase phase = Phase::kPregrasp;  // kPregrasp, kManipulation or kDepart
  int subtask = 1;                 // 1-based; the depart has N + 1
  FrameRange frames;
};
struct StateTransition {
  int from = 0;                    // index into states
  int to = 0;
  Phase kind = Phase::kGrasp;      // kGrasp or kUngrasp
  int subtask = 1;
  int frame = 0;
};
struct TaskStateDiagram {
  std::vector<TaskState> states;
  std::vector<StateTransition> transitions;
};

/// An N-task (Kang §4.4.1). Empty (N = 0, no breakpoints) when no valid segmentation exists.
struct Segmentation {
  std::vector<Breakpoint> breakpoints;   // 2N, increasing: g_1, u_1, g_2, u_2, ...
  int num_subtasks = 0;                  // N
  double objective = 0;                  // E of §4.4.2 (normalised-profile units); NaN when empty
  std::vector<SubtaskFrames> subtasks;   // Tables 1–2 rows 1..N
  FrameRange depart;                     // D
  std::vector<Phase> frame_phase;        // one per frame
  TaskStateDiagram diagram;
  bool empty() const { return num_subtasks == 0; }
};

struct SegmentationResult {
  Segmentation best;
  /// The second-best valid segmentation (by the same order as best), when one exists.
  std::optional<Segmentation> runner_up;
  std::vector<int> candidates;           // H0, increasing frame indices
  std::vector<std::string> warnings;     // one line each (no candidates, too few frames, ...)
};

/// H0 = L(S) ∩ L_exp,δ(VSR) (Kang §4.4.2) on the smoothed speed and volume sweep rate: interior
/// local minima (a flat run of equal values counts once, at its middle frame, rounded down), NaNs
/// never minima; then runs closer than params.merge_window_s merged into one candidate at the
/// middle of their pause (see merge_window_s), then non-maximum suppression
/// (suppression_window_s). Frames 0 and n−1 are never candidates. Throws InputError when the profile vectors
/// (t, speed, volume_sweep_rate) differ in size.
std::vector<int> FindCandidateBreakpoints(const MotionProfiles& profiles,
                                          const SegmentationParams& params = {});

/// §4.4.2's objective E of the segmentation with the given breakpoints (increasing frame indices,
/// even count ≥ 2, each in 1..n−2), or NaN when conditions 1–4 or the minimum phase sizes reject
/// it. Direct evaluation of the D_i terms; the reference for both searches.
double CalcSegmentationObjective(const MotionProfiles& profiles, const std::vector<int>& breakpoints,
                                 const SegmentationParams& params = {});

/// Exact fast search over the candidates H0 (FindCandidateBreakpoints): Dinkelbach's iteration on
/// the ratio E, each step a shortest path over candidate pairs; the runner-up and each breakpoint's
/// alternative by the same iteration with the best excluded / the breakpoint forbidden; linear in
/// the number of candidates under the phase bounds (docs/segmentation.md). Never throws for degenerate
/// profiles (too few frames, constant, NaN): returns an empty segmentation with a warning. Throws
/// InputError when the profile vectors differ in size.
SegmentationResult FindSegmentation(const MotionProfiles& profiles, const SegmentationParams& params = {});
/// The same over given candidate frames (increasing, unique, each in 1..n−2; throws InputError
/// otherwise).
SegmentationResult FindSegmentation(const MotionProfiles& profiles, const std::vector<int>& candidates,
                                    const SegmentationParams& params = {});

/// Reference: tries every even-sized subset of the candidates (Kang §4.4.2, "tries all the
/// combinations"). Throws InputError when there are more than params.max_exhaustive_candidates.
SegmentationResult FindSegmentationExhaustive(const MotionProfiles& profiles,
                                              const SegmentationParams& params = {});
SegmentationResult FindSegmentationExhaustive(const MotionProfiles& profiles,
                                              const std::vector<int>& candidates,
                                              const SegmentationParams& params = {});

/// Builds the Tables 1–2 classification, per-frame phases and the Figs. 9–10 diagram for given
/// breakpoints over n frames (no confidence filled in). Throws InputError for an odd count, a
/// non-increasing list or a frame outside 1..n−2.
Segmentation MakeSegmentation(const MotionProfiles& profiles, const std::vector<int>& breakpoints,
                              double objective);

}  // namespace pbd
