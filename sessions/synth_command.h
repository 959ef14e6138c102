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
};

/// Synthesises and writes the recording to `out_recording` (SaveRecordingJson) and the ground truth
/// to `<out_recording without extension>.truth.json`; returns the two paths written, recording first.
/// Throws InputError for a bad option (an unknown kind, N < 1, a bad rate, ...) or an unwritable path.
std::vector<std::filesystem::path> RunSynth(const SynthOptions& options, const std::filesystem::path& out_recording);

}  // namespace pbd
