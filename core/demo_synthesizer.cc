#include "core/demo_synthesizer.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <cmath>

#include "core/error.h"
#include "core/seeded_random.h"
#include "core/units.h"

namespace pbd {
namespace {

double Ramp(double t, double t0, double t1) { return MinimumJerk((t - t0) / (t1 - t0)); }

// Joint postures: relaxed open hand, preshape for a cylinder of the given radius, and wrap.
HandJoints OpenPosture() {
  HandJoints q = HandJoints::Zero();
  q[kThumbCmcFlex] = DegToRad(10);
  q[kThumbCmcAbd] = DegToRad(20);
  q[kThumbMcp] = DegToRad(10);
  q[kThumbIp] = DegToRad(10);
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = DegToRad(10);
    q[kIndexPip + 4 * f] = DegToRad(15);
  }
  CoupleDipsToPips(&q);
  return q;
}

HandJoints PreshapePosture() {
  HandJoints q = HandJoints::Zero();
  q[kThumbCmcFlex] = DegToRad(20);
  q[kThumbCmcAbd] = DegToRad(45);
  q[kThumbMcp] = DegToRad(10);
  q[kThumbIp] = DegToRad(5);
  q[kIndexAbd] = DegToRad(5);
  q[kRingAbd] = DegToRad(3);
  q[kLittleAbd] = DegToRad(6);
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = DegToRad(15);
    q[kIndexPip + 4 * f] = DegToRad(25);
  }
  CoupleDipsToPips(&q);
  return q;
}

// Smallest clearance (m) between the given segments' capsules and an upright cylinder (axis
// along O's z through its origin, z in [0, height]) — negative when they interpenetrate. Capsule
// axes are sampled at five points; a sample beyond the cylinder's ends counts as clear.
double CylinderClearance(const HandPose& pose, const Eigen::Isometry3d& X_OH, int first_segment,
                         int last_segment, double radius, double height) {
  double clearance = std::numeric_limits<double>::infinity();
  for (int i = first_segment; i <= last_segment; ++i) {
    const PosedSegment& s = pose.segments[static_cast<size_t>(i)];
    for (int k = 0; k <= 4; ++k) {
      const Eigen::Vector3d p_OQ = X_OH * (s.p_HA + (k / 4.0) * (s.p_HB - s.p_HA));
      if (p_OQ.z() < 0 || p_OQ.z() > height) continue;
      clearance = std::min(clearance, std::hypot(p_OQ.x(), p_OQ.y()) - radius - s.radius);
    }
  }
  return clearance;
}

constexpr double kContactClearance = 0.001;  // m: "touching" below this
constexpr double kLimitMargin = DegToRad(3);  // synthesized postures stay this far inside the limits

// The thumb's carpometacarpal posture nearest the preshape (on a 2.5° grid; ties: the first found,
// flexion then abduction ascending) whose metacarpal, proximal and distal segments clear the
// cylinder; nullopt when none does.
std::optional<HandJoints> FindClearThumb(const HandModel& model, const HandJoints& preshape,
                                         const Eigen::Isometry3d& X_OH, double radius, double height) {
  constexpr double kGrid = DegToRad(2.5);
  double best = std::numeric_limits<double>::infinity();
  std::optional<HandJoints> best_q;
  const JointLimit& lf = model.limit(kThumbCmcFlex);
  const JointLimit& la = model.limit(kThumbCmcAbd);
  for (double flex = lf.lower + kLimitMargin; flex <= lf.upper - kLimitMargin + 1e-12; flex += kGrid) {
    for (double abd = la.lower + kLimitMargin; abd <= la.upper - kLimitMargin + 1e-12; abd += kGrid) {
      HandJoints trial = preshape;
      trial[kThumbCmcFlex] = flex;
      trial[kThumbCmcAbd] = abd;
      const double d = std::hypot(flex - preshape[kThumbCmcFlex], abd - preshape[kThumbCmcAbd]);
      if (d >= best) continue;
      if (CylinderClearance(model.CalcForwardKinematics(trial), X_OH, 0, 2, radius, height) < kContactClearance) {
        continue;
      }
      best = d;
      best_q = trial;
    }
  }
  return best_q;
}

// Wrap posture: starting from the preshape, flex each digit's joints proximal to distal until that
// digit touches the cylinder (the wrapping behaviour of Kang §7.7.3 applied to the human hand).
// DIP follows PIP by the §3.1 coupling.
HandJoints WrapPosture(const HandModel& model, const HandJoints& preshape, const Eigen::Isometry3d& X_OH,
                       double radius, double height) {
  constexpr double kStep = DegToRad(0.5);
  HandJoints q = preshape;
  if (const std::optional<HandJoints> thumb = FindClearThumb(model, q, X_OH, radius, height)) q = *thumb;
  // Each digit: first its two proximal flexion joints together (MCP and PIP; the thumb's MCP and
  // IP), in equal steps, until any of its segments touches; then the distal of the two alone
  // until the segments it moves touch. Joints stop kLimitMargin inside their limits.
  for (int digit = 0; digit < kNumDigits; ++digit) {
    const int base = digit == 0 ? kThumbMcp : kIndexMcp + 4 * (digit - 1);
    const int first_segment = digit * kSegmentsPerDigit + (digit == 0 ? 1 : 0);
    const int last_segment = digit * kSegmentsPerDigit + kSegmentsPerDigit - 1;
    const auto clearance = [&](const HandJoints& trial, int from_segment) {
      return CylinderClearance(model.CalcForwardKinematics(trial), X_OH, from_segment, last_segment, radius, height);
    };
    const auto within = [&](const HandJoints& trial, int dof) {
      return trial[dof] <= model.limit(dof).upper - kLimitMargin;
    };
    const auto flexed = [&](HandJoints trial, bool proximal) {
      if (proximal) trial[base] += kStep;
      trial[base + 1] += kStep;
      if (digit > 0) trial[base + 2] = EstimateDipFromPip(trial[base + 1]);
      return trial;
    };
    for (HandJoints next = flexed(q, true); within(next, base) && within(next, base + 1) &&
                                            clearance(next, first_segment) >= kContactClearance;
         next = flexed(next, true)) {
      q = next;
    }
    for (HandJoints next = flexed(q, false);
         within(next, base + 1) && clearance(next, first_segment + 1) >= kContactClearance;
         next = flexed(next, false)) {
      q = next;
    }
  }
  return q;
}

}  // namespace

double MinimumJerk(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 + t * (-15.0 + 6.0 * t));
}

Demonstration MakePickAndPlaceDemonstration(const PickAndPlaceParams& p) {
  const PickAndPlaceTiming& tm = p.timing;
  if (!(p.rate > 0) || !std::isfinite(p.rate)) {
    throw InputError("pick-and-place synthesis: rate must be a positive number of Hz, got " +
                     FormatNumber(p.rate));
  }
  if (!(0 < tm.reach_end && tm.reach_end < tm.grasp_end && tm.grasp_end < tm.transport_end &&
        tm.transport_end < tm.release_end && tm.release_end < tm.end)) {
    throw InputError("pick-and-place synthesis: phase times must increase (reach < grasp < transport < "
                     "release < end)");
  }
  if (!(p.object_radius > 0)) {
    throw InputError("pick-and-place synthesis: object radius must be positive, got " +
                     FormatNumber(p.object_radius));
  }

  // Grasp geometry (hand frame H: x distal, y radial/thumb, z dorsal; docs/hand-model.md):
  // the cylinder's axis runs along y_H, the palm faces the cylinder (−z_H towards its axis).
  // World: table at z = 0, object upright, the hand to the object's −y side, fingers along +x.
  Eigen::Matrix3d R_WH;
  R_WH.col(0) = Eigen::Vector3d::UnitX();   // distal
  R_WH.col(1) = Eigen::Vector3d::UnitZ();   // radial: thumb up
  R_WH.col(2) = -Eigen::Vector3d::UnitY();  // dorsal: away from the object
  // The palm's effective contact point (§5.4.1) rests 2 mm from the cylinder's side at half its
  // height, on the hand's side of the object (−y).
  const HandModel model = HandModel::Make(p.hand);
  const HandJoints q_open = OpenPosture();
  const HandJoints q_pre = PreshapePosture();
  // The palm stands off as little as lets the thumb's metacarpal and thenar clear the object
  // (1 mm steps from 2 mm; the thumb posture is then the clear one nearest the preshape).
  const Eigen::Vector3d p_HP = model.CalcForwardKinematics(q_pre).p_HP;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = R_WH;
  for (double standoff = 0.002; standoff <= 0.05; standoff += 0.001) {
    X_OH.translation() = Eigen::Vector3d(0, -(p.object_radius + standoff), 0.5 * p.object_height) - R_WH * p_HP;
    if (FindClearThumb(model, q_pre, X_OH, p.object_radius, p.object_height)) break;
  }
  const Eigen::Vector3d p_OH_grasp = X_OH.translation();
  const Eigen::Vector3d p_WH_grasp_start = p.p_WO_start + p_OH_grasp;
  const Eigen::Vector3d p_WH_grasp_goal = p.p_WO_goal + p_OH_grasp;
  const HandJoints q_wrap = WrapPosture(model, q_pre, X_OH, p.object_radius, p.object_height);
  // Departure: back away along −z_H... i.e. along +dorsal, and up.
  const Eigen::Vector3d p_WH_end = p_WH_grasp_goal + 0.15 * R_WH.col(2) + Eigen::Vector3d(0, 0, 0.10);
  // Initial orientation: palm down-ish, rotated 60° about world z from the grasp orientation.
  const Eigen::Matrix3d R_WH_start =
      (Eigen::AngleAxisd(DegToRad(-50), Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(DegToRad(20), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix() *
      R_WH;
  const Eigen::Quaterniond q_start(R_WH_start), q_grasp(R_WH);


  Demonstration demo;
  demo.name = p.name;
  demo.source_format = "synthesized";
  demo.hand = p.hand;
  DemoObject obj;
  obj.id = p.object_id;
  obj.model = p.object_model;
  Eigen::Isometry3d X_WO_start = Eigen::Isometry3d::Identity();
  X_WO_start.translation() = p.p_WO_start;
  Eigen::Isometry3d X_WO_goal = Eigen::Isometry3d::Identity();
  X_WO_goal.translation() = p.p_WO_goal;
  obj.X_WO_before = X_WO_start;
  obj.X_WO_after = X_WO_goal;
  demo.objects.push_back(obj);

  SeededRandom noise(p.seed);
  const int n = static_cast<int>(std::floor(tm.end * p.rate)) + 1;
  demo.frames.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = i / p.rate;
    Frame f;
    f.t = t;
    Eigen::Vector3d p_WH;
    Eigen::Quaterniond q_WH;
    Eigen::Vector3d p_WO = p.p_WO_start;
    if (t <= tm.reach_end) {
      const double s = Ramp(t, 0, tm.reach_end);
      // Reach: straight line with a slight upward bow; orientation turns towards the grasp.
      p_WH = p.p_WH_start + s * (p_WH_grasp_start - p.p_WH_start) +
             Eigen::Vector3d(0, 0, 0.05 * std::sin(kPi * s));
      q_WH = q_start.slerp(MinimumJerk((t - 0.1 * tm.reach_end) / (0.85 * tm.reach_end)), q_grasp);
      // Preshape in parallel with transport (§4.2.1), opening then shaping.
      f.q = q_open + MinimumJerk(t / (0.8 * tm.reach_end)) * (q_pre - q_open);
    } else if (t <= tm.grasp_end) {
      p_WH = p_WH_grasp_start;
      q_WH = q_grasp;
      f.q = q_pre + Ramp(t, tm.reach_end, tm.grasp_end) * (q_wrap - q_pre);
    } else if (t <= tm.transport_end) {
      const double s = Ramp(t, tm.grasp_end, tm.transport_end);
      const Eigen::Vector3d lift(0, 0, p.lift_height * std::sin(kPi * s));
      p_WH = p_WH_grasp_start + s * (p_WH_grasp_goal - p_WH_grasp_start) + lift;
      q_WH = q_grasp;
      f.q = q_wrap;
      p_WO = p.p_WO_start + s * (p.p_WO_goal - p.p_WO_start) + lift;
    } else if (t <= tm.release_end) {
      p_WH = p_WH_grasp_goal;
      q_WH = q_grasp;
      f.q = q_wrap + Ramp(t, tm.transport_end, tm.release_end) * (q_pre - q_wrap);
      p_WO = p.p_WO_goal;
    } else {
      const double s = Ramp(t, tm.release_end, tm.end);
      p_WH = p_WH_grasp_goal + s * (p_WH_end - p_WH_grasp_goal);
      q_WH = q_grasp;
      f.q = q_pre + s * (q_open - q_pre);
      p_WO = p.p_WO_goal;
    }
    // Physiological tremor (seeded).
    // Draws are sequenced explicitly: argument evaluation order is unspecified in C++.
    const Eigen::Vector3d tremor_shift = noise.NormalVector();
    p_WH += p.tremor_position * tremor_shift;
    const Eigen::Vector3d tremor_axis = noise.NormalVector();
    const Eigen::AngleAxisd tremor(p.tremor_angle * tremor_axis.norm(),
                                   tremor_axis.norm() > 0 ? tremor_axis.normalized()
                                                          : Eigen::Vector3d::UnitX().eval());
    for (int d = 0; d < kNumHandDofs; ++d) {
      if (d % 4 == 3 && d > kThumbIp) continue;  // DIP follows PIP
      f.q[d] += p.tremor_angle * noise.Normal();
    }
    CoupleDipsToPips(&f.q);
    f.X_WH = Eigen::Isometry3d::Identity();
    f.X_WH.linear() = (tremor * q_WH).normalized().toRotationMatrix();
    f.X_WH.translation() = p_WH;
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    X_WO.translation() = p_WO;
    f.objects.push_back({p.object_id, X_WO});
    demo.frames.push_back(std::move(f));
  }
  return demo;
}

}  // namespace pbd
