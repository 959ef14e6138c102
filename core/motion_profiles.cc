#include "core/motion_profiles.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "core/error.h"

namespace pbd {
namespace {

void CheckTimes(const std::vector<double>& t, double min_step, const std::string& what) {
  for (size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      throw InputError(what + ": frame " + std::to_string(i) + ": time: expected a finite number, got " +
                       FormatNumber(t[i]));
    }
    if (i > 0 && !(t[i] > t[i - 1] && t[i] - t[i - 1] >= min_step)) {
      throw InputError(what + ": frame " + std::to_string(i) + ": time " + FormatNumber(t[i]) +
                       " s: expected more than the previous frame's " + FormatNumber(t[i - 1]) + " s");
    }
  }
}

}  // namespace

double CalcHeronArea(double a, double b, double c) {
  // Kang §4.3.3 eqs. (2)–(3): s = (a + b + c) / 2, A = sqrt(s (s − a)(s − b)(s − c)).
  const double s = 0.5 * (a + b + c);
  const double radicand = s * (s - a) * (s - b) * (s - c);
  return radicand > 0 ? std::sqrt(radicand) : 0.0;
}

FingertipPolygon CalcFingertipPolygon(const std::array<Eigen::Vector3d, kNumDigits>& p_F,
                                      const Eigen::Vector3d& p_hand) {
  FingertipPolygon poly;
  // Kang §4.3.3 eq. (1): A_app = Σ_{k=2..4} A_k, A_k the triangle P1 Pk Pk+1 (1-based).
  for (int k = 1; k <= 3; ++k) {
    const double l_k = (p_F[k] - p_F[0]).norm();
    const double l_k1 = (p_F[k + 1] - p_F[0]).norm();
    const double m_k = (p_F[k + 1] - p_F[k]).norm();
    poly.area += CalcHeronArea(l_k, l_k1, m_k);
  }
  // Kang §4.3.3 eq. (4): C_a = Σ ω_i P_i / Σ ω_i with ω_1 = 4, ω_2..5 = 1.
  Eigen::Vector3d sum = 4.0 * p_F[0];
  for (int i = 1; i < kNumDigits; ++i) sum += p_F[i];
  poly.p_C = sum / 8.0;
  // Kang §4.3.3: normal of the best-fit (least-squares) plane through the tips, away from the hand.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : p_F) mean += p;
  mean /= kNumDigits;
  Eigen::Matrix<double, kNumDigits, 3> centred;
  for (int i = 0; i < kNumDigits; ++i) centred.row(i) = (p_F[i] - mean).transpose();
  Eigen::JacobiSVD<Eigen::Matrix<double, kNumDigits, 3>> svd(centred, Eigen::ComputeFullV);
  Eigen::Vector3d n = svd.matrixV().col(2);
  const double side = n.dot(poly.p_C - p_hand);
  if (side < 0 || (side == 0 && n.dot((p_F[0] - poly.p_C).cross(p_F[1] - poly.p_C)) < 0)) n = -n;
  poly.n = n.normalized();
  // Kang §4.3.3, Fig. 8: frame at C_a, x towards the thumb tip (in the plane), z the normal.
  Eigen::Vector3d x = p_F[0] - poly.p_C;
  x -= x.dot(poly.n) * poly.n;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (x.norm() > 1e-12) {
    x.normalize();
    R.col(0) = x;
    R.col(1) = poly.n.cross(x);
    R.col(2) = poly.n;
  }
  poly.X_A = Eigen::Isometry3d::Identity();
  poly.X_A.linear() = R;
  poly.X_A.translation() = poly.p_C;
  return poly;
}

std::vector<Eigen::Vector3d> CalcVelocity(const std::vector<double>& t,
                                          const std::vector<Eigen::Vector3d>& p) {
  if (t.size() != p.size() || t.size() < 2) {
    throw InputError("velocity: expected at least 2 samples with one time each, got " +
                     std::to_string(p.size()) + " positions and " + std::to_string(t.size()) + " times");
  }
  const size_t n = t.size();
  std::vector<Eigen::Vector3d> v(n);
  v[0] = (p[1] - p[0]) / (t[1] - t[0]);
  v[n - 1] = (p[n - 1] - p[n - 2]) / (t[n - 1] - t[n - 2]);
  for (size_t i = 1; i + 1 < n; ++i) {
    // Three-point derivative on a non-uniform grid (exact for quadratics):
    // v = [h1² (p+ − p) + h2² (p − p−)] / (h1 h2 (h1 + h2)), h1 = t − t−, h2 = t+ − t.
    const double h1 = t[i] - t[i - 1];
    const double h2 = t[i + 1] - t[i];
    v[i] = (h1 * h1 * (p[i + 1] - p[i]) + h2 * h2 * (p[i] - p[i - 1])) / (h1 * h2 * (h1 + h2));
  }
  return v;
}

std::vector<Eigen::Vector3d> CalcVelocity(const std::vector<double>& t,
                                          const std::vector<Eigen::Vector3d>& p, double window_s) {
  std::vector<Eigen::Vector3d> v = CalcVelocity(t, p);
  if (!(window_s > 0)) return v;
  const size_t n = t.size();
  const double h = 0.5 * window_s;
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < n; ++i) {
    while (t[i] - t[lo] > h + 1e-12) ++lo;
    if (hi < i) hi = i;
    while (hi + 1 < n && t[hi + 1] - t[i] <= h + 1e-12) ++hi;
    const size_t first = std::min(lo, i > 0 ? i - 1 : 0);
    const size_t last = std::max(hi, std::min(i + 1, n - 1));
    if (last - first + 1 <= 3) continue;  // two or three samples: the difference formulas above
    // Local quadratic least squares in x = (t_j − t_i)/s (scaled for conditioning): p ≈ c0 + c1 x + c2 x²,
    // velocity = c1 / s. Savitzky–Golay on the actual timestamps.
    const double s = std::max(t[last] - t[i], t[i] - t[first]);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // rows: basis, columns: coordinates
    for (size_t j = first; j <= last; ++j) {
      const double x = (t[j] - t[i]) / s;
      const Eigen::Vector3d phi(1.0, x, x * x);
      A += phi * phi.transpose();
      B += phi * p[j].transpose();
    }
    const Eigen::Matrix3d C = A.ldlt().solve(B);
    v[i] = C.row(1).transpose() / s;
  }
  return v;
}

std::vector<double> NormalizeToMaxOne(const std::vector<double>& v) {
  double max = -std::numeric_limits<double>::infinity();
  for (double x : v) {
    if (std::isfinite(x)) max = std::max(max, x);
  }
  std::vector<double> out = v;
  if (max > 0) {
    for (double& x : out) x /= max;
  }
  return out;
}

MotionProfiles MakeMotionProfilesFromSeries(const std::vector<double>& t,
                                            const std::vector<double>& speed,
                                            const std::vector<double>& area) {
  if (speed.size() != t.size() || area.size() != t.size()) {
    throw InputError("motion profiles: expected as many speed and area values as times (" +
                     std::to_string(t.size()) + "), got " + std::to_string(speed.size()) + " and " +
                     std::to_string(area.size()));
  }
  CheckTimes(t, 0.0, "motion profiles");
  MotionProfiles mp;
  mp.t = t;
  mp.speed = speed;
  mp.area = area;
  mp.volume_sweep_rate.resize(t.size());
  // Kang §4.4.2: volume sweep rate = fingertip polygon area × hand speed.
  for (size_t i = 0; i < t.size(); ++i) mp.volume_sweep_rate[i] = area[i] * speed[i];
  mp.speed_normalized = NormalizeToMaxOne(mp.speed);
  mp.area_normalized = NormalizeToMaxOne(mp.area);
  mp.volume_sweep_rate_normalized = NormalizeToMaxOne(mp.volume_sweep_rate);
  return mp;
}

MotionProfiles CalcMotionProfiles(const Demonstration& demo, const HandModel& model,
                                  const MotionProfileParams& params) {
  const size_t n = demo.frames.size();
  const std::string where = demo.name.empty() ? std::string("motion profiles") : demo.name;
  if (n < 2) {
    throw InputError(where + ": motion profiles need at least 2 frames, got " + std::to_string(n));
  }
  std::vector<double> t(n);
  std::vector<Eigen::Vector3d> p_WH(n);
  for (size_t i = 0; i < n; ++i) {
    t[i] = demo.frames[i].t;
    p_WH[i] = demo.frames[i].X_WH.translation();
    if (!p_WH[i].allFinite()) {
      throw InputError(where + ": frame " + std::to_string(i) + ": X_WH: expected a finite position");
    }
  }
  CheckTimes(t, params.min_time_step, where);
  const std::vector<Eigen::Vector3d> v_WH = CalcVelocity(t, p_WH, params.velocity_window_s);

  std::vector<double> speed(n), area(n);
  MotionProfiles out;
  out.p_WC.resize(n);
  out.n_W.resize(n);
  out.X_WA.resize(n);
  out.flexion_per_digit.resize(n);
  out.flexion.resize(n);
  out.flexion_reciprocal.resize(n);
  HandPose pose = model.CalcForwardKinematics(demo.frames[0].q);
  for (size_t i = 0; i < n; ++i) {
    const Frame& f = demo.frames[i];
    model.CalcForwardKinematics(f.q, &pose);
    std::array<Eigen::Vector3d, kNumDigits> p_WF;
    for (int d = 0; d < kNumDigits; ++d) p_WF[d] = f.X_WH * pose.p_HF[d];
    const FingertipPolygon poly = CalcFingertipPolygon(p_WF, f.X_WH * pose.p_HP);
    area[i] = poly.area;
    out.p_WC[i] = poly.p_C;
    out.n_W[i] = poly.n;
    out.X_WA[i] = poly.X_A;
    speed[i] = v_WH[i].norm();
    // Kang §6.3.3, Fig. 53: average flexion per digit and of all digits (abduction excluded).
    double total = 0;
    for (int d = 0; d < kNumDigits; ++d) {
      double s = 0;
      if (d == 0) {
        s = f.q[kThumbCmcFlex] + f.q[kThumbMcp] + f.q[kThumbIp];
      } else {
        const int base = kIndexAbd + 4 * (d - 1);
        s = f.q[base + 1] + f.q[base + 2] + f.q[base + 3];
      }
      out.flexion_per_digit[i][static_cast<size_t>(d)] = s / 3.0;
      total += s;
    }
    out.flexion[i] = total / 15.0;
    out.flexion_reciprocal[i] =
        out.flexion[i] > 1e-6 ? 1.0 / out.flexion[i] : std::numeric_limits<double>::quiet_NaN();
  }
  MotionProfiles series = MakeMotionProfilesFromSeries(t, speed, area);
  out.t = std::move(series.t);
  out.speed = std::move(series.speed);
  out.area = std::move(series.area);
  out.volume_sweep_rate = std::move(series.volume_sweep_rate);
  out.speed_normalized = std::move(series.speed_normalized);
  out.area_normalized = std::move(series.area_normalized);
  out.volume_sweep_rate_normalized = std::move(series.volume_sweep_rate_normalized);
  out.flexion_reciprocal_normalized = NormalizeToMaxOne(out.flexion_reciprocal);
  return out;
}

}  // namespace pbd
