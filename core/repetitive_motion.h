#pragma once
// Detection and localisation of repetitive motion with the spectrogram (Kang §6.7): a series of
// small-support Fourier transforms of the fingertip polygon area profile, one centred at each
// frame; within each manipulation phase the highest-frequency peak above the spectrum's mean
// magnitude and above F_min = P_min / M marks the frame repetitive. Screw-turning becomes a skill
// hint (turns, axis, duration) for the translator. FFT: Eigen's unsupported FFT module (kissfft;
// core may not use OpenCV). Choices the thesis leaves open: docs/task-analysis.md.
#include <string>
#include <vector>
#include <Eigen/Core>
#include "core/demonstration.h"
#include "core/motion_profiles.h"
#include "core/segmentation.h"

namespace pbd {

struct RepetitiveMotionParams {
  int window = 19;              // frames, odd (Kang §6.7: 19)
  int ignored_low_bins = 2;     // the DC and the first non-zero frequency are ignored
  int min_peaks = 3;            // P_min of F_min = P_min / M
  /// A peak must exceed this multiple of the mean magnitude of the window's whole spectrum (Kang:
  /// "higher than ... the average magnitude of the entire spectrum at that point"; 1 is the literal
  /// reading, the default 2.5 rejects glove noise — docs/task-analysis.md).
  double mean_factor = 2.5;
  /// And its amplitude (2|X_k| / Σw) must reach this fraction of the window's mean area, so that a
  /// constant grip with sensor noise shows no peak (m²/m², docs/task-analysis.md).
  double min_relative_amplitude = 0.01;
  /// A repetitive interval is a run of at least this many consecutive repetitive frames.
  int min_run_frames = 3;
};

/// Magnitude spectrogram: magnitude[f][k] for frame f and bin k = 0..window/2, frequency k / window
/// cycles per frame. Each window is centred on its frame (ends: the nearest sample repeated), its
/// mean removed and a Hann taper applied.
struct Spectrogram {
  int window = 0;
  std::vector<std::vector<double>> magnitude;
  int bins() const { return window / 2 + 1; }
};

/// Throws InputError when window is even or < 5, or the signal has a non-finite value ("area at
/// frame 12: expected a finite number, got nan").
Spectrogram CalcSpectrogram(const std::vector<double>& signal, int window);

/// The significant peak at one frame of a manipulation phase.
struct SpectralPeak {
  int frame = 0;
  int bin = 0;
  double cycles_per_frame = 0;
  double magnitude = 0;
  double mean_magnitude = 0;   // of the whole spectrum at this frame
};

/// One detected repetitive interval.
struct RepetitiveInterval {
  int subtask = 1;             // 1-based
  FrameRange frames;           // consecutive repetitive frames inside the manipulation phase
  double cycles_per_frame = 0; // median peak frequency over the interval
  double frequency_hz = 0;     // the same over the phase's mean frame interval
  double duration_s = 0;       // time from the first to the last frame of the interval
};

struct RepetitiveMotionResult {
  Spectrogram spectrogram;
  std::vector<SpectralPeak> peaks;           // every frame with a significant peak
  std::vector<RepetitiveInterval> intervals;
  std::vector<std::string> warnings;         // e.g. a manipulation phase shorter than the window
};

/// Kang §6.7 on profiles.area over the manipulation phases of `segmentation` (M = frames of the
/// phase, grasp to ungrasp inclusive). Throws InputError for bad params (window as above,
/// ignored_low_bins < 1, min_peaks < 1, mean_factor < 0) or a segmentation whose frames lie outside
/// the profiles. An empty segmentation gives no intervals and a warning.
RepetitiveMotionResult FindRepetitiveMotion(const MotionProfiles& profiles, const Segmentation& segmentation,
                                            const RepetitiveMotionParams& params = {});

/// Skill hint for the translator: a screw-turning interval.
struct ScrewSkillHint {
  int subtask = 1;
  FrameRange frames;
  double turns = 0;            // repetitions: frequency × duration (one turning stroke per cycle)
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();  // unit screw axis, W, sign with axis·z ≥ 0
  double duration_s = 0;
  double frequency_hz = 0;
  double rms_roll = 0;         // rad, RMS wrist rotation about the axis from its interval mean
};

/// Each repetitive interval as a screw hint: the axis is the principal direction of the hand's
/// frame-to-frame rotation vectors over the interval (the wrist turns about the screw axis). Throws
/// InputError when an interval lies outside demo.frames.
std::vector<ScrewSkillHint> MakeScrewSkillHints(const Demonstration& demo, const RepetitiveMotionResult& result);

}  // namespace pbd
