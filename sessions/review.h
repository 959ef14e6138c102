#pragma once
// `pbd review`: the review report of a session (docs/sessions.md "Report") — a self-contained
// folder (index.html + PNG images) that opens from file:// with no network: the motion profiles
// with breakpoints and phase bands, the frame classification, the task's state diagram, a composed
// review screen, and per subtask the grasp frame in 3-D with its contact web, the recognition
// printout, key frames of the demonstration, confidence flags that say where to look first, and an
// override editor that exports an overrides file for `pbd override --from`.

#include <filesystem>
#include <string>
#include <vector>

#include "core/session.h"
#include "render/renderer.h"
#include "sessions/pipeline.h"

namespace pbd {

struct ReviewOptions {
  render::RendererKind renderer = render::RendererKind::kEgl;
  int scale = 1;  ///< image scale for high-DPI screens (1..3)
  /// Also write replay.webm: the demonstration (hand and objects, with the analysed object motion)
  /// at `video_fps`, in real time, from one fixed camera framing the whole task.
  bool video = true;
  double video_fps = 15;
  /// Robot hands (bundled names or robot files) to map the task onto, each on `robot_arm`
  /// (Kang §7; docs/translator.md): per robot the page summarises the plan, each subtask shows
  /// the human grasp beside the robot's, and robot_<hand>/ holds plan.json and the views.
  std::vector<std::string> robots;
  std::string robot_arm = "puma560";
};

struct ReviewResult {
  std::filesystem::path index;                 ///< <out>/index.html
  std::vector<std::filesystem::path> images;   ///< every image written
  std::filesystem::path video;                 ///< replay.webm, when written
  int video_frames = 0;
  bool stale = false;                          ///< the session's results do not match its inputs
  /// Per robot of ReviewOptions::robots, in order: its folder's plan.json.
  std::vector<std::filesystem::path> robot_plans;
};

/// Writes the report of the session at `session_path` into `out_dir` (created; existing report
/// files replaced). A stale session (recording, overrides or pbd changed since its results) is
/// reported as such, from its inputs re-run in memory (the session file is not changed). Throws
/// InputError for a bad session or recording, RendererUnavailable when neither drawing path works.
ReviewResult WriteReviewReport(const std::filesystem::path& session_path, const std::filesystem::path& out_dir,
                               const ReviewOptions& options);

/// The report's one-line summary of a subtask's range analysis (docs/task-analysis.md "In the
/// pipeline"): how many frames were refined, the fit RMS, how far the range data moved the first
/// approximation, the deepest penetration of a stationary object.
std::string FormatRangeAnalysis(const RangeAnalysis& range);

/// The contact-web view of one subtask (Kang §5.4.1): the grasped object (untextured, light), the
/// contact web of its recognition (sessions/contact_web_scene.h) and the hand — at the recognition
/// frame, in its adjusted pose — as its bone axes, so the contacts are not hidden. Empty without a
/// recognised grasp. `demo` should carry the object motion (MakeDemonstrationWithObjectMotion).
render::Scene MakeContactWebScene(const Demonstration& demo, const SubtaskResult& subtask,
                                  const std::vector<LoadedObject>& objects);

/// The object motion of one subtask (Kang §6.3.2; the tracked-object views of Figs. 63 and 85):
/// its object at `count` frames evenly spaced from the grasp to the ungrasp frame, shaded from a
/// light to a deep blue as time goes on, the path of its bounding-box centre over every frame
/// between as a line (dots at the frames shown), and the other objects at the grasp frame in light grey. The frames
/// shown go to `frames`. Empty when the subtask grasps no object of `objects`. `demo` should carry
/// the object motion (MakeDemonstrationWithObjectMotion). PBD_DEMAND: count ≥ 2.
render::Scene MakeObjectMotionScene(const Demonstration& demo, const SubtaskResult& subtask,
                                    const std::vector<LoadedObject>& objects, int count, std::vector<int>* frames);

/// The demonstration with every object's pose filled in at every frame from the results: tracked
/// poses kept; otherwise the pose before the task, carried with the hand from each grasp to its
/// ungrasp (Kang §6.3.2) and left at the release pose after it.
Demonstration MakeDemonstrationWithObjectMotion(const Demonstration& demo, const SessionResults& results);

}  // namespace pbd
