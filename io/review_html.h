#pragma once
// The review report page (docs/sessions.md "Report"): one self-contained index.html that works from
// file:// with no network — inline CSS and script, images beside it — with the override editor
// that exports an overrides file for `pbd override --from`. Every string from a session or a
// recording is untrusted and reaches the page only through HtmlEscape (text and attributes) or
// EscapeScriptJson (the editor's data).

#include <string>
#include <utility>
#include <vector>

namespace pbd {

/// &, <, >, " and ' as entities; control characters other than tab and newline as U+FFFD.
std::string HtmlEscape(const std::string& text);

/// `json` made safe inside <script type="application/json">: "<" → "\u003c", so neither
/// "</script>" nor "<!--" can end or change the element.
std::string EscapeScriptJson(const std::string& json);

struct ReviewImage {
  std::string file;     ///< relative to index.html
  std::string alt;
  std::string caption;
  int width = 0;        ///< display size, CSS pixels (0: natural)
};

/// A key–value line of a summary.
using ReviewFact = std::pair<std::string, std::string>;

/// Severity of a "look here first" item.
enum class ReviewFlagLevel { kInfo, kWarning, kAlert };

struct ReviewFlag {
  ReviewFlagLevel level = ReviewFlagLevel::kWarning;
  std::string text;
  std::string anchor;  ///< id of the section it points at ("subtask-2"); empty: none
};

struct ReviewSubtaskSection {
  int subtask = 1;
  std::string heading;             ///< e.g. "Subtask 1 — cylindrical power grasp of cylinder_1"
  std::vector<ReviewFact> facts;
  std::vector<ReviewFlag> flags;
  std::vector<ReviewImage> images;
  std::string printout;            ///< the recognition printout (monospace)
  std::string video;               ///< a video file relative to index.html (empty: none)
  // The editor's current values.
  int grasp_frame = 0;
  int ungrasp_frame = 0;
  std::string label;               ///< GraspTypeId in force
  /// The label set as this subtask would take it (an N-fingered precision label with its N
  /// fingers in contact, e.g. "FOUR-FINGERED PRISMATIC GRASP"); empty: ReviewPage::labels.
  std::vector<std::pair<std::string, std::string>> label_names;
  bool label_overridden = false;
  std::string object;              ///< grasped object id
};

/// The translator's results for one robot (Kang §7–8): its plan facts, the execution snapshots
/// and video (Fig. 90).
struct ReviewRobotSection {
  std::string id;                  ///< anchor, e.g. "robot-parallel_jaw_gripper"
  std::string title;               ///< e.g. "puma560 + parallel_jaw_gripper"
  std::vector<ReviewFact> facts;
  std::vector<ReviewImage> images;
  std::string video;               ///< relative to index.html (empty: none)
  std::string video_caption;
};

struct ReviewPage {
  std::string title;               ///< the recording's name
  std::string session_file;        ///< the session's file name (for the editor's hint)
  std::string generator;           ///< "pbd 0.1.0"
  std::vector<ReviewFact> summary;
  std::string status;              ///< e.g. "accepted by ana on 2026-12-12T09:41:07Z"
  ReviewFlagLevel status_level = ReviewFlagLevel::kInfo;
  std::vector<ReviewFlag> flags;   ///< where to look first, most important first
  std::vector<ReviewImage> overview;  ///< profiles, table, diagram, review screen
  std::string video;               ///< the demonstration's replay, relative to index.html (empty: none)
  std::string video_caption;
  std::vector<std::string> table_header;              ///< the Tables 1–2 classification
  std::vector<std::vector<std::string>> table_rows;
  std::vector<ReviewSubtaskSection> subtasks;
  std::vector<ReviewRobotSection> robots;  ///< after the subtasks, one per robot planned
  // For the editor.
  int num_frames = 0;
  std::string base_digest;         ///< results digest the editor's export is bound to
  /// The label set the operator may choose from (GraspTypeId, display name); a subtask's own
  /// names (ReviewSubtaskSection::label_names) take their place in its row when set.
  std::vector<std::pair<std::string, std::string>> labels;
  std::vector<std::string> objects;                          ///< object ids of the recording
};

/// The page as HTML5 text (deterministic).
std::string WriteReviewHtml(const ReviewPage& page);

}  // namespace pbd

namespace pbd {

/// One row of the batch index page: a session and its per-subtask outcome.
struct BatchIndexRow {
  std::string name;                  ///< recording / session name
  std::string report;                ///< link to its index.html, relative to the index page
  std::string status;                ///< "done", "up to date", "failed: <reason>"
  bool failed = false;
  std::vector<std::string> subtasks; ///< one cell per subtask, e.g. "cylindrical power {(0)(1)(2345)}"
  std::string acceptance;
  /// (robot, outcome) per robot planned (`batch --robots`): e.g. ("puma560 + utah_mit_hand",
  /// "feasible, 7.7 s"); one column per robot, in first-seen order.
  std::vector<std::pair<std::string, std::string>> robots;
};

/// The batch index page (deterministic; rows in the given order).
std::string WriteBatchIndexHtml(const std::string& title, const std::vector<BatchIndexRow>& rows);

}  // namespace pbd
