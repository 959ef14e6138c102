#include "sessions/workflow.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"
#include "io/content_hash.h"
#include "io/session_json.h"
#include "sessions/review.h"
#include "sessions/synth_command.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A 3-task pick-and-place at 4.5 Hz (the Version 2 system's rate), written beside its session.
std::filesystem::path MakeRecording(const std::filesystem::path& dir, std::uint32_t seed = 4) {
  SynthOptions o;
  o.subtasks = 3;
  o.seed = seed;
  const std::filesystem::path rec = dir / "task.json";
  RunSynth(o, rec);
  return rec;
}

std::string Bytes(const std::filesystem::path& p) { return testing::ReadFile(p); }

// The workflow tests run without the §6.3.1 hand-pose adjustment (its distance grid is the slow
// part of an analysis under the sanitizers; core/hand_pose_adjustment_test covers it, and
// AnalyzeWithTheAdjustment below runs the pipeline with it).
AnalyzeOptions FastAnalysis() {
  AnalyzeOptions o;
  o.params.adjust_hand_pose = false;
  return o;
}

class WorkflowTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    recording_ = MakeRecording(dir_);
    session_ = dir_ / "task.session.json";
    AnalyzeRecording(recording_, session_, FastAnalysis());
  }
  std::filesystem::path dir_, recording_, session_;
};

TEST(WorkflowAdjustmentTest, AnalyzeWithTheAdjustment) {
  const auto dir = testing::MakeTempDir("WorkflowAnalyzeWithTheAdjustment");
  const std::filesystem::path session = dir / "task.session.json";
  AnalyzeRecording(MakeRecording(dir), session, {});
  const Session s = LoadSession(session).session;
  EXPECT_TRUE(s.provenance.params.adjust_hand_pose);
  ASSERT_EQ(s.results.subtasks.size(), 3u);
  for (const SubtaskResult& r : s.results.subtasks) {
    ASSERT_TRUE(r.grasp.has_value()) << "subtask " << r.subtask;
    // An accepted adjustment brings the hand nearer the object or stays within 15° (docs/sessions.md).
    EXPECT_TRUE(r.grasp->adjustment_after <= r.grasp->adjustment_before + 1e-12 ||
                r.grasp->adjustment_angle <= DegToRad(15.0) + 1e-12)
        << "subtask " << r.subtask;
  }
}

TEST_F(WorkflowTest, RobotFilesFollowTheSessionPathRuleAndTheirBytesAreInputs) {
  // Outside the session's folder and the assets: refused, the session byte-identical.
  const std::string before = Bytes(session_);
  for (const std::string& hand : {std::string("../outside.robot.json"), std::string("/etc/hand.robot.json")}) {
    RobotTarget t;
    t.hand = hand;
    try {
      RefreshSession(session_, std::vector<RobotTarget>{t});
      FAIL() << "expected InputError for " << hand;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("robots[0].hand '" + hand + "': outside the session folder and the assets folder"));
    }
    EXPECT_EQ(Bytes(session_), before);
  }
  // A robot file of the session's own folder: its bytes are part of the results digest, so an edit
  // of it makes the results stale (and an acceptance void) until the session is refreshed.
  std::filesystem::create_directories(dir_ / "robots");
  for (const char* f : {"parallel_jaw_gripper.robot.json", "parallel_jaw_gripper.urdf"}) {
    std::filesystem::copy_file(testing::AssetDir() / "robots" / f, dir_ / "robots" / f);
  }
  RobotTarget own;
  own.hand = "robots/parallel_jaw_gripper.robot.json";
  own.arm_base = Eigen::Vector3d(5, 5, 0.5);  // out of reach: the plan fails fast, its reason kept
  const ChangeReport added = RefreshSession(session_, std::vector<RobotTarget>{own});
  ASSERT_EQ(added.robots.size(), 1u);
  EXPECT_EQ(added.robots[0].second.remapped, (std::vector<int>{1, 2, 3}));
  EXPECT_THAT(added.changes, ::testing::Contains(HasSubstr("robot parallel_jaw_gripper: added (plan infeasible (")));
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  StoredSession stored = LoadSession(session_);
  EXPECT_EQ(CalcSessionDigest(stored, LoadSessionInputs(stored)), stored.session.results.digest);
  testing::WriteFile(dir_ / "robots/parallel_jaw_gripper.urdf", Bytes(dir_ / "robots/parallel_jaw_gripper.urdf") + "\n");
  EXPECT_NE(CalcSessionDigest(stored, LoadSessionInputs(stored)), stored.session.results.digest);
  try {
    EmitCommands(session_, dir_ / "c.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the results are stale: the overrides, the parameters, the robots or pbd changed"));
  }
  // Refreshed, the mappings are made again (the robot changed) and the acceptance is void.
  const ChangeReport again = RefreshSession(session_);
  EXPECT_EQ(again.robots[0].second.remapped, (std::vector<int>{1, 2, 3}));
  stored = LoadSession(session_);
  EXPECT_NE(stored.session.acceptance.digest, stored.session.results.digest);
}

TEST_F(WorkflowTest, AnalyzeWritesAFreshSessionWithEverySubtaskRecognised) {
  const StoredSession s = LoadSession(session_);
  EXPECT_EQ(s.session.revision, 1);
  EXPECT_EQ(s.session.recording.path, "task.json");
  EXPECT_EQ(s.session.recording.content_hash, CalcFileHash(recording_));
  ASSERT_EQ(s.session.results.subtasks.size(), 3u);
  for (const SubtaskResult& r : s.session.results.subtasks) {
    EXPECT_FALSE(r.object.id.empty()) << "subtask " << r.subtask;
    ASSERT_TRUE(r.grasp.has_value()) << "subtask " << r.subtask;
    EXPECT_GE(r.grasp->n1, 3) << "subtask " << r.subtask;
    EXPECT_GE(r.grasp->frame, r.grasp_frame);
    EXPECT_LT(r.grasp->frame, r.ungrasp_frame);
    EXPECT_FALSE(r.label_overridden);
  }
  // The synthesizer moves object i in subtask i: the §6.5.1 choice names it.
  EXPECT_EQ(s.session.results.subtasks[0].object.id.substr(0, 9), "cylinder_");
  // The file is the deterministic writer's output (a second analysis gives the same bytes).
  const std::filesystem::path again = dir_ / "again.session.json";
  AnalyzeRecording(recording_, again, FastAnalysis());
  Session a = LoadSession(session_).session, b = LoadSession(again).session;
  a.provenance.created_at = b.provenance.created_at;
  EXPECT_EQ(WriteSessionJson(a), WriteSessionJson(b));
}

TEST_F(WorkflowTest, AnalyzeRefusesToOverwriteASession) {
  try {
    AnalyzeRecording(recording_, session_, FastAnalysis());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a session already exists"));
  }
}

TEST_F(WorkflowTest, FullCycleAnalyzeReviewOverrideReviewAcceptEmit) {
  const std::filesystem::path report = dir_ / "report";
  const ReviewResult r1 = WriteReviewReport(session_, report, {});
  EXPECT_FALSE(r1.stale);
  const std::string html1 = Bytes(r1.index);
  EXPECT_THAT(html1, HasSubstr("awaiting review"));
  for (const auto& image : r1.images) EXPECT_TRUE(std::filesystem::exists(image)) << image;

  // Move subtask 2's grasp one frame later and relabel subtask 3.
  const Session before = LoadSession(session_).session;
  const int g2 = before.results.subtasks[1].grasp_frame;
  OverrideEdit edit;
  std::vector<int> bps;
  for (const Breakpoint& b : before.results.breakpoints) bps.push_back(b.frame);
  bps[2] = g2 + 1;
  edit.breakpoints = bps;
  OverrideEdit::Subtask s3;
  s3.subtask = 3;
  s3.grasp_label = GraspType::kTripod;
  edit.subtasks.push_back(s3);
  const ChangeReport change = ApplyOverrides(session_, edit);
  // Only subtask 2's frames moved: 1 and 3 are reused (a label change re-runs no recognition).
  EXPECT_EQ(change.run.recomputed, std::vector<int>({2}));
  EXPECT_EQ(change.run.reused, std::vector<int>({1, 3}));
  EXPECT_THAT(change.changes, ::testing::Contains("subtask 2: grasp frame " + std::to_string(g2) + " → " +
                                                  std::to_string(g2 + 1)));
  const Session after = LoadSession(session_).session;
  EXPECT_EQ(after.revision, before.revision + 1);
  EXPECT_TRUE(after.results.segmentation_overridden);
  EXPECT_EQ(after.results.subtasks[1].grasp_frame, g2 + 1);
  EXPECT_EQ(after.results.subtasks[2].label.type, GraspType::kTripod);
  EXPECT_TRUE(after.results.subtasks[2].label_overridden);
  EXPECT_TRUE(std::filesystem::exists(session_.string() + ".bak"));
  EXPECT_EQ(LoadSession(session_.string() + ".bak").session.revision, before.revision);

  const ReviewResult r2 = WriteReviewReport(session_, report, {});
  EXPECT_THAT(Bytes(r2.index), HasSubstr("operator&#39;s label"));

  // Not accepted: refused.
  const std::filesystem::path commands = dir_ / "commands.json";
  try {
    EmitCommands(session_, commands);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the task is not accepted"));
  }
  EXPECT_FALSE(std::filesystem::exists(commands));
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "looks right");
  EmitCommands(session_, commands);
  const std::string text = Bytes(commands);
  EXPECT_THAT(text, HasSubstr("\"format\": \"pbd-commands\""));
  EXPECT_THAT(text, HasSubstr("\"type\": \"tripod\""));
  EXPECT_THAT(text, HasSubstr("\"by\": \"ana\""));
}

TEST_F(WorkflowTest, EmitRefusedWhenStale) {
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  // The recording changes after the acceptance.
  MakeRecording(dir_, 5);
  try {
    EmitCommands(session_, dir_ / "c.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the recording changed since the analysis"));
  }
  // An override hand-edited into the file (no re-run) makes the results stale too.
  MakeRecording(dir_, 4);
  std::string text = Bytes(session_);
  const std::string from = "\"subtasks\": []\n  },\n  \"robots\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(),
               "\"subtasks\": [{\"subtask\": 1, \"grasp_label\": \"tripod\"}]\n  },\n  \"robots\"");
  testing::WriteFile(session_, text);
  try {
    EmitCommands(session_, dir_ / "c.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the results are stale"));
  }
  RefreshSession(session_);
  try {
    EmitCommands(session_, dir_ / "c.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the acceptance by ana was of other results"));
  }
}

TEST_F(WorkflowTest, RejectedSubtaskBlocksEmit) {
  DecideSession(session_, AcceptanceState::kRejected, 2, "ben", "wrong object");
  DecideSession(session_, AcceptanceState::kAccepted, 0, "ana", "");
  try {
    EmitCommands(session_, dir_ / "c.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("subtask 2 is rejected by ben"));
  }
}

TEST_F(WorkflowTest, MalformedOverridesLeaveTheSessionByteIdentical) {
  const std::string original = Bytes(session_);
  const int n = LoadSession(session_).session.recording.frames;
  auto expect_refused = [&](const OverrideEdit& edit, const std::string& message) {
    try {
      ApplyOverrides(session_, edit);
      ADD_FAILURE() << "expected InputError containing " << message;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
    EXPECT_EQ(Bytes(session_), original);
  };
  OverrideEdit odd;
  odd.breakpoints = std::vector<int>{5, 9, 12};
  expect_refused(odd, "expected an even number");
  OverrideEdit order;
  order.breakpoints = std::vector<int>{5, 9, 8, 20};
  expect_refused(order, "phases must stay in order");
  OverrideEdit outside;
  outside.breakpoints = std::vector<int>{5, n + 3};
  expect_refused(outside, "outside the recording's interior frames");
  OverrideEdit missing;
  OverrideEdit::Subtask s9;
  s9.subtask = 9;
  s9.grasp_label = GraspType::kTripod;
  missing.subtasks.push_back(s9);
  expect_refused(missing, "subtask 9 does not exist");
  OverrideEdit object;
  OverrideEdit::Subtask s1;
  s1.subtask = 1;
  s1.grasped_object = std::string("teapot");
  object.subtasks.push_back(s1);
  expect_refused(object, "grasped_object 'teapot' is not an object of the recording");
  OverrideEdit stale;
  stale.base_digest = "xxh3-128:00000000000000000000000000000000";
  expect_refused(stale, "overrides were made against other results");
  // And a file that is not an overrides file at all.
  EXPECT_THROW(ParseOverridesJson("{\"format\": \"pbd-overrides\", \"version\": 1, \"subtasks\": "
                                  "[{\"subtask\": 1, \"grasp_label\": \"<script>\"}]}",
                                  "o.json"),
               InputError);
  EXPECT_THROW(ParseOverridesJson("{\"format\": \"pbd-overrides\", \"version\": 1, \"colour\": 1}", "o.json"),
               InputError);
}

TEST_F(WorkflowTest, WriteRefusedWhenTheSessionChangedOnDisk) {
  StoredSession s = LoadSession(session_);
  std::string text = Bytes(session_);
  text += " ";  // someone else saved in between
  testing::WriteFile(session_, text);
  try {
    SaveSession(&s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("changed on disk since it was read"));
  }
  EXPECT_EQ(Bytes(session_), text);
}

TEST_F(WorkflowTest, SessionRecordingOutsideItsFolderIsRefused) {
  for (const std::string path : {"../../etc/passwd", "/etc/passwd", "asset:../../etc/passwd"}) {
    std::string text = Bytes(session_);
    const std::string from = "\"path\": \"task.json\"";
    text.replace(text.find(from), from.size(), "\"path\": \"" + path + "\"");
    const std::filesystem::path hostile = dir_ / "hostile.session.json";
    testing::WriteFile(hostile, text);
    try {
      WriteReviewReport(hostile, dir_ / "hostile_report", {});
      ADD_FAILURE() << path << ": expected InputError";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("outside the session folder and the assets folder")) << path;
    }
  }
  // A recording elsewhere cannot be analysed into a session in another folder.
  const std::filesystem::path other = testing::MakeTempDir("WorkflowOtherFolder");
  EXPECT_THROW(AnalyzeRecording(recording_, other / "s.session.json", FastAnalysis()), InputError);
}

TEST_F(WorkflowTest, HostileStringsAreEscapedInTheReport) {
  std::string text = Bytes(recording_);
  const std::string tag = "<script>alert(1)</script>";
  const size_t name = text.find("\"name\": \"");
  ASSERT_NE(name, std::string::npos);
  text.insert(name + 9, tag + "&\\\"'");
  const std::filesystem::path rec = dir_ / "hostile.json";
  testing::WriteFile(rec, text);
  const std::filesystem::path session = dir_ / "hostile.session.json";
  AnalyzeRecording(rec, session, FastAnalysis());
  const ReviewResult r = WriteReviewReport(session, dir_ / "hostile_report", {});
  const std::string html = Bytes(r.index);
  EXPECT_THAT(html, Not(HasSubstr(tag)));
  EXPECT_THAT(html, HasSubstr("&lt;script&gt;alert(1)&lt;/script&gt;&amp;&quot;&#39;"));
  // Exactly the page's own two script elements.
  size_t count = 0;
  for (size_t at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1)) ++count;
  EXPECT_EQ(count, 2u);
}

TEST_F(WorkflowTest, AKillDuringSaveLeavesAReadableSession) {
  // A child saves in a tight loop; it is killed at some point of a write. The session must parse.
  for (int attempt = 0; attempt < 5; ++attempt) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (;;) {
        try {
          StoredSession s = LoadSession(session_);
          SaveSession(&s);
        } catch (...) {
        }
      }
    }
    usleep(20000 + 7000 * attempt);
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    const StoredSession s = LoadSession(session_);
    EXPECT_EQ(s.session.results.subtasks.size(), 3u);
  }
}

TEST(WorkflowDiffTest, ReportsWhatChanged) {
  Session a;
  SubtaskResult s;
  s.subtask = 1;
  s.grasp_frame = 10;
  s.ungrasp_frame = 20;
  s.label.type = GraspType::kCylindricalPower;
  a.results.subtasks.push_back(s);
  Session b = a;
  b.results.subtasks[0].grasp_frame = 11;
  b.results.subtasks[0].label.type = GraspType::kTripod;
  b.results.subtasks[0].label.n_fingers = 3;
  b.results.subtasks[0].label_overridden = true;
  b.results.subtasks.push_back(s);
  b.results.subtasks[1].subtask = 2;
  const std::vector<std::string> d = DiffSessions(a, b);
  EXPECT_THAT(d, ::testing::Contains("subtask 1: grasp frame 10 → 11"));
  EXPECT_THAT(d, ::testing::Contains(HasSubstr("subtask 1: grasp CYLINDRICAL POWER GRASP → ")));
  EXPECT_THAT(d, ::testing::Contains("subtasks: 1 → 2"));
  EXPECT_THAT(d, ::testing::Contains(HasSubstr("subtask 2: added (frames 10–20")));
  EXPECT_TRUE(DiffSessions(a, a).empty());
}

}  // namespace
}  // namespace pbd
