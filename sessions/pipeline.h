#pragma once
// The analysis pipeline behind `pbd analyze` and every re-run (docs/sessions.md): recording →
// motion profiles (§4.3) → segmentation (§4.4, or the operator's breakpoints) → per subtask: the
// grasped object (§6.5.1), its poses from the range images when the recording has them (§6.3.1
// Version 1, §6.5.2 Version 2), contacts at the grasp frame (§5.4.1, §6.3.1), contact web, virtual
// fingers, classification and oppositions (§5), the object's displacement (§6.3.2) → the label in
// force (the override, else the recognised one).
//
// Re-running reuses every subtask whose inputs are unchanged: a breakpoint override re-runs the
// subtasks whose grasp or ungrasp frame moved; a label override re-runs no recognition at all.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/collision.h"
#include "core/demonstration.h"
#include "core/hand_model.h"
#include "core/motion_profiles.h"
#include "core/session.h"
#include "sessions/scene_builder.h"

namespace pbd {

/// Everything the pipeline reads: the recording and what is derived from it alone.
struct PipelineInputs {
  std::filesystem::path recording_path;
  std::string content_hash;   ///< CalcFileHash of the recording
  std::string format;         ///< RecordingFormatName
  Demonstration demo;
  HandModel hand = HandModel::Make({});
  MotionProfiles profiles;
  std::vector<LoadedObject> objects;  ///< one per demo.objects entry, same order
  /// Collision models of the objects with a mesh (nullptr for position-only objects).
  std::vector<std::shared_ptr<const CollisionObject>> collision;
  /// Per frame, the range image the recording references (resolved inside the recording's folder
  /// or the assets; empty: none). Loaded when the analysis needs it; their bytes are in content_hash.
  std::vector<std::filesystem::path> range_images;
};

/// Loads a recording (any format of io/recording.h with default options), its object models, and
/// computes the motion profiles. `content_hash` is the recording file's hash, or — when it
/// references range images — the hash of it and of every range image with its sidecar, so an
/// edited range image makes a session stale. Throws InputError naming the file, field or frame
/// (a range image that escapes the recording's folder or cannot be read).
PipelineInputs LoadPipelineInputs(const std::filesystem::path& recording_path);

/// Which subtasks a run recomputed and which it took from the previous results.
struct PipelineRunReport {
  std::vector<int> recomputed;  ///< subtask numbers (1-based)
  std::vector<int> reused;
};

/// The digest of every input of the results: recording hash, overrides, parameters, pbd version.
std::string CalcResultsDigest(const std::string& recording_hash, const SessionOverrides& overrides,
                              const PipelineParams& params, const std::string& pbd_version);

/// Runs the pipeline. `previous` (may be null) supplies subtask results to reuse when their input
/// digest matches. Throws InputError for overrides that do not fit the recording (breakpoints not
/// strictly increasing, odd in number or outside frames 1..n−2; an override of a subtask that does
/// not exist; a grasped object that is not in the recording).
SessionResults RunPipeline(const PipelineInputs& inputs, const SessionOverrides& overrides,
                           const PipelineParams& params, const std::string& pbd_version,
                           const SessionResults* previous = nullptr, PipelineRunReport* report = nullptr);

/// The pbd version compiled into this build ("0.1.0").
const char* PbdVersion();

}  // namespace pbd
