#include "sessions/workflow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <system_error>

#include "core/error.h"
#include "io/commands_json.h"
#include "io/content_hash.h"
#include "io/file_util.h"
#include "io/model_reference.h"
#include "io/session_json.h"

namespace pbd {
namespace {

std::string SessionSource(const std::filesystem::path& path) { return path.filename().string(); }

std::filesystem::path SessionDir(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.parent_path();
  return dir.empty() ? std::filesystem::path(".") : dir;
}

std::string FrameText(int f) { return std::to_string(f); }

std::string Arrow(const std::string& a, const std::string& b) { return a + " → " + b; }

std::string LabelText(const GraspLabel& label) { return GraspLabelName(label); }

// Applies `edit` to `overrides` (validated later by the pipeline run).
SessionOverrides MergeEdit(const SessionOverrides& base, const OverrideEdit& edit) {
  SessionOverrides o = base;
  if (edit.breakpoints) o.breakpoints = *edit.breakpoints;
  for (const OverrideEdit::Subtask& e : edit.subtasks) {
    auto it = std::find_if(o.subtasks.begin(), o.subtasks.end(),
                           [&](const SubtaskOverride& s) { return s.subtask == e.subtask; });
    if (it == o.subtasks.end()) {
      SubtaskOverride s;
      s.subtask = e.subtask;
      o.subtasks.push_back(s);
      it = o.subtasks.end() - 1;
    }
    if (e.grasp_label) it->grasp_label = *e.grasp_label;
    if (e.grasped_object) it->grasped_object = *e.grasped_object;
  }
  o.subtasks.erase(std::remove_if(o.subtasks.begin(), o.subtasks.end(),
                                  [](const SubtaskOverride& s) { return !s.grasp_label && !s.grasped_object; }),
                   o.subtasks.end());
  std::sort(o.subtasks.begin(), o.subtasks.end(),
            [](const SubtaskOverride& a, const SubtaskOverride& b) { return a.subtask < b.subtask; });
  return o;
}

// The results digest with the robots: their targets and file digests (CalcSessionDigest).
std::string CombineDigest(const std::string& human_digest, const std::vector<RobotTarget>& robots,
                          const std::vector<std::string>& robot_digests) {
  if (robots.empty()) return human_digest;  // version 1's digest: a migrated session stays fresh
  std::string key = human_digest + "|robots|" + CanonicalRobotTargetsJson(robots);
  for (const std::string& d : robot_digests) key += "|" + d;
  return CalcContentHash(key);
}

// Re-runs everything over the session (its overrides, parameters and robots), reusing what is
// unchanged, and stores the new results.
void Rerun(const PipelineInputs& inputs, StoredSession* stored, ChangeReport* report) {
  Session& session = stored->session;
  SessionResults results = ComputeSessionResults(*stored, inputs, &session.results, report);
  session.results = std::move(results);
  session.recording.content_hash = inputs.content_hash;
  session.recording.frames = static_cast<int>(inputs.demo.frames.size());
  session.provenance.pbd_version = PbdVersion();
}

}  // namespace

RobotSystemOptions ResolveSessionRobot(const StoredSession& stored, std::size_t i) {
  return ResolveRobotTarget(stored.session.robots.at(i), SessionDir(stored.path), SessionSource(stored.path),
                            "robots[" + std::to_string(i) + "]");
}

std::string CalcSessionDigest(const StoredSession& stored, const PipelineInputs& inputs) {
  const Session& s = stored.session;
  const std::string human = CalcResultsDigest(inputs.content_hash, s.overrides, s.provenance.params, PbdVersion());
  std::vector<std::string> digests;
  for (std::size_t i = 0; i < s.robots.size(); ++i) digests.push_back(CalcRobotDigest(s.robots[i], ResolveSessionRobot(stored, i)));
  return CombineDigest(human, s.robots, digests);
}

SessionResults ComputeSessionResults(const StoredSession& stored, const PipelineInputs& inputs,
                                     const SessionResults* previous, ChangeReport* report) {
  const Session& s = stored.session;
  PipelineRunReport run;
  SessionResults r = RunPipeline(inputs, s.overrides, s.provenance.params, PbdVersion(), previous, &run);
  if (report != nullptr) {
    report->run = run;
    report->robots.clear();
  }
  if (s.robots.empty()) return r;
  const std::string human_digest = r.digest;
  // The translator plans from the results as a later reading of the session will hold them, so a
  // plan made now and one made from the saved file agree to the bit (io/session_json.h).
  const SessionResults planned_from = RoundTripSessionResults(r);
  std::vector<std::string> digests;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSystemOptions options = ResolveSessionRobot(stored, i);
    TranslationReuse reuse;
    reuse.robot_digest = CalcRobotDigest(s.robots[i], options);
    reuse.human_digest = human_digest;
    if (previous != nullptr) {
      for (const TaskTranslation& t : previous->robots) {
        if (t.robot_digest == reuse.robot_digest) reuse.previous = &t;
      }
    }
    const std::unique_ptr<RobotSystem> system = RobotSystem::Load(options);
    TranslationRunReport tr;
    r.robots.push_back(TranslateTask(*system, inputs, planned_from, {}, &reuse, &tr));
    if (report != nullptr) report->robots.emplace_back(system->hand_name(), tr);
    digests.push_back(reuse.robot_digest);
  }
  r.digest = CombineDigest(human_digest, s.robots, digests);
  return r;
}

StoredSession LoadSession(const std::filesystem::path& path) {
  StoredSession s;
  s.path = path;
  const std::string bytes = ReadFileBytes(path);
  s.file_hash = CalcContentHash(bytes);
  s.session = ParseSessionJson(bytes, SessionSource(path));
  return s;
}

void SaveSession(StoredSession* stored) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(stored->path, ec);
  if (exists) {
    const std::string now = CalcContentHash(ReadFileBytes(stored->path));
    if (stored->file_hash.empty() || now != stored->file_hash) {
      throw InputError(stored->path.string() + ": changed on disk since it was read (revision " +
                       std::to_string(stored->session.revision) + "); re-run the command");
    }
  }
  Session out = stored->session;
  out.revision += 1;
  const std::string text = WriteSessionJson(out);
  WriteFileAtomic(stored->path, text);
  stored->session = std::move(out);
  stored->file_hash = CalcContentHash(text);
}

std::string CurrentTimestamp() {
  std::time_t t = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH"); epoch != nullptr && *epoch != '\0') {
    char* end = nullptr;
    const long long v = std::strtoll(epoch, &end, 10);
    if (end != nullptr && *end == '\0' && v >= 0) t = static_cast<std::time_t>(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

PipelineInputs LoadSessionInputs(const StoredSession& stored) {
  const std::filesystem::path rec =
      ResolveSessionRecordingPath(SessionDir(stored.path), stored.session.recording.path, SessionSource(stored.path));
  return LoadPipelineInputs(rec);
}

StoredSession AnalyzeRecording(const std::filesystem::path& recording, const std::filesystem::path& session_path,
                               const AnalyzeOptions& options) {
  std::error_code ec;
  if (!options.overwrite && std::filesystem::exists(session_path, ec)) {
    throw InputError(session_path.string() +
                     ": a session already exists (its overrides and acceptance would be lost); use 'pbd refresh' to "
                     "re-run it, or --overwrite to start over");
  }
  StoredSession stored;
  stored.path = session_path;
  Session& s = stored.session;
  s.recording.path = MakeSessionRecordingPath(SessionDir(session_path), recording);
  const PipelineInputs inputs = LoadPipelineInputs(recording);
  s.recording.format = inputs.format;
  s.recording.name = inputs.demo.name;
  s.recording.frames = static_cast<int>(inputs.demo.frames.size());
  s.recording.duration_s = inputs.demo.frames.empty() ? 0.0 : inputs.demo.frames.back().t - inputs.demo.frames.front().t;
  s.provenance.created_at = CurrentTimestamp();
  s.provenance.params = options.params;
  s.robots = options.robots;
  Rerun(inputs, &stored, nullptr);
  if (std::filesystem::exists(session_path, ec)) stored.file_hash = CalcContentHash(ReadFileBytes(session_path));
  if (!session_path.parent_path().empty()) std::filesystem::create_directories(session_path.parent_path(), ec);
  SaveSession(&stored);
  return stored;
}

ChangeReport ApplyOverrides(const std::filesystem::path& session_path, const OverrideEdit& edit) {
  StoredSession stored = LoadSession(session_path);
  const Session before = stored.session;
  if (!edit.base_digest.empty() && edit.base_digest != before.results.digest) {
    throw InputError("overrides were made against other results (base_digest " + edit.base_digest +
                     ", the session's results are " + before.results.digest + "); review the session again");
  }
  stored.session.overrides = MergeEdit(before.overrides, edit);
  const PipelineInputs inputs = LoadSessionInputs(stored);
  ChangeReport report;
  Rerun(inputs, &stored, &report);  // throws for overrides that do not fit; nothing written
  report.changes = DiffSessions(before, stored.session);
  SaveSession(&stored);
  return report;
}

ChangeReport RefreshSession(const std::filesystem::path& session_path,
                            const std::optional<std::vector<RobotTarget>>& robots) {
  StoredSession stored = LoadSession(session_path);
  const Session before = stored.session;
  if (robots) stored.session.robots = *robots;
  const PipelineInputs inputs = LoadSessionInputs(stored);
  ChangeReport report;
  Rerun(inputs, &stored, &report);
  report.changes = DiffSessions(before, stored.session);
  SaveSession(&stored);
  return report;
}

std::string SubtaskDecisionDigest(const SubtaskResult& subtask) {
  return CalcContentHash(subtask.input_digest + "|" + GraspTypeId(subtask.label.type) + "|" +
                         std::to_string(subtask.label.n_fingers));
}

void DecideSession(const std::filesystem::path& session_path, AcceptanceState state, int subtask,
                   const std::string& by, const std::string& comment) {
  StoredSession stored = LoadSession(session_path);
  Session& s = stored.session;
  const PipelineInputs inputs = LoadSessionInputs(stored);
  if (inputs.content_hash != s.recording.content_hash || CalcSessionDigest(stored, inputs) != s.results.digest) {
    throw InputError(session_path.string() +
                     ": the results are stale (the recording, the overrides or pbd changed); run 'pbd refresh' and "
                     "review again before deciding");
  }
  if (by.empty()) throw InputError("--by: expected who decides (a name), got an empty string");
  Acceptance a;
  a.state = state;
  a.by = by;
  a.at = CurrentTimestamp();
  a.comment = comment;
  if (subtask == 0) {
    a.digest = s.results.digest;
    s.acceptance = a;
  } else {
    if (subtask < 1 || subtask > static_cast<int>(s.results.subtasks.size())) {
      throw InputError("--subtask " + std::to_string(subtask) + ": the session has " +
                       std::to_string(s.results.subtasks.size()) + " subtasks");
    }
    SubtaskResult& r = s.results.subtasks[subtask - 1];
    a.digest = SubtaskDecisionDigest(r);
    r.acceptance = a;
  }
  SaveSession(&stored);
}

std::vector<std::string> CheckEmitGate(const StoredSession& stored, const PipelineInputs& inputs) {
  std::vector<std::string> why;
  const Session& s = stored.session;
  if (s.acceptance.state != AcceptanceState::kAccepted) {
    why.push_back("the task is not accepted (state: " + std::string(AcceptanceStateName(s.acceptance.state)) +
                  "); run 'pbd accept' after reviewing it");
  } else if (s.acceptance.digest != s.results.digest) {
    why.push_back("the acceptance by " + s.acceptance.by + " was of other results; review and accept again");
  }
  for (const SubtaskResult& r : s.results.subtasks) {
    if (r.acceptance.state == AcceptanceState::kRejected && r.acceptance.digest == SubtaskDecisionDigest(r)) {
      why.push_back("subtask " + std::to_string(r.subtask) + " is rejected by " + r.acceptance.by);
    }
  }
  if (inputs.content_hash != s.recording.content_hash) {
    why.push_back("the recording changed since the analysis (" + s.recording.content_hash + " → " +
                  inputs.content_hash + "); run 'pbd refresh'");
  }
  const std::string digest = CalcSessionDigest(stored, inputs);
  if (digest != s.results.digest) {
    why.push_back("the results are stale: the overrides, the parameters, the robots or pbd changed after they were "
                  "computed; run 'pbd refresh'");
  } else {
    const SessionResults fresh = ComputeSessionResults(stored, inputs, nullptr);
    Session a = s;
    Session b = s;
    b.results = fresh;
    for (size_t i = 0; i < b.results.subtasks.size() && i < a.results.subtasks.size(); ++i) {
      b.results.subtasks[i].acceptance = a.results.subtasks[i].acceptance;
    }
    if (WriteSessionJson(a) != WriteSessionJson(b)) {
      why.push_back("the stored results differ from a fresh run on the same inputs (edited by hand?); run 'pbd refresh'");
    }
  }
  return why;
}

CommandsFile MakeCommandsFile(const StoredSession& stored, const PipelineInputs& inputs) {
  const Session& s = stored.session;
  const Demonstration& demo = inputs.demo;
  CommandsFile c;
  c.pbd_version = PbdVersion();
  c.session = stored.path.filename().string();
  c.session_revision = s.revision;
  c.results_digest = s.results.digest;
  c.recording_name = s.recording.name;
  c.recording_hash = s.recording.content_hash;
  c.accepted_by = s.acceptance.by;
  c.accepted_at = s.acceptance.at;
  for (const SubtaskResult& r : s.results.subtasks) {
    const Frame& fg = demo.frames[r.grasp_frame];
    const Frame& fu = demo.frames[r.ungrasp_frame];
    TaskCommand approach;
    approach.op = "approach";
    approach.frame = r.grasp_frame;
    approach.t = fg.t;
    approach.X_WH = fg.X_WH;
    approach.object = r.object.id;
    c.commands.push_back(approach);
    TaskCommand grasp;
    grasp.op = "grasp";
    grasp.frame = r.grasp_frame;
    grasp.t = fg.t;
    grasp.object = r.object.id;
    grasp.grasp_type = GraspTypeId(r.label.type);
    grasp.grasp_name = GraspLabelName(r.label);
    grasp.virtual_fingers = r.grasp ? r.grasp->best.notation : "";
    c.commands.push_back(grasp);
    TaskCommand move;
    move.op = "move";
    move.frame = r.ungrasp_frame;
    move.t = fu.t;
    move.object = r.object.id;
    move.X_WH = fu.X_WH;
    if (r.X_WO_grasp && r.X_WO_release) {
      // The object rides with the hand (Kang §6.3.2): X_WO(k) = X_WH(k) X_WH(g)^-1 X_WO(g).
      const Eigen::Isometry3d X_HO = fg.X_WH.inverse() * *r.X_WO_grasp;
      for (int k = r.grasp_frame + 1; k < r.ungrasp_frame; ++k) move.via_X_WO.push_back(demo.frames[k].X_WH * X_HO);
      move.X_WO = r.X_WO_release;
    }
    c.commands.push_back(move);
    TaskCommand release;
    release.op = "release";
    release.frame = r.ungrasp_frame;
    release.t = fu.t;
    release.object = r.object.id;
    c.commands.push_back(release);
  }
  if (!demo.frames.empty()) {
    TaskCommand depart;
    depart.op = "depart";
    depart.frame = static_cast<int>(demo.frames.size()) - 1;
    depart.t = demo.frames.back().t;
    depart.X_WH = demo.frames.back().X_WH;
    c.commands.push_back(depart);
  }
  return c;
}

void EmitCommands(const std::filesystem::path& session_path, const std::filesystem::path& out, const std::string& hand) {
  const StoredSession stored = LoadSession(session_path);
  const Session& s = stored.session;
  // Which robot: one the session was analysed with, so its plan is the one reviewed and accepted.
  std::string robots_named;
  for (std::size_t i = 0; i < s.robots.size(); ++i) robots_named += (i ? ", " : "") + s.robots[i].hand;
  const TaskTranslation* robot = nullptr;
  if (hand.empty()) {
    if (s.robots.size() > 1) {
      throw InputError(session_path.string() + ": not emitted: the session has " + std::to_string(s.robots.size()) +
                       " robots (" + robots_named + "); choose one with --hand");
    }
    if (s.robots.size() == 1) robot = &s.results.robots[0];
  } else {
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      if (s.robots[i].hand == hand || s.results.robots[i].hand_name == hand) robot = &s.results.robots[i];
    }
    if (robot == nullptr) {
      throw InputError(session_path.string() + ": not emitted: the robot hand '" + hand +
                       "' is not one of the session's robots (" + (robots_named.empty() ? "none" : robots_named) +
                       "): map the task onto it with 'pbd refresh " + session_path.string() + " --robot " + hand +
                       "', review the plan and accept it, then emit");
    }
  }
  const PipelineInputs inputs = LoadSessionInputs(stored);
  const std::vector<std::string> why = CheckEmitGate(stored, inputs);
  if (!why.empty()) {
    std::string msg = session_path.string() + ": not emitted: ";
    for (size_t i = 0; i < why.size(); ++i) msg += (i ? "; " : "") + why[i];
    throw InputError(msg);
  }
  CommandsFile file = MakeCommandsFile(stored, inputs);
  if (robot == nullptr) {
    WriteFileAtomic(out, WriteCommandsJson(file));
    return;
  }
  if (!robot->plan.feasible) {
    throw InputError(session_path.string() + ": not emitted: the robot plan (" + robot->arm_name + " + " + robot->hand_name +
                     ") is infeasible: " + robot->plan.reason);
  }
  PlanApproval approval;
  const Acceptance& a = s.acceptance;
  approval.accepted = a.state == AcceptanceState::kAccepted;
  approval.by = a.by;
  approval.at = a.at;
  approval.results_digest = a.digest;
  std::vector<MappedGrasp> grasps;
  for (const SubtaskTranslation& st : robot->subtasks) grasps.push_back(st.grasp);
  file.robot = MakeRobotCommands(robot->arm_name, robot->hand_name, robot->plan, grasps, approval);
  std::filesystem::path csv = out;
  csv.replace_extension(".csv");
  WriteFileAtomic(out, WriteCommandsJson(file));
  WriteFileAtomic(csv, WriteRobotTrajectoryCsv(*file.robot));
}

TaskTranslation TranslateSession(const std::filesystem::path& session_path, const RobotSystem& robot,
                                 const TranslationParams& params) {
  const StoredSession stored = LoadSession(session_path);
  const PipelineInputs inputs = LoadSessionInputs(stored);
  return TranslateTask(robot, inputs, stored.session.results, params);
}

std::vector<std::string> DiffSessions(const Session& before, const Session& after) {
  std::vector<std::string> d;
  if (before.recording.content_hash != after.recording.content_hash) {
    d.push_back("recording: " + Arrow(before.recording.content_hash, after.recording.content_hash));
  }
  const SessionResults& a = before.results;
  const SessionResults& b = after.results;
  if (a.segmentation_overridden != b.segmentation_overridden) {
    d.push_back(std::string("segmentation: ") + (b.segmentation_overridden ? "computed → operator's breakpoints"
                                                                           : "operator's breakpoints → computed"));
  }
  if (a.subtasks.size() != b.subtasks.size()) {
    d.push_back("subtasks: " + Arrow(std::to_string(a.subtasks.size()), std::to_string(b.subtasks.size())));
  }
  const size_t n = std::max(a.subtasks.size(), b.subtasks.size());
  for (size_t i = 0; i < n; ++i) {
    const std::string p = "subtask " + std::to_string(i + 1) + ": ";
    if (i >= a.subtasks.size()) {
      d.push_back(p + "added (frames " + FrameText(b.subtasks[i].grasp_frame) + "–" +
                  FrameText(b.subtasks[i].ungrasp_frame) + ", " + LabelText(b.subtasks[i].label) + ")");
      continue;
    }
    if (i >= b.subtasks.size()) {
      d.push_back(p + "removed");
      continue;
    }
    const SubtaskResult& x = a.subtasks[i];
    const SubtaskResult& y = b.subtasks[i];
    if (x.grasp_frame != y.grasp_frame) d.push_back(p + "grasp frame " + Arrow(FrameText(x.grasp_frame), FrameText(y.grasp_frame)));
    if (x.ungrasp_frame != y.ungrasp_frame) {
      d.push_back(p + "ungrasp frame " + Arrow(FrameText(x.ungrasp_frame), FrameText(y.ungrasp_frame)));
    }
    if (x.object.id != y.object.id) d.push_back(p + "grasped object " + Arrow(x.object.id, y.object.id));
    const std::string cx = x.grasp ? x.grasp->contact_code : "none";
    const std::string cy = y.grasp ? y.grasp->contact_code : "none";
    if (cx != cy) d.push_back(p + "contact code " + Arrow(cx, cy));
    const std::string vx = x.grasp ? x.grasp->best.notation : "none";
    const std::string vy = y.grasp ? y.grasp->best.notation : "none";
    if (vx != vy) d.push_back(p + "virtual fingers " + Arrow(vx, vy));
    if (LabelText(x.label) != LabelText(y.label) || x.label_overridden != y.label_overridden) {
      d.push_back(p + "grasp " + Arrow(LabelText(x.label) + (x.label_overridden ? " (override)" : ""),
                                       LabelText(y.label) + (y.label_overridden ? " (override)" : "")));
    }
    if (x.acceptance.state != y.acceptance.state) {
      d.push_back(p + "acceptance " + Arrow(AcceptanceStateName(x.acceptance.state), AcceptanceStateName(y.acceptance.state)));
    }
  }
  // The robots: added or removed, each plan's outcome, each subtask's mapped grasp.
  const auto plan_text = [](const TaskTranslation& t) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "feasible, %.2f s", t.plan.duration);
    return t.plan.feasible ? std::string(buf) : "infeasible (" + t.plan.reason + ")";
  };
  const auto grasp_text = [](const MappedGrasp& g) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", ε %.3f", g.quality.epsilon);
    return std::string(RobotGraspKindName(g.kind)) + (g.feasible ? std::string(buf) : " infeasible (" + g.reason + ")");
  };
  for (const TaskTranslation& t : a.robots) {
    if (std::none_of(b.robots.begin(), b.robots.end(), [&](const TaskTranslation& u) { return u.hand_name == t.hand_name; })) {
      d.push_back("robot " + t.hand_name + ": removed");
    }
  }
  for (const TaskTranslation& u : b.robots) {
    const auto it = std::find_if(a.robots.begin(), a.robots.end(), [&](const TaskTranslation& t) { return t.hand_name == u.hand_name; });
    const std::string p = "robot " + u.hand_name + ": ";
    if (it == a.robots.end()) {
      d.push_back(p + "added (plan " + plan_text(u) + ")");
      continue;
    }
    const TaskTranslation& t = *it;
    for (const SubtaskTranslation& y : u.subtasks) {
      for (const SubtaskTranslation& x : t.subtasks) {
        if (x.subtask == y.subtask && grasp_text(x.grasp) != grasp_text(y.grasp)) {
          d.push_back(p + "subtask " + std::to_string(y.subtask) + " grasp " + Arrow(grasp_text(x.grasp), grasp_text(y.grasp)));
        }
      }
    }
    if (plan_text(t) != plan_text(u)) d.push_back(p + "plan " + Arrow(plan_text(t), plan_text(u)));
  }
  if (before.acceptance.state != after.acceptance.state) {
    d.push_back("task acceptance: " + Arrow(AcceptanceStateName(before.acceptance.state),
                                           AcceptanceStateName(after.acceptance.state)));
  }
  return d;
}

}  // namespace pbd
