#pragma once
// The operator-verification workflow (docs/sessions.md): analyze → review → override → accept →
// emit. Every command that changes a session reads it, changes it in memory, re-runs what the
// change affects, and writes it back atomically — refusing when the file changed on disk since it
// was read, and leaving the session byte-identical when anything fails.

#include <filesystem>
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "core/session.h"
#include "io/commands_json.h"
#include "sessions/pipeline.h"
#include "sessions/translation.h"

namespace pbd {

/// A session as read from disk, with what is needed to write it back safely.
struct StoredSession {
  std::filesystem::path path;
  std::string file_hash;  ///< CalcContentHash of the bytes read (empty: not on disk yet)
  Session session;
};

/// Reads and parses a session file. Throws InputError.
StoredSession LoadSession(const std::filesystem::path& path);

/// Writes `stored.session` with revision + 1 through WriteFileAtomic (temporary file, flush, fsync,
/// rename; the previous version kept as `<path>.bak`). Throws InputError "<path>: changed on disk
/// since it was read (revision <r>); re-run the command" when the file's bytes differ from those
/// read, or when the file exists but `stored` was never read from it. Updates stored.file_hash.
void SaveSession(StoredSession* stored);

/// The current time as ISO 8601 UTC, or SOURCE_DATE_EPOCH's when that is set (reproducible runs).
std::string CurrentTimestamp();

/// Resolves the session's recording (inside the session's folder or the installed assets) and
/// loads the pipeline inputs. Throws InputError when the path escapes, or the file is missing.
PipelineInputs LoadSessionInputs(const StoredSession& stored);

struct AnalyzeOptions {
  PipelineParams params;
  /// The robots to map the task onto (Kang §7; docs/sessions.md "Robots"); empty: none.
  std::vector<RobotTarget> robots;
  bool overwrite = false;  ///< replace an existing session (its overrides and acceptance are lost)
};

/// `pbd analyze`: a new session at `session_path` for `recording`. Throws InputError when the
/// session exists and !options.overwrite, or the recording lies outside the session's folder and
/// the assets (io/model_reference.h MakeSessionRecordingPath).
StoredSession AnalyzeRecording(const std::filesystem::path& recording, const std::filesystem::path& session_path,
                               const AnalyzeOptions& options);

/// What a change did.
struct ChangeReport {
  PipelineRunReport run;
  /// Per robot of the session (its hand's name): the subtasks mapped again and those reused.
  std::vector<std::pair<std::string, TranslationRunReport>> robots;
  std::vector<std::string> changes;  ///< DiffSessions of before and after
};

/// Applies `edit` to the session's overrides, validates them against the recording (breakpoints
/// inside it and in phase order, labels from the taxonomy, objects of the recording, subtasks that
/// exist), re-runs what they affect and saves. Throws InputError — and writes nothing — when any
/// part is invalid, or when edit.base_digest is set and differs from the session's results digest
/// (the edit was made against other results).
ChangeReport ApplyOverrides(const std::filesystem::path& session_path, const OverrideEdit& edit);

/// Re-runs the pipeline against the current recording, overrides and parameters (after a hand edit
/// of the overrides, or a new pbd) and saves. With `robots`, the session's robots are replaced by
/// those first (an empty list removes them); the mappings of robots kept are reused.
ChangeReport RefreshSession(const std::filesystem::path& session_path,
                            const std::optional<std::vector<RobotTarget>>& robots = std::nullopt);

/// The robot files of the session's i-th robot (ResolveRobotTarget with the session's folder).
RobotSystemOptions ResolveSessionRobot(const StoredSession& stored, std::size_t i);

/// The digest the session's results must carry to be fresh: CalcResultsDigest of its inputs and,
/// when it has robots, their targets and the digests of their files (CalcRobotDigest). Throws
/// InputError for a robot file that cannot be read or lies outside the session's folder.
std::string CalcSessionDigest(const StoredSession& stored, const PipelineInputs& inputs);

/// The results of the session's inputs, recomputed: the pipeline, then the translator for every
/// robot of the session. `previous` (may be null): results to reuse where their inputs are
/// unchanged (subtask recognitions, mappings, plans); null gives a run from scratch. Throws
/// InputError like RunPipeline and for robots that cannot be loaded.
SessionResults ComputeSessionResults(const StoredSession& stored, const PipelineInputs& inputs,
                                     const SessionResults* previous, ChangeReport* report = nullptr);

/// `pbd accept` / `pbd reject`: records the decision for the whole task (subtask 0) or one subtask,
/// bound to the current results (Acceptance::digest). Throws InputError when the results are stale
/// (accepting what was not reviewed) or the subtask does not exist.
void DecideSession(const std::filesystem::path& session_path, AcceptanceState state, int subtask,
                   const std::string& by, const std::string& comment);

/// The digest an acceptance of one subtask is bound to: its inputs and the label in force.
std::string SubtaskDecisionDigest(const SubtaskResult& subtask);

/// Why the session cannot be emitted (empty: it can). Checks, in order: the task is accepted, on
/// the current results, and no subtask is rejected; the recording's bytes still match; the results
/// digest matches the current inputs; re-running the pipeline gives the stored results.
std::vector<std::string> CheckEmitGate(const StoredSession& stored, const PipelineInputs& inputs);

/// `pbd emit`: the robot commands file (docs/sessions.md "Commands"). Throws InputError listing
/// CheckEmitGate's reasons when the session may not be emitted.
/// The robot block carries the plan the operator accepted: one of the session's robots
/// (docs/sessions.md "Robots"). `hand` picks it by its hand (as the session names it, or the
/// model's name); empty: the session's only robot, none when it has no robots. A hand the session
/// was not analysed with, or a choice among several robots left open, is refused: a plan nobody
/// reviewed is never emitted. With a robot the commands file carries the "robot" block and the
/// trajectory is also written as CSV next to it (`out` with the extension ".csv"); an infeasible
/// plan is refused with its reason and nothing is written.
void EmitCommands(const std::filesystem::path& session_path, const std::filesystem::path& out,
                  const std::string& hand = "");

/// The translator on a session (`pbd plan`): its results as they stand (stale results are used as
/// they are; the caller says so). Throws InputError for a session or robot that cannot be read.
TaskTranslation TranslateSession(const std::filesystem::path& session_path, const RobotSystem& robot,
                                 const TranslationParams& params = {});

/// The commands of a session (no gate check; EmitCommands checks): per subtask approach (the hand
/// pose at the grasp frame), grasp (the label in force and its virtual fingers), move (the object's
/// poses through the manipulation, to its release pose), release; then depart (the last frame).
CommandsFile MakeCommandsFile(const StoredSession& stored, const PipelineInputs& inputs);

/// What changed from `before` to `after`, one line each ("subtask 2: grasp frame 14 → 16", ...).
std::vector<std::string> DiffSessions(const Session& before, const Session& after);

}  // namespace pbd
