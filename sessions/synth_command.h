#pragma once
// `pbd synth`: write a synthesised N-task demonstration (core/task_synthesizer.h) as a
// pbd-recording-json file and its ground truth as `<stem>.truth.json` beside it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pbd {

struct SynthOptions {
  int subtasks = 3;                              // N ≥ 1
  /// Manipulation kinds drawn from, by name: "pick_and_place", "insert", "screw" (empty: all three).
  std::vector<std::string> kinds{"pick_and_place"};
  double rate = 4.5;                             // Hz
  double noise_scale = 1;                        // × default sensor noise (0: none)
  double pause_probability = 0;                  // per reach, a momentary mid-reach pause
  double drop_probability = 0;                   // per sample, a dropped sample
  double drift_rate = 0;                         // m/s, tracker position drift
  double duration_scale = 1;                     // > 1: a slower demonstration
  bool track_objects = true;                     // every object's pose at every frame
  std::uint32_t seed = 1;
  std::string scenario;                          // a bundled scenario (MakeScenarioParams); the other options then only name it
  std::string name;                              // recording name (empty: the output file's stem)
  /// "" none; "version1": simulated light-stripe range images before and after a 1-task (Kang §3.1,
  /// §6.3.1; the objects' poses only before, the moved object's after pose left to the analysis);
  /// "version2": a simulated multibaseline-stereo range image at every frame (§3.2, §6.5.2; the moved
  /// object's pose left out inside its manipulation, for the tracking to find).
  std::string range_images;
};

struct SynthesizedTask;

/// Writes simulated range images of `task`'s scene (its objects at their true poses on a 1.5 m
/// table, core/range_simulation.h) beside `out_recording`, in the folder `<stem>_range/`, references
/// them from the frames and removes the object poses they are to recover (SynthOptions::
/// range_images). Throws InputError for an unknown mode, "version1" with more than one subtask, or an
/// unwritable folder.
void AddSimulatedRangeImages(const std::string& mode, const std::filesystem::path& out_recording, SynthesizedTask* task);

/// Synthesises and writes the recording to `out_recording` (SaveRecordingJson) and the ground truth
/// to `<out_recording without extension>.truth.json`; returns the two paths written, recording first.
/// Throws InputError for a bad option (an unknown kind, N < 1, a bad rate, ...) or an unwritable path.
std::vector<std::filesystem::path> RunSynth(const SynthOptions& options, const std::filesystem::path& out_recording);

}  // namespace pbd
