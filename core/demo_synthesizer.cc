#include "core/demo_synthesizer.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/grasp_synthesizer.h"
#include "core/primitive_shapes.h"
#include "core/seeded_random.h"
#include "core/units.h"

namespace pbd {
namespace {

constexpr double kPalmApproach = 0.15;  // m: the reach's Bézier control point, dorsal of the grasp

double Ramp(double t, double t0, double t1) { return MinimumJerk((t - t0) / (t1 - t0)); }

// The relaxed open hand of the approach and the departure.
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

  // The grasp (Kang §5.7.1 Table 7 expt 2, the type 2 coal-hammer grasp of the 3.3 cm cylinder):
  // core/grasp_synthesizer's, posed on this cylinder — the hand to the object's −y side, palm
  // facing +y_W, fingers along +x_W, thumb up (y_H = +z_W) and abducted; the digits closed round
  // the cylinder from its preshape (§7.7.3 wrapping applied to the human hand).
  const HandModel model = HandModel::Make(p.hand);
  const SyntheticGrasp grasp = MakeSyntheticGrasp(model, SyntheticGraspKind::kCoalHammerType2,
                                                  MakeCylinder(p.object_radius, p.object_height));
  const Eigen::Isometry3d X_OH = grasp.X_WO.inverse() * grasp.X_WH;
  const Eigen::Matrix3d R_WH = X_OH.linear();
  const HandJoints q_open = OpenPosture();
  const HandJoints& q_pre = grasp.preshape;
  const HandJoints& q_wrap = grasp.q;
  const Eigen::Vector3d p_OH_grasp = X_OH.translation();
  const Eigen::Vector3d p_WH_grasp_start = p.p_WO_start + p_OH_grasp;
  const Eigen::Vector3d p_WH_grasp_goal = p.p_WO_goal + p_OH_grasp;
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
      // Reach: a quadratic Bézier whose control point stands kPalmApproach behind the grasp
      // position (dorsal), so the hand arrives palm first, along the palm's normal (the §7.7.2
      // approach vector), with a slight upward bow; orientation turns towards the grasp.
      const Eigen::Vector3d p_WH_control = p_WH_grasp_start + kPalmApproach * R_WH.col(2);
      p_WH = (1 - s) * (1 - s) * p.p_WH_start + 2 * (1 - s) * s * p_WH_control + s * s * p_WH_grasp_start +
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
    // A joint at its limit (the wrapped thumb's MCP rests at 0°) trembles inside it only; a DIP
    // follows its PIP's tremor by the §3.1 coupling (the wrap's DIPs close beyond ⅔ PIP).
    const HandJoints q_steady = f.q;
    for (int d = 0; d < kNumHandDofs; ++d) {
      if (d % 4 == 3 && d > kThumbIp) continue;
      f.q[d] = std::clamp(f.q[d] + p.tremor_angle * noise.Normal(), model.limit(d).lower, model.limit(d).upper);
    }
    for (int pip = kIndexPip; pip < kNumHandDofs; pip += 4) {
      const double dip = q_steady[pip + 1] + EstimateDipFromPip(f.q[pip]) - EstimateDipFromPip(q_steady[pip]);
      f.q[pip + 1] = std::clamp(dip, model.limit(pip + 1).lower, model.limit(pip + 1).upper);
    }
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
