#include "app/workflow_commands.h"

#include "app/translator_commands.h"

#include <algorithm>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/grasp_taxonomy.h"
#include "io/file_util.h"
#include "io/session_json.h"
#include "render/renderer.h"
#include "sessions/batch.h"
#include "sessions/review.h"
#include "sessions/snapshot.h"
#include "sessions/workflow.h"

namespace pbd::app {

struct WorkflowCommands {
  CLI::App* analyze = nullptr;
  std::string analyze_recording, analyze_out;
  bool analyze_overwrite = false;
  double contact_tolerance_cm = 1.0;
  bool no_adjust = false;
  std::vector<std::string> analyze_robots;
  std::string analyze_robot_arm = "puma560", analyze_arm_base, analyze_mount;

  CLI::App* refresh = nullptr;
  std::string refresh_session;
  std::vector<std::string> refresh_robots;
  std::string refresh_robot_arm = "puma560", refresh_arm_base, refresh_mount;
  bool refresh_no_robots = false;

  CLI::App* review = nullptr;
  std::string review_session, review_out, review_renderer = "egl";
  int review_scale = 1;
  bool review_no_video = false;
  std::vector<std::string> review_robots, batch_robots;
  std::string review_robot_arm = "puma560", batch_robot_arm = "puma560";

  CLI::App* override_cmd = nullptr;
  std::string override_session, override_from, override_breakpoints;
  std::vector<std::string> set_grasp, set_ungrasp, set_label, set_object, clear_label, clear_object;
  std::vector<int> remove_subtask;
  std::vector<std::string> insert_subtask;
  bool clear_breakpoints = false;

  CLI::App* accept = nullptr;
  CLI::App* reject = nullptr;
  std::string decide_session, decide_by, decide_comment;
  int decide_subtask = 0;

  CLI::App* emit = nullptr;
  std::string emit_session, emit_out, emit_hand;

  CLI::App* diff = nullptr;
  std::string diff_a, diff_b;

  CLI::App* snapshot = nullptr;
  std::string snapshot_session, snapshot_goldens, snapshot_failures, snapshot_renderer = "egl";
  bool snapshot_update = false;
  int snapshot_tolerance = 8;
  double snapshot_fraction = 0.005;

  CLI::App* batch = nullptr;
  std::vector<std::string> batch_inputs;
  std::string batch_out, batch_shard, batch_renderer = "egl";
  int batch_jobs = 1;
};

namespace {

// "2=17" → (2, "17"). Throws InputError naming the option.
std::pair<int, std::string> SplitAssignment(const std::string& text, const std::string& option) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError(option + " '" + text + "': expected SUBTASK=VALUE, e.g. 2=17");
  }
  const std::string lhs = text.substr(0, eq);
  size_t used = 0;
  int subtask = 0;
  try {
    subtask = std::stoi(lhs, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != lhs.size() || subtask < 1) {
    throw InputError(option + " '" + text + "': expected a subtask number ≥ 1 before '='");
  }
  return {subtask, text.substr(eq + 1)};
}

int ParseFrame(const std::string& text, const std::string& option) {
  size_t used = 0;
  int v = -1;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < 0) throw InputError(option + ": expected a frame number ≥ 0, got '" + text + "'");
  return v;
}

std::vector<int> ParseFrameList(const std::string& text, const std::string& option) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(ParseFrame(item, option));
  return out;
}

OverrideEdit::Subtask& EditFor(OverrideEdit* edit, int subtask) {
  for (OverrideEdit::Subtask& s : edit->subtasks) {
    if (s.subtask == subtask) return s;
  }
  OverrideEdit::Subtask s;
  s.subtask = subtask;
  edit->subtasks.push_back(s);
  return edit->subtasks.back();
}

// The edit the command line asks for; breakpoint edits start from the breakpoints in force.
OverrideEdit MakeEdit(const WorkflowCommands& c) {
  OverrideEdit edit;
  if (!c.override_from.empty()) edit = ParseOverridesJson(ReadFileBytes(c.override_from), c.override_from);
  const bool frame_edits = !c.set_grasp.empty() || !c.set_ungrasp.empty() || !c.remove_subtask.empty() ||
                           !c.insert_subtask.empty();
  if (c.clear_breakpoints) edit.breakpoints = std::optional<std::vector<int>>();
  if (!c.override_breakpoints.empty()) edit.breakpoints = ParseFrameList(c.override_breakpoints, "--breakpoints");
  if (frame_edits) {
    const Session current = LoadSession(c.override_session).session;
    std::vector<int> bps;
    if (edit.breakpoints && *edit.breakpoints) {
      bps = **edit.breakpoints;
    } else {
      for (const Breakpoint& b : current.results.breakpoints) bps.push_back(b.frame);
    }
    // (grasp, ungrasp, the subtask's number before the edit; 0 for an inserted one)
    struct Pair {
      int g, u, before;
    };
    std::vector<Pair> pairs;
    for (size_t i = 0; i + 1 < bps.size(); i += 2) pairs.push_back({bps[i], bps[i + 1], static_cast<int>(i / 2) + 1});
    const int n = static_cast<int>(pairs.size());
    auto check = [&](int subtask, const std::string& option) {
      if (subtask > n) {
        throw InputError(option + ": subtask " + std::to_string(subtask) + " does not exist (the session has " +
                         std::to_string(n) + ")");
      }
    };
    for (const std::string& a : c.set_grasp) {
      const auto [subtask, value] = SplitAssignment(a, "--grasp");
      check(subtask, "--grasp");
      pairs[subtask - 1].g = ParseFrame(value, "--grasp");
    }
    for (const std::string& a : c.set_ungrasp) {
      const auto [subtask, value] = SplitAssignment(a, "--ungrasp");
      check(subtask, "--ungrasp");
      pairs[subtask - 1].u = ParseFrame(value, "--ungrasp");
    }
    std::vector<int> remove = c.remove_subtask;
    std::sort(remove.rbegin(), remove.rend());
    remove.erase(std::unique(remove.begin(), remove.end()), remove.end());
    for (int subtask : remove) {
      check(subtask, "--remove-subtask");
      pairs.erase(pairs.begin() + (subtask - 1));
    }
    for (const std::string& text : c.insert_subtask) {
      const std::vector<int> gu = ParseFrameList(text, "--insert-subtask");
      if (gu.size() != 2) throw InputError("--insert-subtask '" + text + "': expected GRASP,UNGRASP frames");
      pairs.push_back({gu[0], gu[1], 0});
    }
    // Subtasks stay in time order; their per-subtask overrides follow them to their new numbers.
    std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.g < b.g; });
    bps.clear();
    for (const Pair& p : pairs) {
      bps.push_back(p.g);
      bps.push_back(p.u);
    }
    edit.breakpoints = bps;
    const int renumbered = std::max(n, static_cast<int>(pairs.size()));
    for (int j = 1; j <= renumbered; ++j) {
      const int before = j <= static_cast<int>(pairs.size()) ? pairs[j - 1].before : 0;
      if (before == j) continue;  // same subtask, same number: its overrides stay as they are
      const SubtaskOverride* old = before > 0 ? FindSubtaskOverride(current.overrides, before) : nullptr;
      OverrideEdit::Subtask& e = EditFor(&edit, j);
      e.grasp_label = old != nullptr ? old->grasp_label : std::optional<GraspType>();
      e.grasped_object = old != nullptr ? old->grasped_object : std::optional<std::string>();
    }
  }
  for (const std::string& a : c.set_label) {
    const auto [subtask, value] = SplitAssignment(a, "--label");
    EditFor(&edit, subtask).grasp_label = ParseGraspType(value, "--label");
  }
  for (const std::string& a : c.set_object) {
    const auto [subtask, value] = SplitAssignment(a, "--object");
    EditFor(&edit, subtask).grasped_object = value;
  }
  for (const std::string& s : c.clear_label) EditFor(&edit, ParseFrame(s, "--clear-label")).grasp_label = std::optional<GraspType>();
  for (const std::string& s : c.clear_object) {
    EditFor(&edit, ParseFrame(s, "--clear-object")).grasped_object = std::optional<std::string>();
  }
  return edit;
}

void PrintChanges(const ChangeReport& report) {
  auto list = [](const std::vector<int>& v) {
    std::string s;
    for (int i : v) s += (s.empty() ? "" : ",") + std::to_string(i);
    return s.empty() ? std::string("none") : s;
  };
  std::cout << "re-ran subtasks: " << list(report.run.recomputed) << "; reused: " << list(report.run.reused) << "\n";
  for (const auto& [hand, run] : report.robots) {
    std::cout << "robot " << hand << ": mapped again: " << list(run.remapped) << "; reused: " << list(run.reused)
              << (run.replanned ? "; planned again" : "; plan reused") << "\n";
  }
  if (report.changes.empty()) std::cout << "no change in the results\n";
  for (const std::string& line : report.changes) std::cout << "  " << line << "\n";
}

}  // namespace

std::shared_ptr<WorkflowCommands> AddWorkflowCommands(CLI::App* app) {
  auto c = std::make_shared<WorkflowCommands>();

  c->analyze = app->add_subcommand(
      "analyze", "Analyse a recording into a session file: profiles, segmentation, grasp recognition per subtask.");
  c->analyze->add_option("recording", c->analyze_recording, "Recording (.json pbd-recording)")->required();
  c->analyze->add_option("-o,--out", c->analyze_out, "Session file to write (session.json)")->required();
  c->analyze->add_flag("--overwrite", c->analyze_overwrite, "Replace an existing session (its overrides are lost)");
  c->analyze->add_option("--contact-tolerance", c->contact_tolerance_cm, "Contact tolerance in cm (Kang §6.3.3)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->analyze->add_flag("--no-adjust", c->no_adjust, "Skip the hand-pose adjustment of Kang §6.3.1 Pass 2");
  const auto add_robot_options = [](CLI::App* cmd, std::vector<std::string>* hands, std::string* arm, std::string* base,
                                    std::string* mount) {
    cmd->add_option("--robot", *hands,
                    "Map the task onto these robot hands and keep the mappings and plans in the session (bundled names "
                    "or robot files; comma-separated)")
        ->delimiter(',');
    cmd->add_option("--robot-arm", *arm, "Arm for --robot (robot file or bundled name)")->capture_default_str();
    cmd->add_option("--arm-base", *base, "Arm base position x,y,z in W (m) for --robot; default: placed automatically");
    cmd->add_option("--mount", *mount, "Hand mount for --robot: wrist, back or thumb-side (default: the first that serves)");
  };
  add_robot_options(c->analyze, &c->analyze_robots, &c->analyze_robot_arm, &c->analyze_arm_base, &c->analyze_mount);

  c->refresh = app->add_subcommand(
      "refresh", "Re-run a session's analysis against its recording and overrides (after a hand edit or a new pbd).");
  c->refresh->add_option("session", c->refresh_session, "Session file")->required();
  add_robot_options(c->refresh, &c->refresh_robots, &c->refresh_robot_arm, &c->refresh_arm_base, &c->refresh_mount);
  c->refresh->add_flag("--no-robots", c->refresh_no_robots, "Remove the session's robots");

  c->review = app->add_subcommand("review", "Write the review report of a session: index.html and its images.");
  c->review->add_option("session", c->review_session, "Session file")->required();
  c->review->add_option("-o,--out", c->review_out, "Report folder to write")->required();
  c->review->add_option("--renderer", c->review_renderer, "egl (default) or embree")->capture_default_str();
  c->review->add_option("--scale", c->review_scale, "Image scale for high-DPI screens (1 or 2)")
      ->capture_default_str()
      ->check(CLI::Range(1, 3));
  c->review->add_flag("--no-video", c->review_no_video, "Skip the replay video (replay.webm)");
  c->review->add_option("--robot", c->review_robots,
                        "Also map the task onto these robot hands (bundled names or robot files; comma-separated)")
      ->delimiter(',');
  c->review->add_option("--robot-arm", c->review_robot_arm, "Arm for --robot")->capture_default_str();

  c->override_cmd = app->add_subcommand(
      "override", "Change breakpoints, grasp labels or grasped objects of a session, re-run what they affect.");
  c->override_cmd->add_option("session", c->override_session, "Session file")->required();
  c->override_cmd->add_option("--from", c->override_from, "Overrides file (as the report's editor exports it)");
  c->override_cmd->add_option("--breakpoints", c->override_breakpoints, "All breakpoints: g1,u1,g2,u2,... (frames)");
  c->override_cmd->add_flag("--clear-breakpoints", c->clear_breakpoints, "Back to the computed breakpoints");
  c->override_cmd->add_option("--grasp", c->set_grasp, "Grasp frame of a subtask: SUBTASK=FRAME");
  c->override_cmd->add_option("--ungrasp", c->set_ungrasp, "Ungrasp frame of a subtask: SUBTASK=FRAME");
  c->override_cmd->add_option("--remove-subtask", c->remove_subtask, "Remove a subtask (its two breakpoints)");
  c->override_cmd->add_option("--insert-subtask", c->insert_subtask, "Insert a subtask: GRASP,UNGRASP frames");
  std::string labels;
  for (GraspType t : AllGraspTypes()) labels += (labels.empty() ? "" : ", ") + std::string(GraspTypeId(t));
  c->override_cmd->add_option("--label", c->set_label, "Grasp label of a subtask: SUBTASK=TYPE (" + labels + ")");
  c->override_cmd->add_option("--object", c->set_object, "Grasped object of a subtask: SUBTASK=OBJECT_ID");
  c->override_cmd->add_option("--clear-label", c->clear_label, "Back to the recognised label: SUBTASK");
  c->override_cmd->add_option("--clear-object", c->clear_object, "Back to the §6.5.1 object: SUBTASK");

  c->accept = app->add_subcommand("accept", "Accept a session (or one subtask) as reviewed: required by 'pbd emit'.");
  c->reject = app->add_subcommand("reject", "Reject a session (or one subtask): 'pbd emit' refuses it.");
  for (CLI::App* cmd : {c->accept, c->reject}) {
    cmd->add_option("session", c->decide_session, "Session file")->required();
    cmd->add_option("--by", c->decide_by, "Who decides (name)")->required();
    cmd->add_option("--comment", c->decide_comment, "A note");
    cmd->add_option("--subtask", c->decide_subtask, "Only this subtask (1-based)")->check(CLI::PositiveNumber);
  }

  c->emit = app->add_subcommand(
      "emit", "Write the robot commands of an accepted, fresh session (refused otherwise, with the reasons).");
  c->emit->add_option("session", c->emit_session, "Session file")->required();
  c->emit->add_option("-o,--out", c->emit_out, "Commands file to write (commands.json)")->required();
  c->emit->add_option("--hand", c->emit_hand,
                      "Which of the session's robots (by its hand) gives the robot block; default: the only one. "
                      "The trajectory also goes to <out>.csv");

  c->diff = app->add_subcommand(
      "diff", "What changed between two versions of a session (default: the previous version, <session>.bak).");
  c->diff->add_option("session", c->diff_a, "Session file (the newer)")->required();
  c->diff->add_option("other", c->diff_b, "The older session (default: <session>.bak)");

  c->snapshot = app->add_subcommand(
      "snapshot", "Render a session's review views and compare them with golden images (exit 1 on a difference).");
  c->snapshot->add_option("session", c->snapshot_session, "Session file")->required();
  c->snapshot->add_option("--goldens", c->snapshot_goldens, "Folder of golden PNGs")->required();
  c->snapshot->add_flag("--update", c->snapshot_update, "Write the rendered images as the new goldens");
  c->snapshot->add_option("--tolerance", c->snapshot_tolerance, "Per-channel tolerance (0-255)")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  c->snapshot->add_option("--max-fraction", c->snapshot_fraction, "Largest accepted fraction of differing pixels")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  c->snapshot->add_option("--failures", c->snapshot_failures, "Where actual and diff images go (default <goldens>/failures)");
  c->snapshot->add_option("--renderer", c->snapshot_renderer, "egl (default) or embree")->capture_default_str();

  c->batch = app->add_subcommand(
      "batch", "Analyse and review many recordings or sessions: one report each and an index page comparing them.");
  c->batch->add_option("inputs", c->batch_inputs, "Recordings (.json) or sessions (*.session.json / session.json)")
      ->required();
  c->batch->add_option("-o,--out", c->batch_out, "Output folder")->required();
  c->batch->add_option("--jobs", c->batch_jobs, "Parallel jobs")->capture_default_str()->check(CLI::Range(1, 64));
  c->batch->add_option("--shard", c->batch_shard, "Only shard k of n (k/n, 1-based), for a job array");
  c->batch->add_option("--renderer", c->batch_renderer, "egl (default) or embree")->capture_default_str();
  c->batch->add_option("--robots", c->batch_robots,
                       "Map every item onto these robot hands (comma-separated) and compare them in the index")
      ->delimiter(',');
  c->batch->add_option("--robot-arm", c->batch_robot_arm, "Arm for --robots")->capture_default_str();
  return c;
}

int RunWorkflowCommand(const WorkflowCommands& c) {
  if (c.analyze->parsed()) {
    AnalyzeOptions options;
    options.overwrite = c.analyze_overwrite;
    options.params.contact_tolerance = c.contact_tolerance_cm / 100.0;
    options.params.adjust_hand_pose = !c.no_adjust;
    options.robots = MakeRobotTargets(c.analyze_robots, c.analyze_robot_arm, c.analyze_arm_base, c.analyze_mount);
    const StoredSession s = AnalyzeRecording(c.analyze_recording, c.analyze_out, options);
    std::cout << "wrote " << c.analyze_out << ": " << s.session.results.subtasks.size() << " subtasks\n";
    for (const SubtaskResult& r : s.session.results.subtasks) {
      std::cout << "  subtask " << r.subtask << ": frames " << r.grasp_frame << "–" << r.ungrasp_frame << ", "
                << (r.object.id.empty() ? "no object" : r.object.id) << ", " << GraspLabelName(r.label)
                << (r.grasp ? " " + r.grasp->best.notation : std::string()) << "\n";
    }
    for (const TaskTranslation& t : s.session.results.robots) {
      std::cout << "  robot " << t.arm_name << " + " << t.hand_name << ": "
                << (t.plan.feasible ? "feasible, " + std::to_string(t.plan.points.size()) + " states" : "infeasible: " + t.plan.reason)
                << "\n";
    }
    return 0;
  }
  if (c.refresh->parsed()) {
    std::optional<std::vector<RobotTarget>> robots;
    if (c.refresh_no_robots && !c.refresh_robots.empty()) throw InputError("--no-robots and --robot: give one of them");
    if (c.refresh_no_robots) robots = std::vector<RobotTarget>();
    if (!c.refresh_robots.empty()) {
      robots = MakeRobotTargets(c.refresh_robots, c.refresh_robot_arm, c.refresh_arm_base, c.refresh_mount);
    }
    PrintChanges(RefreshSession(c.refresh_session, robots));
    std::cout << "wrote " << c.refresh_session << "\n";
    return 0;
  }
  if (c.review->parsed()) {
    ReviewOptions options;
    options.renderer = render::ParseRendererKind(c.review_renderer);
    options.scale = c.review_scale;
    options.video = !c.review_no_video;
    options.robots = c.review_robots;
    options.robot_arm = c.review_robot_arm;
    const ReviewResult r = WriteReviewReport(c.review_session, c.review_out, options);
    std::cout << "wrote " << r.index.string() << " (" << r.images.size() << " images"
              << (r.video_frames > 0 ? ", a " + std::to_string(r.video_frames) + "-frame replay" : std::string()) << ")\n";
    return 0;
  }
  if (c.override_cmd->parsed()) {
    const OverrideEdit edit = MakeEdit(c);
    PrintChanges(ApplyOverrides(c.override_session, edit));
    std::cout << "wrote " << c.override_session << "\n";
    return 0;
  }
  if (c.accept->parsed() || c.reject->parsed()) {
    const AcceptanceState state = c.accept->parsed() ? AcceptanceState::kAccepted : AcceptanceState::kRejected;
    DecideSession(c.decide_session, state, c.decide_subtask, c.decide_by, c.decide_comment);
    std::cout << (c.decide_subtask ? "subtask " + std::to_string(c.decide_subtask) : std::string("task")) << " "
              << AcceptanceStateName(state) << " by " << c.decide_by << "; wrote " << c.decide_session << "\n";
    return 0;
  }
  if (c.emit->parsed()) {
    EmitCommands(c.emit_session, c.emit_out, c.emit_hand);
    std::cout << "wrote " << c.emit_out << "\n";
    return 0;
  }
  if (c.diff->parsed()) {
    const std::string older = c.diff_b.empty() ? c.diff_a + ".bak" : c.diff_b;
    const std::vector<std::string> d = DiffSessions(LoadSession(older).session, LoadSession(c.diff_a).session);
    if (d.empty()) std::cout << "no differences\n";
    for (const std::string& line : d) std::cout << line << "\n";
    return 0;
  }
  if (c.snapshot->parsed()) {
    SnapshotOptions options;
    options.review.renderer = render::ParseRendererKind(c.snapshot_renderer);
    options.compare.channel_tolerance = c.snapshot_tolerance;
    options.compare.max_differing_fraction = c.snapshot_fraction;
    options.update = c.snapshot_update;
    options.failure_dir = c.snapshot_failures;
    const SnapshotReport r = RunSnapshot(c.snapshot_session, c.snapshot_goldens, options);
    for (const SnapshotItem& item : r.items) {
      std::cout << (item.result.matches ? "ok   " : "DIFF ") << item.name << ": " << item.result.message;
      if (!item.result.diff_path.empty()) std::cout << " (diff " << item.result.diff_path.string() << ")";
      std::cout << "\n";
    }
    std::cout << r.items.size() << " views, " << r.failures << " differ\n";
    return r.failures == 0 ? 0 : 1;
  }
  if (c.batch->parsed()) {
    BatchOptions options;
    options.jobs = c.batch_jobs;
    options.renderer = render::ParseRendererKind(c.batch_renderer);
    options.robots = c.batch_robots;
    options.robot_arm = c.batch_robot_arm;
    if (!c.batch_shard.empty()) options.shard = ParseShard(c.batch_shard);
    std::vector<std::filesystem::path> inputs(c.batch_inputs.begin(), c.batch_inputs.end());
    const BatchResult r = RunBatch(inputs, c.batch_out, options, &std::cerr);
    std::cout << "wrote " << r.index.string() << ": " << r.done << " done, " << r.skipped << " up to date, "
              << r.failed << " failed\n";
    return r.failed == 0 ? 0 : 1;
  }
  return -1;
}

}  // namespace pbd::app
