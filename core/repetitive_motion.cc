#include "core/repetitive_motion.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <unsupported/Eigen/FFT>

#include "core/error.h"
#include "core/units.h"

namespace pbd {
namespace {

void CheckWindow(int window) {
  if (window < 5 || window % 2 == 0) {
    throw InputError("spectrogram: window: expected an odd number of frames ≥ 5, got " + std::to_string(window));
  }
}

}  // namespace

Spectrogram CalcSpectrogram(const std::vector<double>& signal, int window) {
  CheckWindow(window);
  for (size_t i = 0; i < signal.size(); ++i) {
    if (!std::isfinite(signal[i])) {
      throw InputError("area at frame " + std::to_string(i) + ": expected a finite number, got " + FormatNumber(signal[i]));
    }
  }
  Spectrogram s;
  s.window = window;
  const int n = static_cast<int>(signal.size());
  const int half = window / 2;
  std::vector<double> taper(static_cast<size_t>(window));
  for (int i = 0; i < window; ++i) taper[static_cast<size_t>(i)] = 0.5 - 0.5 * std::cos(2 * kPi * (i + 1) / (window + 1));
  Eigen::FFT<double> fft;
  std::vector<double> buf(static_cast<size_t>(window));
  std::vector<std::complex<double>> spec;
  s.magnitude.assign(signal.size(), std::vector<double>(static_cast<size_t>(s.bins()), 0.0));
  for (int f = 0; f < n; ++f) {
    // Kang §6.7: a small-support Fourier transform centred on each frame.
    double mean = 0;
    for (int i = 0; i < window; ++i) {
      const int j = std::clamp(f - half + i, 0, n - 1);
      buf[static_cast<size_t>(i)] = signal[static_cast<size_t>(j)];
      mean += signal[static_cast<size_t>(j)];
    }
    mean /= window;
    for (int i = 0; i < window; ++i) buf[static_cast<size_t>(i)] = (buf[static_cast<size_t>(i)] - mean) * taper[static_cast<size_t>(i)];
    fft.fwd(spec, buf);
    std::vector<double>& row = s.magnitude[static_cast<size_t>(f)];
    for (int k = 0; k < s.bins(); ++k) row[static_cast<size_t>(k)] = std::abs(spec[static_cast<size_t>(k)]);
  }
  return s;
}

RepetitiveMotionResult FindRepetitiveMotion(const MotionProfiles& profiles, const Segmentation& segmentation,
                                            const RepetitiveMotionParams& params) {
  CheckWindow(params.window);
  if (params.ignored_low_bins < 1) throw InputError("repetitive motion: ignored_low_bins: expected ≥ 1");
  if (params.min_peaks < 1) throw InputError("repetitive motion: min_peaks: expected ≥ 1");
  if (!(params.mean_factor >= 0)) throw InputError("repetitive motion: mean_factor: expected ≥ 0");
  RepetitiveMotionResult out;
  out.spectrogram = CalcSpectrogram(profiles.area, params.window);
  const int n = static_cast<int>(profiles.area.size());
  if (segmentation.empty()) out.warnings.push_back("repetitive motion: no manipulation phase (empty segmentation)");
  double taper_sum = 0;
  for (int i = 0; i < params.window; ++i) taper_sum += 0.5 - 0.5 * std::cos(2 * kPi * (i + 1) / (params.window + 1));
  for (size_t s = 0; s < segmentation.subtasks.size(); ++s) {
    const SubtaskFrames& st = segmentation.subtasks[s];
    const int subtask = static_cast<int>(s) + 1;
    if (st.grasp < 0 || st.ungrasp >= n || st.ungrasp <= st.grasp) {
      throw InputError("repetitive motion: subtask " + std::to_string(subtask) + ": grasp " + std::to_string(st.grasp) +
                       " and ungrasp " + std::to_string(st.ungrasp) + ": expected 0 ≤ grasp < ungrasp < " + std::to_string(n));
    }
    // Kang §6.7 condition 2: the manipulation phase, M frames (grasp to ungrasp inclusive).
    const int M = st.ungrasp - st.grasp + 1;
    if (M < params.window) {
      out.warnings.push_back("subtask " + std::to_string(subtask) + ": manipulation phase of " + std::to_string(M) +
                             " frames is shorter than the " + std::to_string(params.window) + "-frame window");
    }
    const double f_min = static_cast<double>(params.min_peaks) / M;  // F_min = P_min / M (cycles per frame)
    std::vector<SpectralPeak> phase_peaks;
    for (int f = st.grasp; f <= st.ungrasp; ++f) {
      const std::vector<double>& row = out.spectrogram.magnitude[static_cast<size_t>(f)];
      double mean = 0;
      for (double m : row) mean += m;
      mean /= static_cast<double>(row.size());
      double area_mean = 0;
      for (int i = -params.window / 2; i <= params.window / 2; ++i) area_mean += profiles.area[static_cast<size_t>(std::clamp(f + i, 0, n - 1))];
      area_mean /= params.window;
      // Condition 3: the highest-frequency local peak above the thresholds (conditions 1 and F_min).
      for (int k = out.spectrogram.bins() - 1; k >= params.ignored_low_bins; --k) {
        const double m = row[static_cast<size_t>(k)];
        const double left = row[static_cast<size_t>(k - 1)];
        const double right = k + 1 < out.spectrogram.bins() ? row[static_cast<size_t>(k + 1)] : 0.0;
        const double freq = static_cast<double>(k) / params.window;
        if (freq < f_min) break;
        const bool is_peak = m > left && m >= right;
        const double amplitude = 2 * m / taper_sum;
        if (is_peak && m > params.mean_factor * mean && amplitude >= params.min_relative_amplitude * area_mean) {
          phase_peaks.push_back({f, k, freq, m, mean});
          break;
        }
      }
    }
    // Runs of consecutive repetitive frames.
    size_t i = 0;
    while (i < phase_peaks.size()) {
      size_t j = i;
      while (j + 1 < phase_peaks.size() && phase_peaks[j + 1].frame == phase_peaks[j].frame + 1) ++j;
      const int run = static_cast<int>(j - i + 1);
      if (run >= params.min_run_frames) {
        RepetitiveInterval iv;
        iv.subtask = subtask;
        iv.frames = {phase_peaks[i].frame, phase_peaks[j].frame};
        std::vector<double> fr;
        for (size_t k = i; k <= j; ++k) fr.push_back(phase_peaks[k].cycles_per_frame);
        std::nth_element(fr.begin(), fr.begin() + static_cast<long>(fr.size() / 2), fr.end());
        iv.cycles_per_frame = fr[fr.size() / 2];
        const double dt = (profiles.t[static_cast<size_t>(st.ungrasp)] - profiles.t[static_cast<size_t>(st.grasp)]) / (M - 1);
        iv.frequency_hz = iv.cycles_per_frame / dt;
        iv.duration_s = profiles.t[static_cast<size_t>(iv.frames.last)] - profiles.t[static_cast<size_t>(iv.frames.first)];
        out.intervals.push_back(iv);
      }
      i = j + 1;
    }
    out.peaks.insert(out.peaks.end(), phase_peaks.begin(), phase_peaks.end());
  }
  return out;
}

std::vector<ScrewSkillHint> MakeScrewSkillHints(const Demonstration& demo, const RepetitiveMotionResult& result) {
  std::vector<ScrewSkillHint> out;
  const int n = static_cast<int>(demo.frames.size());
  for (const RepetitiveInterval& iv : result.intervals) {
    if (iv.frames.first < 0 || iv.frames.last >= n || iv.frames.empty()) {
      throw InputError("screw hint: interval " + std::to_string(iv.frames.first) + ".." + std::to_string(iv.frames.last) +
                       ": expected frames inside the " + std::to_string(n) + "-frame demonstration");
    }
    ScrewSkillHint h;
    h.subtask = iv.subtask;
    h.frames = iv.frames;
    h.duration_s = iv.duration_s;
    h.frequency_hz = iv.frequency_hz;
    h.turns = iv.frequency_hz * iv.duration_s;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    std::vector<Eigen::Vector3d> rot;  // rotation vectors of each frame relative to the first (W)
    const Eigen::Matrix3d R0 = demo.frames[static_cast<size_t>(iv.frames.first)].X_WH.linear();
    for (int f = iv.frames.first; f <= iv.frames.last; ++f) {
      const Eigen::AngleAxisd a(demo.frames[static_cast<size_t>(f)].X_WH.linear() * R0.transpose());
      rot.push_back(a.angle() * a.axis());
      if (f > iv.frames.first) {
        const Eigen::AngleAxisd d(demo.frames[static_cast<size_t>(f)].X_WH.linear() *
                                  demo.frames[static_cast<size_t>(f - 1)].X_WH.linear().transpose());
        const Eigen::Vector3d w = d.angle() * d.axis();
        S += w * w.transpose();
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
    Eigen::Vector3d axis = es.eigenvectors().col(2);
    if (!(axis.norm() > 0.5)) axis = Eigen::Vector3d::UnitZ();
    if (axis.z() < 0) axis = -axis;
    h.axis_W = axis.normalized();
    double mean = 0;
    for (const Eigen::Vector3d& r : rot) mean += r.dot(h.axis_W);
    mean /= static_cast<double>(rot.size());
    double ss = 0;
    for (const Eigen::Vector3d& r : rot) ss += (r.dot(h.axis_W) - mean) * (r.dot(h.axis_W) - mean);
    h.rms_roll = std::sqrt(ss / static_cast<double>(rot.size()));
    out.push_back(h);
  }
  return out;
}

}  // namespace pbd
