#pragma once
// The session: everything `pbd` concluded about one demonstration, the operator's overrides of it,
// the operator's acceptance, and where it all came from (docs/sessions.md). Pure data — the file
// format is io/session_json.h, the workflow (running the pipeline, applying overrides, the emit
// gate) is sessions/.
//
// Numbering as everywhere a person reads: subtasks 1..N; frames are 0-based indices into the
// recording; fingers 0 palm .. 5 little (Kang Chapter 5).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/contact_web.h"
#include "core/grasp_taxonomy.h"
#include "core/opposition_space.h"
#include "core/segmentation.h"
#include "core/task_translation.h"
#include "core/virtual_finger.h"

namespace pbd {

/// The session file format version this build writes. It reads this one and every earlier one
/// (docs/sessions.md "Versions"): version 1 (no robots) and version 2 (no range analysis) are
/// migrated on reading.
inline constexpr int kSessionFormatVersion = 3;

enum class AcceptanceState { kPending, kAccepted, kRejected };
/// "pending", "accepted", "rejected".
const char* AcceptanceStateName(AcceptanceState state);
/// Inverse of AcceptanceStateName. Throws InputError "<source>: unknown acceptance state '<s>', ...".
AcceptanceState ParseAcceptanceState(const std::string& name, const std::string& source);

/// One operator decision (for the whole task or one subtask).
struct Acceptance {
  AcceptanceState state = AcceptanceState::kPending;
  std::string by;       ///< who decided (free text, e.g. a user name); empty while pending
  std::string at;       ///< when, ISO 8601 UTC ("2026-12-12T09:41:07Z"); empty while pending
  std::string comment;  ///< optional note
  /// The results digest the decision was made on: an acceptance of results that changed since is
  /// void (the emit gate treats it as pending).
  std::string digest;
};

/// The operator's per-subtask overrides (each optional; absent = keep the computed value).
struct SubtaskOverride {
  int subtask = 1;                           ///< 1-based, in the (possibly overridden) segmentation
  std::optional<GraspType> grasp_label;      ///< replaces the recognised label (Kang §5.7 taxonomy)
  std::optional<std::string> grasped_object; ///< replaces the §6.5.1 choice (an object id)
};

/// Everything the operator changed. Overrides are inputs: the results are recomputed from them.
struct SessionOverrides {
  /// When set, replaces the computed breakpoints: g_1, u_1, g_2, u_2, ... (frames, strictly
  /// increasing, inside the recording). Inserting or removing a subtask edits this list.
  std::optional<std::vector<int>> breakpoints;
  std::vector<SubtaskOverride> subtasks;     ///< sorted by subtask, at most one per subtask
  bool empty() const { return !breakpoints && subtasks.empty(); }
};

/// One set of edits to apply to a session's overrides (`pbd override`, the report's editor export,
/// docs/sessions.md "Overrides file"). Each field: absent = leave as is; present and empty (nullopt
/// inside) = clear the override back to the computed value.
struct OverrideEdit {
  std::optional<std::optional<std::vector<int>>> breakpoints;
  struct Subtask {
    int subtask = 1;
    std::optional<std::optional<GraspType>> grasp_label;
    std::optional<std::optional<std::string>> grasped_object;
  };
  std::vector<Subtask> subtasks;
  /// The results digest the edit was made against (the report writes it); empty: not checked.
  std::string base_digest;
};

/// The recording a session analyses.
struct RecordingReference {
  std::string path;          ///< as written in the file: relative to the session's folder, '/' separators
  std::string content_hash;  ///< "xxh3-128:<32 hex digits>" of the file's bytes
  std::string format;        ///< RecordingFormatName of the format it was read as
  std::string name;          ///< the demonstration's name
  int frames = 0;
  double duration_s = 0;
};

/// Parameters of the pipeline (part of provenance and of the results digest).
struct PipelineParams {
  SegmentationParams segmentation;
  double contact_tolerance = 0.01;  ///< m, a hand segment touches within this (Kang §6.3.3)
  bool adjust_hand_pose = true;     ///< run the §6.3.1 Pass 2 hand-pose adjustment before recognition
};

/// Where the results came from.
struct Provenance {
  std::string pbd_version;  ///< e.g. "0.1.0"
  std::string created_at;   ///< ISO 8601 UTC, when `pbd analyze` made the session
  PipelineParams params;
};

/// The §6.5.1 grasped object of one subtask.
struct GraspedObjectResult {
  std::string id;             ///< empty when the recording has no object
  double distance = 0;        ///< m, closest-point distance from the fingertip polygon centroid
  bool overridden = false;    ///< chosen by the operator
};

/// Grasp recognition (Kang §5) at one subtask's grasp frame.
struct GraspRecognition {
  /// The frame recognised: the first frame from g on whose mean finger flexion reaches 95 % of its
  /// maximum over [g, u] — the fingers have closed (docs/sessions.md "Recognition frame").
  int frame = 0;
  std::vector<ContactPoint> contacts;                    ///< world frame, after the adjustment
  std::string contact_code;                              ///< e.g. "111110" (§5.4.1)
  int n0 = 0;
  int n1 = 0;
  bool volar = false;
  double planarity_rms = 0;                              ///< m
  VirtualFingerConfiguration best;                       ///< C_eff,max
  std::optional<VirtualFingerConfiguration> next_best;
  GraspClassification classification;                    ///< as recognised
  std::vector<OppositionSpace> oppositions;              ///< of `best`
  /// §6.3.1 Pass 2: the rotation applied to the tracked hand pose (rad) and the objective before /
  /// after (weighted contact-to-object distance, m); 0 / equal when not run.
  double adjustment_angle = 0;
  Eigen::Vector3d adjustment_axis = Eigen::Vector3d::UnitZ();
  double adjustment_before = 0;
  double adjustment_after = 0;
};

/// A repetitive motion found in a subtask's manipulation (Kang §6.7) and its screw-turning skill
/// hint for the translator.
struct RepetitiveMotionSummary {
  int first_frame = 0;
  int last_frame = 0;
  double frequency_hz = 0;
  double duration_s = 0;
  double turns = 0;                                  ///< repetitions over the interval
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ(); ///< the screw axis (unit, W)
};

/// The object's pose against one range image (Kang §6.3.1, §6.5.2).
struct RangePose {
  int frame = 0;                                           ///< the range image's frame
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< refined against that image
  /// The first approximation: Version 2 the tracker's (chained), Version 1 before the task the
  /// elevation-map placement, after it the pose carried by ΔT (§6.3.2).
  Eigen::Isometry3d X_WO_initial = Eigen::Isometry3d::Identity();
  bool refined = true;       ///< false: too few range points near the object, the first approximation kept
  double rms = 0;            ///< m, of the fit's inliers
  int points = 0;            ///< range points used
  double penetration = 0;    ///< m, deepest point of the object inside a stationary one (Version 2)
};

/// A subtask's range-based analysis (docs/task-analysis.md "In the pipeline").
struct RangeAnalysis {
  /// 1: the 3-pass analysis of a 1-task (§6.3.1; poses before and after the task), 2: per-frame
  /// tracking through the manipulation (§6.5.2; one pose per frame g..u).
  int version = 2;
  std::vector<RangePose> poses;
};

/// One subtask's results.
struct SubtaskResult {
  int subtask = 1;         ///< 1-based
  int grasp_frame = 0;     ///< g_i
  int ungrasp_frame = 0;   ///< u_i
  /// Digest of this subtask's inputs (recording with its range images, its breakpoints, its
  /// overrides, parameters, where earlier subtasks released their objects): a re-run reuses the
  /// stored result when it is unchanged (docs/sessions.md "Re-running").
  std::string input_digest;
  GraspedObjectResult object;
  std::optional<GraspRecognition> grasp;   ///< absent when no object was in reach
  GraspLabel label;                        ///< the label in force: the override, else the recognised one
  bool label_overridden = false;
  /// Object displacement from the grasp to the ungrasp frame (ΔT of Kang §6.3.2 applied to the
  /// object): X_WO at the grasp and at the ungrasp frame, when an object is grasped.
  std::optional<Eigen::Isometry3d> X_WO_grasp;
  std::optional<Eigen::Isometry3d> X_WO_release;
  std::vector<RepetitiveMotionSummary> repetitive_motion;  ///< Kang §6.7; empty: none found
  /// From the recording's range images, when it has them; then X_WO_grasp / X_WO_release are its
  /// poses (Version 1: before and after; Version 2: at g and u).
  std::optional<RangeAnalysis> range;
  std::vector<std::string> warnings;
  Acceptance acceptance;
};

/// What the pipeline concluded.
struct SessionResults {
  /// Digest of every input (recording hash, overrides, parameters, pbd version). The results are
  /// fresh when it equals the digest of the current inputs.
  std::string digest;
  bool segmentation_overridden = false; ///< breakpoints came from the overrides
  double objective = 0;                 ///< E of §4.4.2 of the computed segmentation (NaN: none)
  std::vector<int> candidates;          ///< H0
  std::vector<Breakpoint> breakpoints;  ///< in force (computed, or the override's with no confidence)
  std::optional<std::vector<int>> runner_up;  ///< breakpoints of the computed runner-up
  std::vector<std::string> segmentation_warnings;
  std::vector<SubtaskResult> subtasks;
  /// The translator's results (Kang §7), one per Session::robots entry, in the same order.
  std::vector<TaskTranslation> robots;
};

/// A whole session.
struct Session {
  int version = kSessionFormatVersion;
  /// Incremented by every save; together with the file's hash it refuses a write against a session
  /// that changed on disk since it was read (sessions/session_store.h).
  int revision = 0;
  RecordingReference recording;
  Provenance provenance;
  SessionOverrides overrides;
  /// The robots the task is mapped onto (inputs, like the parameters; docs/sessions.md "Robots").
  std::vector<RobotTarget> robots;
  SessionResults results;
  Acceptance acceptance;  ///< the whole task
};

/// The override entry of `subtask`, or nullptr.
const SubtaskOverride* FindSubtaskOverride(const SessionOverrides& overrides, int subtask);

}  // namespace pbd
