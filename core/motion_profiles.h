#pragma once
// Motion profiles of a demonstration (Kang §4.3.2–4.3.3, §4.4.2, §6.3.3): per frame the fingertip
// polygon (area, centroid, normal, frame), the hand speed, the volume sweep rate (area × speed) and
// the average finger flexion. Raw values in SI units; normalised-to-max-1 copies for display.
// docs/segmentation.md states the choices the thesis leaves open (speed point, derivative).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/demonstration.h"
#include "core/hand_model.h"

namespace pbd {

/// The fingertip polygon of one posture (Kang §4.3.3, Fig. 8). All in the frame of the input points.
struct FingertipPolygon {
  double area = 0;                                   // m², eqs. (1)–(3)
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();     // centroid C_a, eq. (4) (thumb weight 4)
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();      // unit normal of the best-fit plane, away from the hand
  /// Polygon frame A: origin C_a, z = n, x = the unit vector from C_a towards the thumb tip projected
  /// into the plane, y = z × x. Identity rotation when the thumb tip lies on the normal through C_a.
  Eigen::Isometry3d X_A = Eigen::Isometry3d::Identity();
};

/// Kang §4.3.3: the polygon of the fingertips P1 (thumb) .. P5 (little), given in any one frame, and a
/// point inside the hand (e.g. the palm contact point p_HP) in the same frame, used only to orient the
/// normal: n points from the hand towards the fingertips' side, i.e. n · (C_a − p_hand) ≥ 0 (when that
/// dot product is 0 the smallest-singular-vector sign from the SVD is kept, made deterministic by
/// n · (P1 − C_a) × (P2 − C_a) ≥ 0). Never throws; degenerate (coincident) tips give area 0.
FingertipPolygon CalcFingertipPolygon(const std::array<Eigen::Vector3d, kNumDigits>& p_F,
                                      const Eigen::Vector3d& p_hand);

/// Kang §4.3.3 eq. (2): Heron's formula for the triangle with side lengths a, b, c (m → m²). The
/// radicand, negative only by rounding for a degenerate triangle, is taken as 0.
double CalcHeronArea(double a, double b, double c);

struct MotionProfileParams {
  /// Smallest time step (s) between frames accepted; frames must be strictly increasing in time.
  double min_time_step = 1e-6;
  /// Time window (s) of the hand-velocity derivative (CalcVelocity with a window): a local
  /// least-squares quadratic over the samples within ±window/2 of each frame, and never fewer than
  /// the frame's two neighbours. Defined in seconds so the speed's noise floor is the same at every
  /// sampling rate; at ≤ 5 Hz (samples ≥ 0.2 s apart) it is the three-point difference.
  /// ≤ 0: always the three-point difference.
  double velocity_window_s = 0.2;
};

/// Per-frame motion profiles. Vectors all have one entry per frame.
struct MotionProfiles {
  std::vector<double> t;                          // s
  /// Hand speed (m/s): speed of the palm (hand-frame H) origin in world, |d p_WH / dt| by the
  /// windowed derivative of CalcVelocity (MotionProfileParams::velocity_window_s) on the actual
  /// timestamps.
  std::vector<double> speed;
  std::vector<double> area;                       // fingertip polygon area (m²)
  std::vector<double> volume_sweep_rate;          // area × speed (m³/s), Kang §4.4.2
  std::vector<Eigen::Vector3d> p_WC;              // fingertip polygon centroid in world (m)
  std::vector<Eigen::Vector3d> n_W;               // fingertip polygon normal in world (unit)
  std::vector<Eigen::Isometry3d> X_WA;            // fingertip polygon frame in world
  /// Average flexion (rad) per digit, [frame][digit-1]: thumb CMC flexion, MCP, IP; fingers MCP, PIP,
  /// DIP (abduction excluded) — Kang §6.3.3, Fig. 53(a).
  std::vector<std::array<double, kNumDigits>> flexion_per_digit;
  std::vector<double> flexion;                    // mean of the 15 flexion angles (rad)
  /// 1 / flexion (1/rad), Fig. 53(b); NaN where the mean flexion is ≤ 1e-6 rad.
  std::vector<double> flexion_reciprocal;

  // Display copies: each divided by its largest finite value (Kang §4.4.3: "normalized such that its
  // maximum is 1"); left equal to the raw values (all zero) when that maximum is not positive.
  std::vector<double> speed_normalized;
  std::vector<double> area_normalized;
  std::vector<double> volume_sweep_rate_normalized;
  std::vector<double> flexion_reciprocal_normalized;

  int size() const { return static_cast<int>(t.size()); }
};

/// Profiles of every frame of `demo`. Throws InputError when there are fewer than 2 frames or the
/// timestamps are not finite and increasing by at least params.min_time_step ("frame 7: time ...").
MotionProfiles CalcMotionProfiles(const Demonstration& demo, const HandModel& model,
                                  const MotionProfileParams& params = {});

/// Profiles from given time, speed and area series (the rest left empty); computes the volume sweep
/// rate and the normalised copies. For tests, benchmarks and recordings that carry profiles only.
/// Throws InputError when the sizes differ or the times are not finite and strictly increasing.
MotionProfiles MakeMotionProfilesFromSeries(const std::vector<double>& t,
                                            const std::vector<double>& speed,
                                            const std::vector<double>& area);

/// Hand velocity (m/s) of positions p sampled at strictly increasing times t: the three-point
/// non-uniform central difference (exact for quadratics) at interior samples, one-sided first
/// differences at the ends. Uneven steps and dropped samples (gaps) use the actual Δt. Requires
/// t.size() == p.size() ≥ 2 (throws InputError otherwise).
std::vector<Eigen::Vector3d> CalcVelocity(const std::vector<double>& t,
                                          const std::vector<Eigen::Vector3d>& p);

/// Hand velocity (m/s) over a time window (s): at each sample the derivative at its own time of the
/// least-squares quadratic through the samples within ±window_s/2 of it, always including its
/// neighbours; where that makes at most three samples the formulas above are used unchanged (the
/// three-point difference, one-sided at the ends). Uneven steps and dropped samples use the actual
/// times. window_s ≤ 0 is the three-point version. Throws InputError as above.
std::vector<Eigen::Vector3d> CalcVelocity(const std::vector<double>& t,
                                          const std::vector<Eigen::Vector3d>& p, double window_s);

/// A copy of `v` divided by its largest finite value (unchanged when that is not positive).
std::vector<double> NormalizeToMaxOne(const std::vector<double>& v);

}  // namespace pbd
