#pragma once
// Synthesised N-task demonstrations with ground truth (issue 3 item 5): a right hand performing a
// sequence of subtasks, each moving one object of a multi-object scene — reach (pregrasp), grasp
// rest, manipulation, ungrasp rest — and a final depart (the phases of Kang §4.2, §4.4.1).
//  - Hand transport follows minimum-jerk (bell-shaped speed) profiles (§4.3.1); a momentary pause
//    mid-reach dips the speed without stopping the preshape.
//  - Preshape: the grip aperture opens to its peak at 75 % of the reach, then closes onto the
//    object (§4.3.1, Jeannerod's 75 % of movement time).
//  - Manipulation kinds: pick-and-place (a lifted transport arc), insert (transport to above the hole,
//    then a slow final approach down the insertion axis) and screw-turning (transport, then periodic
//    wrist roll about the screw axis with periodic finger motion, §6.7).
//  - Sensors: glove joint noise, tracker position / orientation noise, tracker position drift, and
//    dropped samples (missing frames give uneven timestamps), at any rate (1.5 Hz Version 1, 4.5–5 Hz
//    Version 2, 30 or 120 Hz modern systems).
// Conventions as core/demo_synthesizer.h: hand frame H (docs/hand-model.md), object frame O at the
// centre of the footprint with +z up, the table at z = 0, models from assets/objects/.
// Deterministic: one std::mt19937 seeded by `seed`, raw draws mapped by Box–Muller, every draw
// sequenced explicitly, so equal parameters give bit-identical demonstrations on every compiler.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "core/demonstration.h"
#include "core/segmentation.h"

namespace pbd {

enum class ManipulationKind { kPickAndPlace, kInsert, kScrew };

/// "pick_and_place", "insert", "screw".
const char* ManipulationKindName(ManipulationKind kind);
/// Inverse of ManipulationKindName. Throws InputError "unknown manipulation kind '<name>', expected
/// pick_and_place, insert or screw".
ManipulationKind ParseManipulationKind(std::string_view name);

/// How the synthesised hand holds a subtask's object.
enum class SynthGraspStyle {
  kWrap,                 ///< the default: fingers wrapped round it (power grasps)
  /// Kang §8.5's first Chapter 8 grasp: palm down over the object, the thumb, index, middle and
  /// ring pads on its side wall round the rim (thumb opposite the middle, index and ring 40° to
  /// either side of it), the little finger curled clear — a four-fingered disc grasp.
  kFingertipDisc,
  /// Kang §8.5's second: palm down over an object lying along +y_W, the four finger pads in a
  /// row along its far (+x_W) side, the thumb's on the near side — a five-fingered prismatic grasp.
  kFingertipPrismatic,
};

/// One subtask's timing (s) and shape.
struct SubtaskSpec {
  ManipulationKind kind = ManipulationKind::kPickAndPlace;
  double reach_s = 1.6;          // pregrasp transport (the hand moves)
  double grasp_rest_s = 0.5;     // the hand rests while the fingers close
  double manipulation_s = 1.6;   // transport / insertion / turning of the object
  double ungrasp_rest_s = 0.5;   // the hand rests while the fingers open
  double peak_aperture_at = 0.75;  // fraction of the reach at which the aperture peaks (§4.3.1)
  /// Momentary pause mid-reach: centre as a fraction of the reach (outside (0, 1): none), the
  /// fraction of the speed removed at its centre (1: the hand stops for an instant) and its width
  /// (Gaussian σ, fraction of the reach). The reach still takes reach_s.
  double pause_at = -1;
  double pause_depth = 0.9;
  double pause_width = 0.06;
  /// §4.4.4's deliberately misleading demonstration: the operator narrows the grip aperture in
  /// the middle of the reach. Centre as a fraction of the reach (outside (0, 1): none), the fraction
  /// of the way from the current posture to the contact posture reached at the centre (in [0, 1])
  /// and the width (Gaussian σ, fraction of the reach, ≥ 0.01). Combine with pause_at at the same
  /// place for "slowing down or narrowing the grip aperture at an inappropriate time".
  /// The object this subtask moves instead of the kind's default — e.g. the Chapter 8 receptacle,
  /// moved by a pick-and-place (Kang §8.2): an asset model name ("objects/receptacle.obj"), the id
  /// (empty: the model's stem and the subtask number, "receptacle_1") and the radius and height (m)
  /// the fingers close on. Empty model: the kind's default object.
  std::string object_model;
  std::string object_id;
  double object_grasp_radius = 0.04;
  double object_grasp_height = 0.02;
  /// Insert only: the hole is that of the object an earlier subtask (0-based index) moved, at its
  /// place after that subtask — the Chapter 8 peg goes into the receptacle just placed — instead of
  /// a new receptacle fixture at the goal. -1: a new fixture.
  int receptacle_from = -1;
  /// The grasp (SynthGraspStyle); fingertip grasps are posed by core/fingertip_grasp.h so that
  /// only the touching digits' distal segments come within grasp recognition's 1 cm tolerance.
  SynthGraspStyle grasp_style = SynthGraspStyle::kWrap;
  /// The object starts lying on its side, its z axis along +y_W (centred where it would stand),
  /// and the manipulation stands it up (the Chapter 8 peg, picked up from the table and inserted).
  bool start_lying = false;
  double narrow_at = -1;
  double narrow_depth = 0.8;
  double narrow_width = 0.06;
};

struct TaskSynthesisParams {
  std::string name = "synthesized_task";
  std::vector<SubtaskSpec> subtasks;  // N ≥ 1
  double depart_s = 1.4;              // s, the final move away (≥ 0.2)
  double rate = 4.5;                  // Hz, nominal sampling rate
  double joint_noise = 0.005;         // rad, 1σ on every glove joint per sample
  double position_noise = 0.0005;     // m, 1σ on the tracker position per sample (each axis)
  double orientation_noise = 0.003;   // rad, 1σ of the tracker orientation error per axis
  double drift_rate = 0;              // m/s, tracker position drift along a seeded direction
  double drop_probability = 0;        // each sample but the first and last is lost with this
  /// true: every object's pose at every frame (Version 2 tracking); false: before/after poses only
  /// (Version 1, and the cheap choice for long recordings).
  bool track_objects = true;
  /// Seeded jitter (m, uniform ±) of the object layout.
  double layout_jitter = 0.02;
  std::uint32_t seed = 1;
  HandModelParams hand;
};

/// Ground truth of one subtask. Times in s from the start; frames index the returned
/// demonstration's frames (after dropped samples).
struct SubtaskTruth {
  ManipulationKind kind = ManipulationKind::kPickAndPlace;
  std::string object_id;
  double reach_start = 0, grasp_rest_start = 0, grasp_time = 0, manipulation_start = 0;
  double ungrasp_rest_start = 0, ungrasp_time = 0, ungrasp_rest_end = 0;
  /// The breakpoints: the frame nearest the middle of the grasp rest (grasp_time) and of the
  /// ungrasp rest (ungrasp_time).
  int grasp_frame = 0;
  int ungrasp_frame = 0;
  Eigen::Isometry3d X_WO_before = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WO_after = Eigen::Isometry3d::Identity();
  /// The grasp: hand in object frame while held (exact, before noise).
  Eigen::Isometry3d X_OH_grasp = Eigen::Isometry3d::Identity();
};

struct TaskTruth {
  double rate = 0;                     // Hz, nominal
  std::uint32_t seed = 0;
  std::vector<SubtaskTruth> subtasks;
  double depart_start = 0, end = 0;    // s
  /// Phase of every frame, in the form of Tables 1–2: frames before g_i are P_i, g_i is the grasp,
  /// then M_i, u_i the ungrasp; after the last ungrasp the depart D.
  std::vector<Phase> frame_phase;
  std::vector<int> dropped;            // nominal sample indices i (t = i / rate) that were lost
  /// g_1, u_1, g_2, u_2, ...
  std::vector<int> Breakpoints() const;
};

struct SynthesizedTask {
  Demonstration demo;   // the measurement (noise, drift, drops applied)
  TaskTruth truth;
};

/// Synthesises the demonstration. Throws InputError (one line, naming the parameter) when the
/// rate is not positive, there is no subtask, a duration is not positive (rests, reach and
/// manipulation ≥ 0.05 s, depart ≥ 0.2 s), peak_aperture_at is outside (0.05, 0.95), a narrowing's
/// depth is outside [0, 1] or its width below 0.01, a noise or
/// drift is negative or not finite, drop_probability is outside [0, 0.9], or the recording would
/// have fewer than 3 frames.
SynthesizedTask MakeTaskDemonstration(const TaskSynthesisParams& params);

/// Options for seeded random N-task parameters (for the CLI, benchmarks and tests).
struct RandomTaskOptions {
  int subtasks = 3;
  /// Kinds to draw from, uniformly (empty: pick-and-place only).
  std::vector<ManipulationKind> kinds{ManipulationKind::kPickAndPlace};
  double rate = 4.5;                   // Hz
  double noise_scale = 1;              // multiplies the default noise levels (0: noise-free)
  double pause_probability = 0;        // each reach gets a mid-reach pause with this probability
  double drop_probability = 0;
  double drift_rate = 0;               // m/s
  bool track_objects = true;
  /// Multiplies every drawn duration: > 1 a slower demonstration (e.g. 3 for the Version 1 system at
  /// 1.5 Hz, whose operators moved slowly enough for ~9 frames per reach, Kang Table 1).
  double duration_scale = 1;
  std::uint32_t seed = 1;
};

/// Random durations (reach 1.2–2.0 s, rests 0.4–0.6 s, pick-and-place 1.2–2.0 s, insert 2.0–2.8 s,
/// screw 2.4–3.6 s, depart 1.2–1.6 s), kinds and pauses (at 0.3–0.6 of the reach, depth 0.5–0.8),
/// drawn from `seed`; the same seed then drives the synthesis. Throws InputError for subtasks < 1
/// or a duration_scale that is not a positive finite number.
TaskSynthesisParams MakeRandomTaskParams(const RandomTaskOptions& options);

}  // namespace pbd

namespace pbd {

/// Named demonstrations that the project bundles (assets/recordings/, `pbd synth --scenario`):
///  - "chapter8_peg_insertion": Kang Chapter 8's 2-task — pick and place the receptacle, then insert
///    the peg into it (§8.2), at the Version 2 system's 4.5 Hz with every object tracked;
///  - "four_task_screw": a 4-task — pick-and-place, insert, screw-turning (a 6.5 s turning phase,
///    enough cycles for §6.7's repetitive-motion test), pick-and-place — at 4.5 Hz.
/// Throws InputError "unknown scenario '<name>', expected chapter8_peg_insertion or four_task_screw".
TaskSynthesisParams MakeScenarioParams(std::string_view name);
/// The names MakeScenarioParams knows, in a fixed order.
const std::vector<std::string>& ScenarioNames();

}  // namespace pbd
