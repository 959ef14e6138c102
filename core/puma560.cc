#include "core/puma560.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"

namespace pbd {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

// Wraps an angle into [−π, π] (the IK's angles are within a few π: two conditional steps,
// std::remainder only for larger ones).
double WrapAngle(double angle) {
  if (std::abs(angle) > 4.0 * kPi) return std::remainder(angle, kTwoPi);
  while (angle > kPi) angle -= kTwoPi;
  while (angle < -kPi) angle += kTwoPi;
  return angle;
}

// Standard DH: X_{i-1,i} = Rz(θ) · Tz(d) · Tx(a) · Rx(α).
Eigen::Isometry3d DhTransform(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      0.0, sa, ca;
  X.translation() << a * ct, a * st, d;
  return X;
}

// The fixed part Tz(d) · Tx(a) · Rx(α) of a DH row.
Eigen::Isometry3d DhFixed(double d, double a, double alpha) { return DhTransform(0.0, d, a, alpha); }

struct DhRow {
  double d, a, alpha;
};

// Corke 1996, mdl_puma560: standard DH table (θ is the joint variable, no offsets).
std::array<DhRow, 6> DhTable(const Puma560Params& p) {
  return {{{p.d1, 0.0, kPi / 2}, {0.0, p.a2, 0.0}, {p.d3, p.a3, -kPi / 2}, {p.d4, 0.0, kPi / 2},
           {0.0, 0.0, -kPi / 2}, {p.d6, 0.0, 0.0}}};
}

Eigen::Matrix3d Rz(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return R;
}

Eigen::Matrix3d Ry(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d R;
  R << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return R;
}

// The representative θ + 2πk of `angle` within [lower, upper] (± tol) nearest `reference`; false
// (and `angle` wrapped into [−π, π]) when there is none.
bool RepresentativeWithin(double angle, double lower, double upper, double tol, double reference, double* out) {
  const double base = WrapAngle(angle);
  bool found = false;
  double best = base;
  double best_distance = std::numeric_limits<double>::infinity();
  // Joint ranges of the PUMA are below 4π, so k in −2..2 covers every representative.
  for (int k = -2; k <= 2; ++k) {
    const double candidate = base + kTwoPi * k;
    if (candidate < lower - tol || candidate > upper + tol) continue;
    const double distance = std::abs(candidate - reference);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
      found = true;
    }
  }
  *out = best;
  return found;
}

}  // namespace

const char* Puma560ShoulderName(Puma560Shoulder shoulder) {
  return shoulder == Puma560Shoulder::kRighty ? "righty" : "lefty";
}
const char* Puma560ElbowName(Puma560Elbow elbow) { return elbow == Puma560Elbow::kUp ? "up" : "down"; }
const char* Puma560WristName(Puma560Wrist wrist) { return wrist == Puma560Wrist::kNoFlip ? "noflip" : "flip"; }

std::array<Eigen::Isometry3d, 6> CalcPuma560DhFrames(const Puma560Params& params, const Puma560Vector& q) {
  const std::array<DhRow, 6> table = DhTable(params);
  std::array<Eigen::Isometry3d, 6> X_Bi;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < 6; ++i) {
    X = X * DhTransform(q[static_cast<Eigen::Index>(i)], table[i].d, table[i].a, table[i].alpha);
    X_Bi[i] = X;
  }
  return X_Bi;
}

Eigen::Isometry3d CalcPuma560Fk(const Puma560Params& p, const Puma560Vector& q) {
  // R_B6 = Rz(θ1) Ry(−θ23) Rz(θ4) Ry(−θ5) Rz(θ6) (Rx(π/2) Rz(ψ) Rx(−π/2) = Ry(−ψ)); the wrist
  // centre from the planar arm in the (x1, z0) plane, offset d3 along z1 = (s1, −c1, 0).
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  const double u = p.a2 * c2 + p.a3 * c23 - p.d4 * s23;
  const double v = p.a2 * s2 + p.a3 * s23 + p.d4 * c23;
  Eigen::Isometry3d X_BF = Eigen::Isometry3d::Identity();
  X_BF.linear() = Rz(q[0]) * Ry(-(q[1] + q[2])) * Rz(q[3]) * Ry(-q[4]) * Rz(q[5]);
  X_BF.translation() << u * c1 + p.d3 * s1, u * s1 - p.d3 * c1, v + p.d1;
  X_BF.translation() += p.d6 * X_BF.linear().col(2);
  return X_BF;
}

Puma560IkSolutions CalcPuma560Ik(const Puma560Params& p, const Eigen::Isometry3d& X_BF,
                                 const Puma560IkOptions& options) {
  PBD_DEMAND(X_BF.matrix().allFinite());
  PBD_DEMAND(p.a2 > 0.0 && (p.a3 != 0.0 || p.d4 != 0.0));
  Puma560IkSolutions out;
  out.lower = p.lower;
  out.upper = p.upper;
  const Eigen::Matrix3d& R = X_BF.linear();
  // Wrist centre in DH frame 0.
  Eigen::Vector3d p_w = X_BF.translation() - p.d6 * R.col(2);
  p_w.z() -= p.d1;

  // θ1: p_w · (s1, −c1, 0) = d3, so with r = |(px, py)| and u = ±√(r² − d3²) the wrist's
  // distance in front of the shoulder, θ1 = atan2(py, px) + atan2(d3, u).
  const double r2 = p_w.x() * p_w.x() + p_w.y() * p_w.y();
  const double r = std::sqrt(r2);
  if (r < std::abs(p.d3) - options.reach_tolerance) return out;
  const double u_abs = std::sqrt(std::max(0.0, r2 - p.d3 * p.d3));
  const bool shoulder_singular = u_abs <= options.reach_tolerance;
  const double phi = std::atan2(p_w.y(), p_w.x());
  const double v = p_w.z();

  // θ2, θ3: a two-link planar arm with links a2 and L = |(a3, d4)| at angle γ = θ3 + β to it.
  const double L = std::hypot(p.a3, p.d4);
  const double beta = std::atan2(p.d4, p.a3);
  const double D2 = u_abs * u_abs + v * v;
  const double D = std::sqrt(D2);
  if (D > p.a2 + L + options.reach_tolerance || D < std::abs(p.a2 - L) - options.reach_tolerance) return out;
  const double K = std::clamp((D2 - p.a2 * p.a2 - L * L) / (2.0 * p.a2 * L), -1.0, 1.0);
  const double acos_k = std::acos(K);
  const bool elbow_singular =
      D >= p.a2 + L - options.reach_tolerance || D <= std::abs(p.a2 - L) + options.reach_tolerance;
  // Sines and cosines by angle addition rather than trigonometric calls (the speed target).
  const double c_beta = p.a3 / L, s_beta = p.d4 / L;
  const double s_gamma_abs = std::sqrt(std::max(0.0, 1.0 - K * K));
  // |(a2 + L cγ, L sγ)|, the distance the planar arm reaches (D up to the clamping of K).
  const double D_delta = std::sqrt(std::max(0.0, p.a2 * p.a2 + 2.0 * p.a2 * L * K + L * L));
  constexpr double kTiny = 1e-12;

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    const double sigma = shoulder == 0 ? 1.0 : -1.0;
    const double u = sigma * u_abs;
    const double q1 = phi + std::atan2(p.d3, u);
    const double rho = std::sqrt(u * u + p.d3 * p.d3);
    double c1, s1;
    if (r > kTiny && rho > kTiny) {
      c1 = (p_w.x() * u - p_w.y() * p.d3) / (r * rho);
      s1 = (p_w.y() * u + p_w.x() * p.d3) / (r * rho);
    } else {
      c1 = std::cos(q1);
      s1 = std::sin(q1);
    }
    const double psi = std::atan2(v, u);
    const double c_psi = D > kTiny ? u / D : std::cos(psi);
    const double s_psi = D > kTiny ? v / D : std::sin(psi);
    // Rz(−θ1) R, shared by both elbows.
    Eigen::Matrix3d A;
    A.row(0) = c1 * R.row(0) + s1 * R.row(1);
    A.row(1) = -s1 * R.row(0) + c1 * R.row(1);
    A.row(2) = R.row(2);
    for (int elbow = 0; elbow < 2; ++elbow) {
      // Elbow up: the elbow above the shoulder–wrist line, i.e. σ · sin γ ≤ 0.
      const double sign = elbow == 0 ? -sigma : sigma;
      const double gamma = sign * acos_k;
      const double c_gamma = K, s_gamma = sign * s_gamma_abs;
      const double delta = std::atan2(L * s_gamma, p.a2 + L * c_gamma);
      const double c_delta = D_delta > kTiny ? (p.a2 + L * c_gamma) / D_delta : std::cos(delta);
      const double s_delta = D_delta > kTiny ? L * s_gamma / D_delta : std::sin(delta);
      const double q2 = psi - delta;
      const double q3 = gamma - beta;
      const double c2 = c_psi * c_delta + s_psi * s_delta, s2 = s_psi * c_delta - c_psi * s_delta;
      const double c3 = c_gamma * c_beta + s_gamma * s_beta, s3 = s_gamma * c_beta - c_gamma * s_beta;
      const double c23 = c2 * c3 - s2 * s3, s23 = s2 * c3 + c2 * s3;
      // R_36 = Ry(θ23) Rz(−θ1) R = Rz(θ4) Ry(−θ5) Rz(θ6): M02 = −c4 s5, M12 = −s4 s5, M22 = c5,
      // M20 = s5 c6, M21 = −s5 s6.
      Eigen::Matrix3d M;
      M.row(0) = c23 * A.row(0) + s23 * A.row(2);
      M.row(1) = A.row(1);
      M.row(2) = -s23 * A.row(0) + c23 * A.row(2);
      const double s5 = std::sqrt(M(0, 2) * M(0, 2) + M(1, 2) * M(1, 2));
      const bool wrist_singular = s5 < options.wrist_singular_tolerance;
      double q4, q5, q6;
      if (!wrist_singular) {
        q4 = std::atan2(-M(1, 2), -M(0, 2));
        q5 = std::atan2(s5, M(2, 2));
        q6 = std::atan2(-M(2, 1), M(2, 0));
      } else if (M(2, 2) > 0.0) {
        // θ5 = 0: R_36 = Rz(θ4 + θ6).
        q4 = options.singular_q4;
        q5 = 0.0;
        q6 = std::atan2(M(1, 0), M(0, 0)) - q4;
      } else {
        // θ5 = π: R_36 = Rz(θ4 − θ6) · diag(−1, 1, −1).
        q4 = options.singular_q4;
        q5 = kPi;
        q6 = q4 - std::atan2(-M(0, 1), M(1, 1));
      }
      for (int wrist = 0; wrist < 2; ++wrist) {
        Puma560Solution s;
        s.shoulder = static_cast<Puma560Shoulder>(shoulder);
        s.elbow = static_cast<Puma560Elbow>(elbow);
        s.wrist = static_cast<Puma560Wrist>(wrist);
        s.wrist_singular = wrist_singular;
        s.shoulder_singular = shoulder_singular;
        s.elbow_singular = elbow_singular;
        Puma560Vector q;
        if (wrist == 0) {
          q << q1, q2, q3, q4, q5, q6;
        } else {
          q << q1, q2, q3, q4 + kPi, -q5, q6 + (wrist_singular && M(2, 2) > 0.0 ? -kPi : kPi);
        }
        for (int j = 0; j < 6; ++j) {
          double value = 0.0;
          if (!RepresentativeWithin(q[j], p.lower[j], p.upper[j], options.limit_tolerance, 0.0, &value)) {
            s.limit_violations = static_cast<std::uint8_t>(s.limit_violations | (1u << j));
          }
          s.q[j] = value;
        }
        s.within_limits = s.limit_violations == 0;
        if (s.within_limits || options.keep_out_of_limits) out.solutions[static_cast<std::size_t>(out.count++)] = s;
      }
    }
  }
  return out;
}

std::optional<Puma560Solution> SelectNearestPuma560Solution(const Puma560IkSolutions& solutions,
                                                            const Puma560Vector& q_previous,
                                                            const Puma560Vector& weights) {
  PBD_DEMAND(q_previous.allFinite());
  PBD_DEMAND(weights.allFinite() && (weights.array() >= 0.0).all());
  constexpr double kTol = 1e-9;
  std::optional<Puma560Solution> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (const Puma560Solution& s : solutions) {
    if (!s.within_limits) continue;
    Puma560Solution c = s;
    if (s.wrist_singular) {
      // Only θ4 + θ6 (θ5 = 0) or θ4 − θ6 (θ5 = ±π) is fixed: keep θ4 where it was.
      const double sign = std::cos(s.q[4]) > 0.0 ? 1.0 : -1.0;
      const double invariant = s.q[3] + sign * s.q[5];
      const double q4 = std::clamp(q_previous[3], solutions.lower[3], solutions.upper[3]);
      double q6 = 0.0;
      if (RepresentativeWithin(sign * (invariant - q4), solutions.lower[5], solutions.upper[5], kTol, q_previous[5],
                               &q6)) {
        c.q[3] = q4;
        c.q[5] = q6;
      }
    }
    bool ok = true;
    double cost = 0.0;
    for (int j = 0; j < 6; ++j) {
      double value = 0.0;
      if (!RepresentativeWithin(c.q[j], solutions.lower[j], solutions.upper[j], kTol, q_previous[j], &value)) {
        ok = false;
        break;
      }
      c.q[j] = value;
      const double dq = value - q_previous[j];
      cost += weights[j] * dq * dq;
    }
    if (ok && cost < best_cost) {
      best_cost = cost;
      best = c;
    }
  }
  return best;
}

RobotModel MakePuma560RobotModel(const Puma560Params& params) {
  const std::array<DhRow, 6> table = DhTable(params);
  const Eigen::Vector3d grey(0.72, 0.72, 0.75), orange(0.9, 0.45, 0.1);
  auto cylinder = [](const Eigen::Isometry3d& X_LG, double radius, double length, const Eigen::Vector3d& rgb) {
    RobotGeometry g;
    g.shape = RobotShape::kCylinder;
    g.X_LG = X_LG;
    g.size = Eigen::Vector3d(radius, length, 0.0);
    g.rgb = rgb;
    return g;
  };
  auto at = [](const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R;
    X.translation() = p;
    return X;
  };
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d z_to_y = Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d z_to_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();

  std::vector<RobotLink> links(7);
  links[0].name = "base";
  links[0].child_joints = {0};
  // Pedestal: 0.67 m below the shoulder (SOURCE.md), 0.1 m short of it.
  links[0].visuals.push_back(cylinder(at(Eigen::Vector3d(0, 0, params.d1 - 0.3859), I), 0.1, 0.5718, grey));
  for (int i = 1; i <= 6; ++i) {
    links[static_cast<std::size_t>(i)].name = std::string("link").append(std::to_string(i));
    links[static_cast<std::size_t>(i)].parent_joint = i - 1;
    if (i < 6) links[static_cast<std::size_t>(i)].child_joints = {i};
  }
  // link1 frame = frame 0 · Rz(θ1): the column up to the shoulder and the shoulder drum about z1.
  links[1].visuals.push_back(cylinder(at(Eigen::Vector3d(0, 0, params.d1 - 0.05), I), 0.09, 0.1, grey));
  links[1].visuals.push_back(
      cylinder(at(Eigen::Vector3d(0, 0, params.d1), Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()),
               0.09, 0.2, grey));
  // link2 frame = frame 1 · Rz(θ2): the upper arm along x to the elbow.
  links[2].visuals.push_back(cylinder(at(Eigen::Vector3d(params.a2 / 2, 0, 0), z_to_x), 0.06, params.a2, orange));
  // link3 frame = frame 2 · Rz(θ3): the elbow housing at (a3, 0, d3), forearm direction +y.
  links[3].visuals.push_back(cylinder(at(Eigen::Vector3d(params.a3, 0, params.d3), I), 0.06, 0.12, orange));
  // link4 frame = frame 3 · Rz(θ4): the forearm along z to the wrist centre at d4.
  links[4].visuals.push_back(cylinder(at(Eigen::Vector3d(0, 0, params.d4 / 2), I), 0.04, params.d4, orange));
  // link5 frame = frame 4 · Rz(θ5), at the wrist centre: the wrist drum about z5 … z4 ⟂.
  links[5].visuals.push_back(cylinder(at(Eigen::Vector3d::Zero(), z_to_y), 0.035, 0.08, grey));
  // link6 frame = frame 5 · Rz(θ6): the flange disc.
  links[6].visuals.push_back(
      cylinder(at(Eigen::Vector3d(0, 0, params.d6 / 2), I), 0.03, std::max(params.d6, 0.01), grey));

  std::vector<RobotJoint> joints(6);
  for (int i = 0; i < 6; ++i) {
    RobotJoint& j = joints[static_cast<std::size_t>(i)];
    j.name = std::string("joint").append(std::to_string(i + 1));
    j.type = RobotJointType::kRevolute;
    j.parent_link = i;
    j.child_link = i + 1;
    if (i > 0) {
      const DhRow& row = table[static_cast<std::size_t>(i - 1)];
      j.X_PJ = DhFixed(row.d, row.a, row.alpha);
    }
    j.axis_J = Eigen::Vector3d::UnitZ();
    j.lower = params.lower[i];
    j.upper = params.upper[i];
    j.velocity_limit = params.velocity_limits[i];
  }
  RobotArmDeclaration arm;
  arm.flange_link = 6;
  arm.X_LF = DhFixed(table[5].d, table[5].a, table[5].alpha);
  return RobotModel::Make("puma560", std::move(links), std::move(joints), std::nullopt, arm, "puma560 (in code)");
}

}  // namespace pbd
