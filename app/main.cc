// The `pbd` command: parses arguments, calls sessions, turns errors into one-line messages and
// exit codes (docs/cli.md):
//   0 success · 1 bad input (file, field, frame) · 2 usage error · 3 internal error.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "app/translator_commands.h"
#include "app/vision_commands.h"
#include "app/workflow_commands.h"
#include "core/error.h"
#include "io/file_util.h"
#include "io/grasp_hierarchy_json.h"
#include "io/recording.h"
#include "sessions/asset_generation.h"
#include "sessions/example_recordings.h"
#include "sessions/grasp_hierarchy_panel.h"
#include "sessions/grasp_report.h"
#include "render/renderer.h"
#include "sessions/recording_info.h"
#include "sessions/render_command.h"
#include "sessions/segment_report.h"
#include "sessions/synth_command.h"
#include "io/segmentation_json.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInternal = 3;

// How a recording is read: the options every command that reads one takes.
struct RecordingArgs {
  std::string joint_map;
  int sequence = -1;

  void AddTo(CLI::App* cmd) {
    cmd->add_option("--joint-map", joint_map, "Joint map (JSON) for a joint-angle stream in another skeleton's names");
    cmd->add_option("--sequence", sequence, "Which sequence of a multi-sequence joint stream (e.g. a demo number)")
        ->check(CLI::NonNegativeNumber);
  }
  pbd::RecordingLoadOptions ToLoadOptions() const {
    pbd::RecordingLoadOptions options;
    if (!joint_map.empty()) options.joint_map = joint_map;
    if (sequence >= 0) options.sequence = sequence;
    return options;
  }
};

struct InfoArgs {
  std::string recording;
  RecordingArgs load;
};

struct SegmentArgs {
  std::string recording;
  RecordingArgs load;
  std::string out;
  double delta_s = pbd::SegmentationParams{}.delta_s;
  double smoothing_s = pbd::SegmentationParams{}.smoothing_sigma_s;
};

struct AssetArgs {
  std::string out_dir;
};

int Run(int argc, char** argv) {
  CLI::App app{"PBD Workbench: program a robot from a human demonstration (Kang, CMU thesis)."};
  app.set_version_flag("--version", std::string("pbd ") + PBD_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 success, 1 bad input, 2 usage error, 3 internal error.\n"
             "Run 'pbd <command> --help' for a command's options.");

  InfoArgs info;
  CLI::App* info_cmd = app.add_subcommand(
      "info", "Describe a recording: frames, rate, duration, objects, joint ranges, warnings.");
  info_cmd->add_option("recording", info.recording,
                       "Recording: .json (pbd-recording or pbd-glove-export manifest) or .csv "
                       "(landmarks, or a joint stream with --joint-map)")
      ->required();
  info.load.AddTo(info_cmd);

  SegmentArgs seg;
  CLI::App* seg_cmd = app.add_subcommand(
      "segment",
      "Segment a recording into pregrasp / grasp / manipulation / ungrasp / depart phases (Kang §4.4): "
      "breakpoints with their confidence, the frame classification of Tables 1-2.");
  seg_cmd->add_option("recording", seg.recording, "Recording (any format `pbd info` reads)")->required();
  seg_cmd->add_option("-o,--out", seg.out, "Write the segmentation as JSON (docs/segmentation.md)");
  seg.load.AddTo(seg_cmd);
  seg_cmd->add_option("--delta", seg.delta_s, "δ of L_exp,δ in seconds (speed/VSR minima latency)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  seg_cmd->add_option("--smoothing", seg.smoothing_s, "Gaussian smoothing σ of speed and VSR in seconds (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  pbd::SynthOptions synth;
  std::string synth_out;
  std::string synth_kinds;
  CLI::App* synth_cmd = app.add_subcommand(
      "synth",
      "Write a synthesized N-task demonstration with ground truth (<out>.truth.json beside it): "
      "minimum-jerk reaches, preshape, grasp/ungrasp rests, pick-and-place / insert / screw manipulations.");
  synth_cmd->add_option("out", synth_out, "Recording to write (.json)")->required();
  synth_cmd->add_option("-n,--subtasks", synth.subtasks, "Number of subtasks N")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  synth_cmd->add_option("--kinds", synth_kinds,
                        "Manipulation kinds, comma-separated: pick_and_place,insert,screw (default: pick_and_place; "
                        "'all' for all three)");
  synth_cmd->add_option("--rate", synth.rate, "Sampling rate in Hz")->capture_default_str()->check(CLI::PositiveNumber);
  synth_cmd->add_option("--noise", synth.noise_scale, "Sensor noise, times the default (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  synth_cmd->add_option("--seed", synth.seed, "Random seed")->capture_default_str();
  synth_cmd->add_option("--pause", synth.pause_probability, "Probability of a momentary mid-reach pause")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  synth_cmd->add_option("--drops", synth.drop_probability, "Probability that a sample is dropped")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  synth_cmd->add_option("--drift", synth.drift_rate, "Tracker position drift in m/s")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  synth_cmd->add_option("--tempo", synth.duration_scale, "Duration scale (> 1: a slower demonstration)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  synth_cmd->add_flag("!--no-object-tracking", synth.track_objects,
                      "Objects only before/after the task (the Version 1 system, §3.1)");
  synth_cmd->add_option("--name", synth.name, "Recording name (default: the file's stem)");
  synth_cmd->add_option("--range-images", synth.range_images,
                        "Also write simulated range images beside the recording and leave out the object poses they "
                        "are to recover: version1 (light stripe, before and after a 1-task, Kang §3.1) or version2 "
                        "(multibaseline stereo at every frame, §3.2)")
      ->check(CLI::IsMember({"version1", "version2"}));
  synth_cmd->add_option("--scenario", synth.scenario,
                        "A bundled scenario instead of random subtasks: chapter8_peg_insertion (Kang §8.2) or "
                        "four_task_screw");

  std::string render_recording, render_out, render_renderer = "egl", render_camera = "iso";
  int render_frame = -1;
  double render_time = -1;
  pbd::RenderFrameOptions render_options;
  RecordingArgs render_load;
  CLI::App* render_cmd = app.add_subcommand(
      "render", "Draw one frame of a recording (hand model and objects) off-screen into a PNG.");
  render_cmd->add_option("recording", render_recording, "Recording (any format `pbd info` reads)")->required();
  render_load.AddTo(render_cmd);
  render_cmd->add_option("-o,--out", render_out, "PNG to write")->required();
  auto* frame_opt = render_cmd->add_option("--frame", render_frame, "Frame index (default: the middle frame)")
                        ->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--time", render_time, "Time in seconds (the nearest frame)")
      ->check(CLI::NonNegativeNumber)
      ->excludes(frame_opt);
  render_cmd->add_option("--renderer", render_renderer, "egl (OpenGL, default) or embree (CPU ray casting)")
      ->capture_default_str();
  render_cmd->add_option("--camera", render_camera, "Camera preset: iso, front, side or top")->capture_default_str();
  render_cmd->add_option("--width", render_options.width, "Image width in pixels")->capture_default_str();
  render_cmd->add_option("--height", render_options.height, "Image height in pixels")->capture_default_str();

  std::string contacts;
  CLI::App* grasp_cmd = app.add_subcommand(
      "grasp",
      "Static grasp analysis from contact points (Kang §5.7.1): contact web, virtual fingers, grasp "
      "type, opposition spaces, printed as §5.8.3 does.");
  grasp_cmd->add_option("contacts", contacts, "Contact points (JSON, docs/grasp-recognition.md)")->required();
  std::string hierarchy_out;
  grasp_cmd->add_option("--hierarchy", hierarchy_out,
                        "Also write the grasp abstraction hierarchy (Kang §5.8) as JSON (pbd-grasp-hierarchy)");

  AssetArgs assets;
  CLI::App* assets_cmd = app.add_subcommand(
      "generate-assets",
      "Regenerate the project's authored assets: the thesis's objects (objects/) and the example "
      "recordings (recordings/).");
  assets_cmd->add_option("--assets", assets.out_dir, "Assets folder to write into (e.g. assets)")
      ->required();

  const auto workflow = pbd::app::AddWorkflowCommands(&app);
  const auto translator = pbd::app::AddTranslatorCommands(&app);
  const auto vision = pbd::app::AddVisionCommands(&app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }

  if (const int code = pbd::app::RunWorkflowCommand(*workflow); code >= 0) return code;
  if (const int code = pbd::app::RunTranslatorCommand(*translator); code >= 0) return code;
  if (const int code = pbd::app::RunVisionCommand(*vision); code >= 0) return code;
  if (info_cmd->parsed()) {
    const pbd::RecordingLoadOptions options = info.load.ToLoadOptions();
    const pbd::RecordingInfo result = pbd::CalcRecordingInfo(info.recording, options);
    std::cout << pbd::FormatRecordingInfo(result);
    return kExitOk;
  }
  if (seg_cmd->parsed()) {
    const pbd::RecordingLoadOptions options = seg.load.ToLoadOptions();
    pbd::SegmentationParams params;
    params.delta_s = seg.delta_s;
    params.smoothing_sigma_s = seg.smoothing_s;
    const pbd::SegmentReport report = pbd::CalcSegmentReport(seg.recording, options, params);
    if (!seg.out.empty()) {
      pbd::SaveSegmentationJson(report.result, report.demo.name, seg.out);
    }
    std::cout << pbd::FormatSegmentReport(report);
    if (!seg.out.empty()) std::cout << "wrote " << seg.out << "\n";
    return kExitOk;
  }
  if (synth_cmd->parsed()) {
    if (synth_kinds == "all") {
      synth.kinds.clear();
    } else if (!synth_kinds.empty()) {
      synth.kinds.clear();
      std::string kind;
      for (char c : synth_kinds + ",") {
        if (c == ',') {
          if (!kind.empty()) synth.kinds.push_back(kind);
          kind.clear();
        } else {
          kind.push_back(c);
        }
      }
    }
    for (const auto& path : pbd::RunSynth(synth, synth_out)) std::cout << "wrote " << path.string() << "\n";
    return kExitOk;
  }
  if (render_cmd->parsed()) {
    if (render_frame >= 0) render_options.frame = render_frame;
    if (render_time >= 0) render_options.time = render_time;
    render_options.renderer = pbd::render::ParseRendererKind(render_renderer);
    render_options.camera = pbd::render::ParseCameraPreset(render_camera);
    const pbd::RenderFrameResult r =
        pbd::RenderRecordingFrame(render_recording, render_load.ToLoadOptions(), render_options, render_out);
    std::cout << "wrote " << render_out << " (frame " << r.frame << ", t = " << r.t << " s)\n";
    return kExitOk;
  }
  if (grasp_cmd->parsed()) {
    const pbd::GraspReport report = pbd::CalcGraspReport(contacts);
    std::cout << pbd::FormatGraspReport(report) << "\n" << pbd::FormatGraspHierarchyText(report);
    if (!hierarchy_out.empty()) {
      pbd::WriteFileAtomic(hierarchy_out, pbd::WriteGraspHierarchyJson(pbd::MakeGraspHierarchy(report)));
      std::cout << "wrote " << hierarchy_out << "\n";
    }
    return kExitOk;
  }
  if (assets_cmd->parsed()) {
    const std::filesystem::path root = assets.out_dir;
    pbd::GenerateObjectAssets(root);
    std::cout << "wrote " << (root / "objects").string() << "/\n";
    for (const auto& path : pbd::GenerateExampleRecordings(root / "recordings")) {
      std::cout << "wrote " << path.string() << "\n";
    }
    return kExitOk;
  }
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const pbd::InputError& e) {
    std::cerr << "pbd: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const pbd::render::RendererUnavailable& e) {
    std::cerr << "pbd: error: " << e.what() << " (try --renderer embree)\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "pbd: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
