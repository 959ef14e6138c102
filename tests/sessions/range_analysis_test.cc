// Range data in the pipeline (docs/task-analysis.md "In the pipeline"; issue 6 items 5 and 7): a
// recording that references range images gets the Version 1 analysis (Kang §6.3.1: before and
// after a 1-task) or Version 2 tracking (§6.5.2: every frame of a manipulation), its results in the
// session. The recordings and their range images are `pbd synth --range-images` output.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/mesh.h"
#include "core/task_synthesizer.h"
#include "core/units.h"
#include "io/content_hash.h"
#include "io/range_image_io.h"
#include "sessions/pipeline.h"
#include "sessions/review.h"
#include "sessions/synth_command.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;

PipelineParams FastParams() {
  PipelineParams p;
  p.adjust_hand_pose = false;  // not what these tests are about (and the slow part under the sanitizers)
  return p;
}

// The larger displacement of two points on the object's z axis (its bounding box's bottom and top
// centres) between two poses: the bundled objects are turned shapes, their spin about z unseen.
double AxisError(const TriangleMesh& mesh, const Eigen::Isometry3d& X, const Eigen::Isometry3d& truth) {
  const MeshBounds b = CalcMeshBounds(mesh);
  const Eigen::Vector3d c = 0.5 * (b.min + b.max);
  double e = 0;
  for (double z : {b.min.z(), b.max.z()}) {
    const Eigen::Vector3d p(c.x(), c.y(), z);
    e = std::max(e, (X * p - truth * p).norm());
  }
  return e;
}

const TriangleMesh& MeshOf(const PipelineInputs& in, const std::string& id) {
  for (const LoadedObject& o : in.objects) {
    if (o.id == id) return o.mesh;
  }
  throw std::runtime_error("no object " + id);
}

// `pbd synth` of the Chapter 8 task with a simulated range image at every frame, written to
// `path`; returns the synthesizer's truth for it.
SynthesizedTask SynthChapter8WithVersion2Images(const std::filesystem::path& path) {
  SynthOptions options;
  options.scenario = "chapter8_peg_insertion";
  options.range_images = "version2";
  RunSynth(options, path);
  return MakeTaskDemonstration(MakeScenarioParams("chapter8_peg_insertion"));
}

// Acceptance (issue 6): Version 2 tracking of the Chapter 8 task — the receptacle carried, then the
// peg stood up into it (occluded by it) — from a simulated multibaseline-stereo image at every frame:
// within 5 mm at every frame, never interpenetrating, both grasped objects identified.
TEST(RangeAnalysisTest, Version2TracksEveryFrameOfTheChapter8Manipulations) {
  const std::filesystem::path dir = testing::MakeTempDir("range_v2");
  const SynthesizedTask truth = SynthChapter8WithVersion2Images(dir / "c8.json");
  const PipelineInputs in = LoadPipelineInputs(dir / "c8.json");
  const SessionResults r = RunPipeline(in, {}, FastParams(), PbdVersion());
  ASSERT_EQ(r.subtasks.size(), 2u);
  EXPECT_EQ(r.subtasks[0].object.id, "receptacle");
  EXPECT_EQ(r.subtasks[1].object.id, "peg");
  for (const SubtaskResult& s : r.subtasks) {
    ASSERT_TRUE(s.range.has_value()) << s.subtask;
    EXPECT_EQ(s.range->version, 2);
    ASSERT_EQ(static_cast<int>(s.range->poses.size()), s.ungrasp_frame - s.grasp_frame + 1);
    double worst = 0, worst_tracker = 0, deepest = 0;
    for (const RangePose& p : s.range->poses) {
      Eigen::Isometry3d X_true = Eigen::Isometry3d::Identity();
      for (const ObjectPose& op : truth.demo.frames.at(static_cast<size_t>(p.frame)).objects) {
        if (op.object_id == s.object.id) X_true = op.X_WO;
      }
      const TriangleMesh& mesh = MeshOf(in, s.object.id);
      EXPECT_TRUE(p.refined) << s.object.id << " frame " << p.frame;
      EXPECT_GT(p.points, 100);
      worst = std::max(worst, AxisError(mesh, p.X_WO, X_true));
      worst_tracker = std::max(worst_tracker, AxisError(mesh, p.X_WO_initial, X_true));
      deepest = std::max(deepest, p.penetration);
    }
    std::printf("[ report   ] version 2 in the pipeline, %s: %zu frames, worst %.2f mm (first approximation %.2f mm), deepest penetration %.3f mm\n",
                s.object.id.c_str(), s.range->poses.size(), 1e3 * worst, 1e3 * worst_tracker, 1e3 * deepest);
    EXPECT_LT(worst, 0.005) << s.object.id;
    EXPECT_LT(deepest, 0.0005) << s.object.id;
    EXPECT_EQ(s.X_WO_release->matrix(), s.range->poses.back().X_WO.matrix());
  }
  // The report says what the range data did.
  EXPECT_THAT(FormatRangeAnalysis(*r.subtasks[1].range),
              HasSubstr("Version 2 tracking (Kang §6.5.2): 15 of 15 frames refined against their range images"));
}

// An object an earlier subtask moved is, for a later one, where that subtask left it when the
// recording does not track it there: the Chapter 8 receptacle's poses removed from every frame after
// its grasp, the peg's insertion still tracks against the receptacle where subtask 1 put it.
TEST(RangeAnalysisTest, ObjectsMovedByEarlierSubtasksAreWhereTheyWereLeft) {
  const std::filesystem::path dir = testing::MakeTempDir("range_placed");
  const SynthesizedTask truth = SynthChapter8WithVersion2Images(dir / "c8.json");
  nlohmann::json rec = nlohmann::json::parse(testing::ReadFile(dir / "c8.json"));
  const int g1 = truth.truth.subtasks[0].grasp_frame;
  for (std::size_t f = static_cast<std::size_t>(g1); f < rec["frames"].size(); ++f) {
    nlohmann::json& objects = rec["frames"][f]["objects"];
    nlohmann::json kept = nlohmann::json::array();
    for (const nlohmann::json& o : objects) {
      if (o["id"] != "receptacle") kept.push_back(o);
    }
    objects = kept;
  }
  testing::WriteFile(dir / "untracked.json", rec.dump());
  const PipelineInputs in = LoadPipelineInputs(dir / "untracked.json");
  const SessionResults r = RunPipeline(in, {}, FastParams(), PbdVersion());
  ASSERT_EQ(r.subtasks.size(), 2u);
  ASSERT_TRUE(r.subtasks[0].X_WO_release.has_value());
  const SubtaskResult& peg = r.subtasks[1];
  EXPECT_EQ(peg.object.id, "peg");
  ASSERT_TRUE(peg.range.has_value());
  double worst = 0, deepest = 0;
  for (const RangePose& p : peg.range->poses) {
    for (const ObjectPose& op : truth.demo.frames.at(static_cast<size_t>(p.frame)).objects) {
      if (op.object_id == "peg") worst = std::max(worst, AxisError(MeshOf(in, "peg"), p.X_WO, op.X_WO));
    }
    deepest = std::max(deepest, p.penetration);
  }
  std::printf("[ report   ] peg tracked with the receptacle where subtask 1 left it: worst %.2f mm, deepest penetration %.3f mm\n",
              1e3 * worst, 1e3 * deepest);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(deepest, 0.0005);
  // The receptacle's release pose is what the peg's insertion found it at: the digest of subtask 2
  // depends on it, so a change to subtask 1 cannot leave subtask 2 reused.
  PipelineRunReport same;
  RunPipeline(in, {}, FastParams(), PbdVersion(), &r, &same);
  EXPECT_EQ(same.reused, (std::vector<int>{1, 2}));
  SessionResults moved = r;  // as if subtask 1 had put the receptacle 1 cm further along x
  moved.subtasks[0].X_WO_release->translation().x() += 0.01;
  PipelineRunReport report;
  RunPipeline(in, {}, FastParams(), PbdVersion(), &moved, &report);
  EXPECT_EQ(report.reused, std::vector<int>{1});
  EXPECT_EQ(report.recomputed, std::vector<int>{2});
}

// Acceptance (issue 6): Version 1 pick-and-place from light-stripe images before and after the task
// recovers the final object pose within 5 mm and 3°; the hand's motion alone (drifting tracker)
// does not.
TEST(RangeAnalysisTest, Version1RecoversTheFinalPoseOfAPickAndPlace) {
  const std::filesystem::path dir = testing::MakeTempDir("range_v1");
  SynthOptions options;
  options.subtasks = 1;
  options.seed = 5;
  options.drift_rate = 0.004;
  options.range_images = "version1";
  RunSynth(options, dir / "v1.json");
  RandomTaskOptions o;
  o.subtasks = 1;
  o.kinds = {ManipulationKind::kPickAndPlace};
  o.seed = 5;
  o.drift_rate = 0.004;
  TaskSynthesisParams params = MakeRandomTaskParams(o);
  params.track_objects = false;
  const SynthesizedTask truth = MakeTaskDemonstration(params);
  const PipelineInputs in = LoadPipelineInputs(dir / "v1.json");
  ASSERT_FALSE(in.demo.objects[0].X_WO_after.has_value());  // left to the analysis
  const SessionResults r = RunPipeline(in, {}, FastParams(), PbdVersion());
  ASSERT_EQ(r.subtasks.size(), 1u);
  const SubtaskResult& s = r.subtasks[0];
  ASSERT_TRUE(s.range.has_value());
  EXPECT_EQ(s.range->version, 1);
  ASSERT_EQ(s.range->poses.size(), 2u);
  EXPECT_EQ(s.range->poses[0].frame, 0);
  EXPECT_EQ(s.range->poses[1].frame, static_cast<int>(in.demo.frames.size()) - 1);
  const Eigen::Isometry3d& X_true = truth.truth.subtasks[0].X_WO_after;
  const double err = (s.X_WO_release->translation() - X_true.translation()).norm();
  const double tilt = RadToDeg(std::acos(std::min(1.0, s.X_WO_release->linear().col(2).dot(X_true.linear().col(2)))));
  const double carried = (s.range->poses[1].X_WO_initial.translation() - X_true.translation()).norm();
  std::printf("[ report   ] version 1 in the pipeline: final %.2f mm, %.2f deg (carried by the hand alone %.2f mm)\n", 1e3 * err,
              tilt, 1e3 * carried);
  EXPECT_LT(err, 0.005);
  EXPECT_LT(tilt, 3.0);
  EXPECT_GT(carried, 0.005);
  EXPECT_LT((s.X_WO_grasp->translation() - truth.truth.subtasks[0].X_WO_before.translation()).norm(), 0.002);
}

// The range images are inputs of the results: editing one changes the recording's content hash (the
// session goes stale); without range images the hash is the recording file's own.
TEST(RangeAnalysisTest, AnEditedRangeImageChangesTheContentHash) {
  const std::filesystem::path dir = testing::MakeTempDir("range_hash");
  SynthOptions options;
  options.subtasks = 1;
  options.range_images = "version1";
  RunSynth(options, dir / "v1.json");
  const std::string before = LoadPipelineInputs(dir / "v1.json").content_hash;
  EXPECT_EQ(LoadPipelineInputs(dir / "v1.json").content_hash, before);
  RangeImage image = LoadRangeImage(dir / "v1_range/frame_0000.json");
  image.depth[100] = std::nanf("");
  SaveRangeImage(image, dir / "v1_range/frame_0000.json");
  EXPECT_NE(LoadPipelineInputs(dir / "v1.json").content_hash, before);
  options.range_images.clear();
  RunSynth(options, dir / "plain.json");
  EXPECT_EQ(LoadPipelineInputs(dir / "plain.json").content_hash, CalcFileHash(dir / "plain.json"));
}

// Bad range data: clear errors naming the frame, or warnings — never a crash.
TEST(RangeAnalysisTest, BadRangeImagesAreClearErrorsOrWarnings) {
  const std::filesystem::path dir = testing::MakeTempDir("range_bad");
  SynthOptions options;
  options.scenario = "chapter8_peg_insertion";
  options.range_images = "version2";
  RunSynth(options, dir / "c8.json");
  const std::string text = testing::ReadFile(dir / "c8.json");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    testing::WriteFile(dir / "edited.json", t);
    return dir / "edited.json";
  };
  const auto error_of = [](const std::filesystem::path& p) {
    try {
      RunPipeline(LoadPipelineInputs(p), {}, FastParams(), PbdVersion());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of(with("c8_range/frame_0003.json", "c8_range/missing.json")),
              HasSubstr("frames[3].range_image: cannot read"));
  EXPECT_THAT(error_of(with("c8_range/frame_0003.json", "../outside.json")), HasSubstr("outside"));
  // A sidecar whose size does not match its depth file, at a frame the tracking reads (one outside
  // every manipulation is hashed, not decoded).
  std::string sidecar = testing::ReadFile(dir / "c8_range/frame_0012.json");
  sidecar.replace(sidecar.find("\"width\": 320"), 12, "\"width\": 640");
  testing::WriteFile(dir / "c8_range/bad_size.json", sidecar);
  EXPECT_THAT(error_of(with("c8_range/frame_0012.json", "c8_range/bad_size.json")),
              HasSubstr("frames[12].range_image: " + (dir / "c8_range/bad_size.json").string() + ": depth 'frame_0012.png': expected 640x240"));
  // In one run: range images at some frames of the receptacle's manipulation only (not used, said
  // so), and an image with no valid pixel inside the peg's (that frame keeps the tracker's pose).
  RangeImage empty = LoadRangeImage(dir / "c8_range/frame_0040.json");
  std::fill(empty.depth.begin(), empty.depth.end(), std::nanf(""));
  SaveRangeImage(empty, dir / "c8_range/empty.json");
  std::string edited = text;
  for (int f = 10; f < 20; ++f) {
    char ref[64];
    std::snprintf(ref, sizeof(ref), ", \"range_image\": \"c8_range/frame_%04d.json\"", f);
    const size_t at = edited.find(ref);
    ASSERT_NE(at, std::string::npos) << ref;
    edited.erase(at, std::strlen(ref));
  }
  const std::string frame40 = "c8_range/frame_0040.json";
  edited.replace(edited.find(frame40), frame40.size(), "c8_range/empty.json");
  testing::WriteFile(dir / "sparse.json", edited);
  const SessionResults r = RunPipeline(LoadPipelineInputs(dir / "sparse.json"), {}, FastParams(), PbdVersion());
  ASSERT_EQ(r.subtasks.size(), 2u);
  EXPECT_FALSE(r.subtasks[0].range.has_value());
  EXPECT_THAT(::testing::PrintToString(r.subtasks[0].warnings), HasSubstr("range images not used"));
  const SubtaskResult& peg = r.subtasks[1];
  ASSERT_TRUE(peg.range.has_value());
  int kept = 0;
  for (const RangePose& p : peg.range->poses) kept += p.refined ? 0 : 1;
  EXPECT_EQ(kept, 1);
  EXPECT_THAT(::testing::PrintToString(peg.warnings), HasSubstr("range tracking: "));
}

}  // namespace
}  // namespace pbd
