// End-to-end tests of the `pbd` command: exit codes and one-line error messages (docs/cli.md).

#include <cstdlib>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

using Result = testing::CommandRun;

Result RunPbd(const std::string& args, const std::string& test_name) {
  const auto dir = testing::MakeTempDir("cli_" + test_name);
  return testing::RunShellCommand(std::string("'") + PBD_EXE + "' " + args, dir / "out", dir / "err");
}

int CountLines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(CliTest, HelpListsCommandsAndExitCodes) {
  const Result r = RunPbd("--help", "help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("info"));
  EXPECT_THAT(r.out, HasSubstr("Exit codes: 0 success, 1 bad input, 2 usage error, 3 internal error."));
  const Result sub = RunPbd("info --help", "info_help");
  EXPECT_EQ(sub.code, 0);
  EXPECT_THAT(sub.out, HasSubstr("--joint-map"));
}

TEST(CliTest, UsageErrorsExitTwo) {
  EXPECT_EQ(RunPbd("", "nocmd").code, 2);
  EXPECT_EQ(RunPbd("frobnicate", "badcmd").code, 2);
  EXPECT_EQ(RunPbd("info", "noarg").code, 2);
}

TEST(CliTest, InfoOnBundledRecording) {
  const std::string rec = (testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json").string();
  const Result r = RunPbd("info '" + rec + "'", "info_bundled");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("(pbd-recording)"));
  EXPECT_THAT(r.out, HasSubstr("frames      721 over 6.000 s at 120.0 Hz"));
  EXPECT_THAT(r.out, HasSubstr("cylinder"));
  EXPECT_THAT(r.out, HasSubstr("index_pip"));
}

TEST(CliTest, BadInputIsOneLineAndExitsOne) {
  const auto dir = testing::MakeTempDir("cli_bad_input_files");
  testing::WriteFile(dir / "truncated.json", "{\"format\": \"pbd-recording\", \"version\": 1, \"units\"");
  testing::WriteFile(dir / "unknown.json", "{\"format\": \"something-else\"}");
  testing::WriteFile(dir / "rec.txt", "hello");
  const std::string cases[] = {
      (dir / "missing.json").string(),
      (dir / "truncated.json").string(),
      (dir / "unknown.json").string(),
      (dir / "rec.txt").string(),
  };
  int i = 0;
  for (const std::string& path : cases) {
    const Result r = RunPbd("info '" + path + "'", "bad_input_" + std::to_string(i++));
    EXPECT_EQ(r.code, 1) << path << ": " << r.err;
    EXPECT_THAT(r.err, StartsWith("pbd: error: ")) << path;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(std::filesystem::path(path).filename().string()));
    EXPECT_EQ(r.out, "");
  }
}

std::string Replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// Every kind of bad input of the Foundation's acceptance list, through the real command: exit 1,
// one line on stderr naming the file, nothing on stdout.
TEST(CliTest, EveryKindOfBadInputIsOneLineAndExitsOne) {
  const auto dir = testing::MakeTempDir("cli_bad_kinds");
  const std::string rec = testing::ReadFile(testing::AssetDir() / "recordings" / "example_minimal.json");
  struct Case {
    std::string file;
    std::string contents;
    std::string expect;  // part of the message
  };
  std::string calib_sensors;
  for (const char* n : {"thumb_rotation", "thumb_mpj", "thumb_ij", "thumb_abduction", "index_mpj", "index_pij",
                        "middle_mpj", "middle_pij", "middle_index_abduction", "ring_mpj", "ring_pij",
                        "ring_middle_abduction", "pinky_mpj", "pinky_pij", "pinky_ring_abduction", "palm_arch",
                        "wrist_pitch", "wrist_yaw"}) {
    calib_sensors += std::string(calib_sensors.empty() ? "" : ", ") + "\"" + n + "\": {\"gain\": 1, \"offset\": 0}";
  }
  testing::WriteFile(dir / "calib.json",
                     "{\"format\": \"pbd-glove-calibration\", \"version\": 1, \"angle_unit\": \"deg\", "
                     "\"length_unit\": \"cm\", \"sensors\": {" + calib_sensors + "}, "
                     "\"X_SH\": {\"translation\": [0, 0, 0], \"rotation_matrix\": [[1,0,0],[0,1,0],[0,0,1]]}, "
                     "\"X_WT\": {\"translation\": [0, 0, 0], \"azimuth_elevation_roll\": [0, 0, 0]}}");
  testing::WriteFile(dir / "tracker.csv", "t,x,y,z,azimuth,elevation,roll\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n");
  testing::WriteFile(dir / "glove17.csv",
                     "t,thumb_rotation,thumb_mpj,thumb_ij,thumb_abduction,index_mpj,index_pij,middle_mpj,"
                     "middle_pij,middle_index_abduction,ring_mpj,ring_pij,ring_middle_abduction,pinky_mpj,"
                     "pinky_pij,pinky_ring_abduction,palm_arch,wrist_pitch\n0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n");
  testing::WriteFile(dir / "novertices.obj", "# no faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const std::vector<Case> cases = {
      {"malformed.json", "{\"format\": \"pbd-recording\", \"version\": 1,, }", "malformed.json"},
      {"backwards.json", Replaced(rec, "\"t\": 0.2,", "\"t\": 0.05,"), "not strictly increasing"},
      {"units.json", Replaced(rec, "\"length\": \"m\"", "\"length\": \"furlong\""), "furlong"},
      {"nan_landmarks.csv",
       "# units: mm\nt,wrist_x,wrist_y,wrist_z,index_mcp_x,index_mcp_y,index_mcp_z,middle_mcp_x,middle_mcp_y,"
       "middle_mcp_z,little_mcp_x,little_mcp_y,little_mcp_z\nnan,0,0,0,90,20,0,90,0,0,80,-40,0\n",
       "nan_landmarks.csv:3: column 't': expected a finite number, got nan"},
      {"truncated.csv", "# units: mm\nt,wrist_x,wrist_y,wrist_z\n0,1,2\n", "truncated.csv:3"},
      {"sensors.json",
       "{\"format\": \"pbd-glove-export\", \"version\": 1, \"glove\": \"glove17.csv\", \"tracker\": "
       "\"tracker.csv\", \"calibration\": \"calib.json\", \"time_unit\": \"s\", \"tracker_length_unit\": "
       "\"cm\", \"tracker_angle_unit\": \"deg\"}",
       "glove17.csv:1: expected 19 columns"},
      {"missing_mesh.json", Replaced(rec, "\"model\": \"objects/cylinder_r33mm.obj\"", "\"model\": \"nowhere.obj\""),
       "object model 'nowhere.obj': not found"},
      {"no_faces.json", Replaced(rec, "\"model\": \"objects/cylinder_r33mm.obj\"", "\"model\": \"novertices.obj\""),
       "at least one triangle"},
  };
  for (const Case& c : cases) {
    testing::WriteFile(dir / c.file, c.contents);
    const Result r = RunPbd("info '" + (dir / c.file).string() + "'", "kind_" + c.file);
    EXPECT_EQ(r.code, 1) << c.file << ": " << r.err;
    EXPECT_THAT(r.err, StartsWith("pbd: error: ")) << c.file;
    EXPECT_THAT(r.err, HasSubstr(c.expect)) << c.file;
    EXPECT_EQ(CountLines(r.err), 1) << c.file << ": " << r.err;
    EXPECT_EQ(r.out, "") << c.file;
  }
}

TEST(CliTest, SegmentsTheBundledRecording) {
  const std::string rec = (testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json").string();
  const auto dir = testing::MakeTempDir("cli_segment_out");
  const std::string out = (dir / "seg.json").string();
  const Result r = RunPbd("segment '" + rec + "' -o '" + out + "'", "segment");
  ASSERT_EQ(r.code, 0) << r.err;
  // The synthesized task: reach until 1.8 s, fingers closed at 2.3 s, placed at 4.2 s, open at 4.7 s.
  // The grasp breakpoint lies in the grasp rest, the ungrasp one in the release (Kang §4.4.1).
  EXPECT_THAT(r.out, HasSubstr("segmentation: 1-task"));
  EXPECT_THAT(r.out, HasSubstr("  i   P_i           g_i     M_i           u_i\n  1   0–"));
  EXPECT_THAT(r.out, HasSubstr("\n  D   "));
  const std::string json = testing::ReadFile(out);
  EXPECT_THAT(json, HasSubstr("\"format\": \"pbd-segmentation\""));
  EXPECT_THAT(json, HasSubstr("\"num_subtasks\": 1"));
  const Result bad = RunPbd("segment '" + rec + "' --delta -1", "segment_bad_delta");
  EXPECT_EQ(bad.code, 2);
}

TEST(CliTest, GraspPrintsTheRecognition) {
  const std::string contacts = (testing::AssetDir() / "grasps" / "example1_prismatic_three_finger.json").string();
  const Result r = RunPbd("grasp '" + contacts + "'", "grasp");
  ASSERT_EQ(r.code, 0) << r.err;
  // Kang §5.6.1 Example 1: C_eff = 1/√2 for {(1)(23)}.
  EXPECT_THAT(r.out, HasSubstr("Best effective cohesive index = 0.707107; configuration {(1)(23)}"));
  const auto dir = testing::MakeTempDir("cli_grasp_bad");
  testing::WriteFile(dir / "none.json", "{\"format\": \"pbd-contacts\"");
  const Result bad = RunPbd("grasp '" + (dir / "none.json").string() + "'", "grasp_bad");
  EXPECT_EQ(bad.code, 1);
  EXPECT_THAT(bad.err, StartsWith("pbd: error: "));
  EXPECT_EQ(CountLines(bad.err), 1) << bad.err;
}

TEST(CliTest, RendersAFrameWithBothRenderers) {
  const std::string rec = (testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json").string();
  const auto dir = testing::MakeTempDir("cli_render_out");
  for (const std::string renderer : {"egl", "embree"}) {
    const std::string out = (dir / (renderer + ".png")).string();
    const Result r = RunPbd("render '" + rec + "' --time 3 --renderer " + renderer +
                                " --width 160 --height 120 -o '" + out + "'",
                            "render_" + renderer);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "wrote " + out + " (frame 360, t = 3 s)\n");
    const std::string png = testing::ReadFile(out);
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
  const Result far = RunPbd("render '" + rec + "' --frame 721 -o '" + (dir / "x.png").string() + "'", "render_far");
  EXPECT_EQ(far.code, 1);
  EXPECT_THAT(far.err, HasSubstr("frame 721: expected 0..720"));
  const Result bad = RunPbd("render '" + rec + "' --renderer vulkan -o '" + (dir / "y.png").string() + "'",
                            "render_bad_kind");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(CountLines(bad.err), 1) << bad.err;
  const Result huge = RunPbd("render '" + rec + "' --width 20000 --height 20000 -o '" + (dir / "z.png").string() + "'",
                             "render_huge");
  EXPECT_EQ(huge.code, 1);
  EXPECT_EQ(CountLines(huge.err), 1) << huge.err;
}

TEST(CliTest, SequenceWithoutJointMapIsAnError) {
  const std::string rec = (testing::AssetDir() / "recordings" / "pick_and_place_cylinder.json").string();
  const Result r = RunPbd("info '" + rec + "' --sequence 2", "seq_no_map");
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("--sequence applies only to joint streams"));
}

}  // namespace
}  // namespace pbd
