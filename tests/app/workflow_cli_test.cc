// End-to-end tests of the session commands of `pbd` (docs/cli.md "Sessions"): analyze, override
// with command-line edits, diff, snapshot, batch with shards and resumption.

#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

using Result = testing::CommandRun;

// Runs pbd in `dir` (the scratch folder of the test).
Result Pbd(const std::filesystem::path& dir, const std::string& args) {
  return testing::RunShellCommand("cd '" + dir.string() + "' && '" + PBD_EXE + "' " + args, dir / "out.txt", dir / "err.txt");
}

TEST(WorkflowCliTest, OverrideFlagsDiffAndSnapshot) {
  const auto dir = testing::MakeTempDir("workflow_cli_override");
  ASSERT_EQ(Pbd(dir, "synth task.json -n 2 --seed 7").code, 0);
  const Result a = Pbd(dir, "analyze task.json -o task.session.json --no-adjust");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_THAT(a.out, HasSubstr("2 subtasks"));
  ASSERT_EQ(Pbd(dir, "snapshot task.session.json --goldens goldens --update").code, 0);
  // Unchanged: the snapshot matches.
  const Result same = Pbd(dir, "snapshot task.session.json --goldens goldens");
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_THAT(same.out, HasSubstr("0 differ"));
  // Relabel subtask 2 and remove subtask 1: re-runs, diff says what changed.
  const Result o = Pbd(dir, "override task.session.json --label 2=tripod");
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_THAT(o.out, HasSubstr("re-ran subtasks: none; reused: 1,2"));
  const Result d = Pbd(dir, "diff task.session.json");
  EXPECT_EQ(d.code, 0);
  EXPECT_THAT(d.out, HasSubstr("subtask 2: grasp "));
  EXPECT_THAT(d.out, HasSubstr("→ TRIPOD GRASP (override)"));
  const Result rm = Pbd(dir, "override task.session.json --remove-subtask 1");
  ASSERT_EQ(rm.code, 0) << rm.err;
  EXPECT_THAT(rm.out, HasSubstr("subtasks: 2 → 1"));
  // Fewer views now: the snapshot fails, naming the goldens without an image.
  const Result diff = Pbd(dir, "snapshot task.session.json --goldens goldens");
  EXPECT_EQ(diff.code, 1);
  EXPECT_THAT(diff.out, HasSubstr("has no rendered image of that name"));
  // Bad edits: one-line errors, exit 1, the session untouched.
  const std::string before = testing::ReadFile(dir / "task.session.json");
  const Result bad = Pbd(dir, "override task.session.json --label 1=fist");
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, HasSubstr("grasp label 'fist'"));
  EXPECT_EQ(Pbd(dir, "override task.session.json --grasp 5=3").code, 1);
  EXPECT_EQ(Pbd(dir, "override task.session.json --grasp x").code, 1);
  EXPECT_EQ(testing::ReadFile(dir / "task.session.json"), before);
  const Result emit = Pbd(dir, "emit task.session.json -o commands.json");
  EXPECT_EQ(emit.code, 1);
  EXPECT_THAT(emit.err, HasSubstr("not emitted: the task is not accepted"));
}

TEST(WorkflowCliTest, BatchShardsAndResumes) {
  const auto dir = testing::MakeTempDir("workflow_cli_batch");
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(Pbd(dir, "synth rec" + std::to_string(i) + ".json -n 1 --seed " + std::to_string(i)).code, 0);
  }
  const Result s1 = Pbd(dir, "batch rec1.json rec2.json rec3.json -o out --shard 1/2");
  ASSERT_EQ(s1.code, 0) << s1.err;
  EXPECT_THAT(s1.out, HasSubstr("2 done, 0 up to date, 0 failed"));  // rec1 and rec3
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "rec1" / "report" / "index.html"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "rec2"));
  EXPECT_THAT(s1.err, HasSubstr("[1/2] rec1: done"));
  const Result all = Pbd(dir, "batch rec1.json rec2.json rec3.json -o out --jobs 2");
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_THAT(all.out, HasSubstr("1 done, 2 up to date, 0 failed"));
  const std::string index = testing::ReadFile(dir / "out" / "index.html");
  EXPECT_THAT(index, HasSubstr("rec2/report/index.html"));
  EXPECT_EQ(Pbd(dir, "batch rec1.json -o out --shard 3/2").code, 1);
}

}  // namespace
}  // namespace pbd
