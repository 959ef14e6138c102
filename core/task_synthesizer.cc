#include "core/task_synthesizer.h"

#include <algorithm>
#include <cmath>

#include "core/collision.h"
#include "core/demo_synthesizer.h"
#include "core/error.h"
#include "core/fingertip_grasp.h"
#include "core/motion_profiles.h"
#include "core/primitive_shapes.h"
#include "core/seeded_random.h"
#include "core/units.h"

namespace pbd {
namespace {

using Rng = SeededRandom;

// Hand postures (rad). Flexion grows as the object's grasped size shrinks.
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
  return q;
}

// The preshape at peak aperture (§4.3.1): thumb abducted, fingers spread and slightly flexed.
HandJoints PreshapePosture() {
  HandJoints q = HandJoints::Zero();
  q[kThumbCmcFlex] = DegToRad(20);
  q[kThumbCmcAbd] = DegToRad(50);
  q[kThumbMcp] = DegToRad(5);
  q[kThumbIp] = DegToRad(5);
  q[kIndexAbd] = DegToRad(8);
  q[kRingAbd] = DegToRad(5);
  q[kLittleAbd] = DegToRad(10);
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = DegToRad(12);
    q[kIndexPip + 4 * f] = DegToRad(18);
  }
  return q;
}

// Wrap posture for a grasped size (radius or half-width, m).
HandJoints GraspPosture(double radius) {
  HandJoints q = HandJoints::Zero();
  const double k = std::clamp(0.033 / radius, 0.6, 1.8);
  q[kThumbCmcFlex] = DegToRad(35);
  q[kThumbCmcAbd] = DegToRad(40);
  q[kThumbMcp] = DegToRad(25 * k);
  q[kThumbIp] = DegToRad(30 * k);
  q[kIndexAbd] = DegToRad(2);
  q[kRingAbd] = DegToRad(2);
  q[kLittleAbd] = DegToRad(4);
  const double mcp[4] = {40, 45, 48, 52};
  const double pip[4] = {55, 60, 62, 65};
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = DegToRad(std::min(mcp[f] * k, 85.0));
    q[kIndexPip + 4 * f] = DegToRad(std::min(pip[f] * k, 100.0));
  }
  return q;
}

// The preshape of a fingertip grasp (§4.3.1: the aperture opens beyond the object): the grasp
// posture with every finger's MCP and PIP 25° more extended, the fingers 5° more spread, the thumb
// 12.5° less abducted and its IP 25° more extended — the fingertip polygon about 1.5 times the
// grasp's, so the manipulation's stays below the reach's peak (§4.4.2). Kept within the limits
// of the default hand (HandModel's ranges).
double FingertipArea(const HandModel& model, const HandJoints& q) {
  const HandPose pose = model.CalcForwardKinematics(q);
  return CalcFingertipPolygon(pose.p_HF, Eigen::Vector3d::Zero()).area;
}

HandJoints OpenedFrom(const HandJoints& q_grasp) {
  HandJoints q = q_grasp;
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = std::max(q[kIndexMcp + 4 * f] - DegToRad(25), DegToRad(-45));
    q[kIndexPip + 4 * f] = std::max(q[kIndexPip + 4 * f] - DegToRad(25), 0.0);
  }
  q[kIndexAbd] = std::min(q[kIndexAbd] + DegToRad(5), DegToRad(20));
  q[kRingAbd] = std::min(q[kRingAbd] + DegToRad(5), DegToRad(20));
  q[kLittleAbd] = std::min(q[kLittleAbd] + DegToRad(5), DegToRad(30));
  q[kThumbCmcAbd] = std::max(q[kThumbCmcAbd] - DegToRad(12.5), 0.0);
  q[kThumbIp] = std::max(q[kThumbIp] - DegToRad(25), DegToRad(-20));
  CoupleDipsToPips(&q);
  return q;
}

// Minimum-jerk speed shape ds/dτ / 30 (τ²(1 − τ)²), zero outside (0, 1).
double BellShape(double tau) {
  if (tau <= 0 || tau >= 1) return 0;
  return tau * tau * (1 - tau) * (1 - tau);
}

// Reach progress s(τ) ∈ [0, 1]: minimum jerk, or with a momentary pause the normalised integral of
// the bell speed times (1 − depth·exp(−½((τ − τp)/w)²)) (tabulated, linearly interpolated).
class ReachProgress {
 public:
  explicit ReachProgress(const SubtaskSpec& spec) {
    paused_ = spec.pause_at > 0 && spec.pause_at < 1 && spec.pause_depth > 0;
    if (!paused_) return;
    const int m = 2000;
    table_.assign(m + 1, 0.0);
    auto rate = [&](double tau) {
      const double d = (tau - spec.pause_at) / spec.pause_width;
      return BellShape(tau) * (1 - std::min(spec.pause_depth, 1.0) * std::exp(-0.5 * d * d));
    };
    for (int j = 1; j <= m; ++j) {
      const double a = (j - 1.0) / m, b = static_cast<double>(j) / m;
      table_[static_cast<size_t>(j)] = table_[static_cast<size_t>(j - 1)] + 0.5 * (rate(a) + rate(b)) / m;
    }
    const double total = table_.back();
    for (double& v : table_) v /= total;
  }
  double operator()(double tau) const {
    if (!paused_) return MinimumJerk(tau);
    const double x = std::clamp(tau, 0.0, 1.0) * static_cast<double>(table_.size() - 1);
    const size_t j = std::min(static_cast<size_t>(x), table_.size() - 2);
    const double f = x - static_cast<double>(j);
    return table_[j] + f * (table_[j + 1] - table_[j]);
  }

 private:
  bool paused_ = false;
  std::vector<double> table_;
};

struct ObjectInfo {
  std::string id, model;
  double grasp_radius = 0.03;   // m, size the fingers close on
  double grasp_height = 0.075;  // m, height of the grasp point above the footprint
};

ObjectInfo PickObject(ManipulationKind kind, int i) {
  switch (kind) {
    case ManipulationKind::kInsert: return {"peg_" + std::to_string(i + 1), "objects/peg.obj", 0.0125, 0.06};
    case ManipulationKind::kScrew: return {"screw_" + std::to_string(i + 1), "objects/screw.obj", 0.006, 0.018};
    case ManipulationKind::kPickAndPlace: break;
  }
  switch (i % 3) {
    case 0: return {"cylinder_" + std::to_string(i + 1), "objects/cylinder_r33mm.obj", 0.033, 0.075};
    case 1: return {"box_" + std::to_string(i + 1), "objects/box_80x50x40mm.obj", 0.025, 0.02};
    default: return {"cylinder_" + std::to_string(i + 1), "objects/cylinder_r14_7mm.obj", 0.0147, 0.075};
  }
}

Eigen::Isometry3d MakePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// X_OH of the grasp. Side grasp (pick-and-place, insert): fingers along +x_O, thumb up, the palm
// against the object's −y side (as core/demo_synthesizer.cc). Top grasp (screw): fingers pointing
// down and closed on the head — the fingertip polygon centroid C_a (§4.3 eq. 4, the point §6.5.1
// compares with the objects) on the screw axis at grasp_height — the wrist above and to +x of the
// axis, so turning about the axis moves the wrist on a circle.
Eigen::Isometry3d GraspInObject(ManipulationKind kind, const ObjectInfo& obj, const HandModelParams& hand) {
  Eigen::Matrix3d R_OH;
  if (kind == ManipulationKind::kScrew) {
    R_OH.col(0) = -Eigen::Vector3d::UnitZ();
    R_OH.col(1) = Eigen::Vector3d::UnitY();
    R_OH.col(2) = Eigen::Vector3d::UnitX();
    // Tilted 45° about y_O, the fingertips forward of the wrist: C_a comes lower relative to the
    // curled fingers (docs/segmentation.md "Synthesizer").
    R_OH = Eigen::AngleAxisd(DegToRad(-45), Eigen::Vector3d::UnitY()).toRotationMatrix() * R_OH;
    HandJoints q = GraspPosture(obj.grasp_radius);
    CoupleDipsToPips(&q);
    const HandPose pose = HandModel::Make(hand).CalcForwardKinematics(q);
    const Eigen::Vector3d p_HC = CalcFingertipPolygon(pose.p_HF, Eigen::Vector3d::Zero()).p_C;
    Eigen::Vector3d p_OH = Eigen::Vector3d(0, 0, obj.grasp_height) - R_OH * p_HC;
    // No part of the hand below the table (z_O = 0) plus 3 mm: the curled fingers reach lower than C_a.
    double z_min = 1e9;
    for (const PosedSegment& seg : pose.segments) {
      for (const Eigen::Vector3d& e : {seg.p_HA, seg.p_HB}) z_min = std::min(z_min, (R_OH * e + p_OH).z() - seg.radius);
    }
    for (const PalmPiece& piece : pose.palm) {
      for (const Eigen::Vector3d& v : piece.p_HV) z_min = std::min(z_min, (R_OH * v + p_OH).z());
    }
    p_OH.z() += std::max(0.0, 0.003 - z_min);
    return MakePose(R_OH, p_OH);
  }
  R_OH.col(0) = Eigen::Vector3d::UnitX();
  R_OH.col(1) = Eigen::Vector3d::UnitZ();
  R_OH.col(2) = -Eigen::Vector3d::UnitY();
  const Eigen::Vector3d p_OH = Eigen::Vector3d(0, 0, obj.grasp_height) - 0.4 * hand.hand_length * R_OH.col(0) +
                               (obj.grasp_radius + 0.015) * R_OH.col(2);
  return MakePose(R_OH, p_OH);
}

// The mesh of an asset model ("objects/<stem>.obj"): the thesis object of that stem.
const TriangleMesh& ThesisObjectMesh(const std::string& model) {
  static const std::vector<ThesisObject> objects = MakeThesisObjects();  // thread-safe initialisation
  const size_t slash = model.find_last_of('/');
  std::string stem = model.substr(slash == std::string::npos ? 0 : slash + 1);
  stem = stem.substr(0, stem.find('.'));
  for (const ThesisObject& o : objects) {
    if (o.name == stem) return o.mesh;
  }
  throw InputError("task synthesis: a fingertip grasp needs one of the thesis objects (assets/objects), got '" + model + "'");
}

// The object of a lying start: its z axis along +y_W, x along +x_W, resting on the table, its
// mid-length where the standing object's footprint centre would be.
Eigen::Isometry3d LyingPose(const Eigen::Vector3d& p_start, const MeshBounds& b) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d mid_O(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()), 0.5 * (b.min.z() + b.max.z()));
  // R maps y_O to −z_W: the lowest point is y_O = b.max.y().
  const Eigen::Vector3d p = p_start + Eigen::Vector3d(0, 0, b.max.y()) - Eigen::Vector3d(R * mid_O).cwiseProduct(Eigen::Vector3d(1, 1, 0));
  return MakePose(R, p);
}

struct FingertipPlan {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  HandJoints q_grasp = HandJoints::Zero();
};

// The fingertip grasps of SynthGraspStyle (docs/segmentation.md "Synthesizer"), posed by
// SolveFingertipGrasp on the object's mesh at X_WO with the table (z_W = 0) as the support. The
// targets are laid out in W about the object's top; the hand pose search starts from a clawed
// nominal posture's pads fitted to them.
FingertipPlan PlanFingertipGrasp(const SubtaskSpec& spec, const std::string& model, const HandModelParams& hand,
                                 const Eigen::Isometry3d& X_WO) {
  const TriangleMesh& mesh = ThesisObjectMesh(model);
  const CollisionObject object = CollisionObject::Make(mesh, model);
  const MeshBounds& b = object.bounds();
  const Eigen::Matrix3d R_WO = X_WO.linear();
  std::vector<FingertipTarget> targets;
  Eigen::Vector3d p_W_top;
  auto add = [&](int digit, const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W) {
    const Eigen::Isometry3d X_OW = X_WO.inverse();
    targets.push_back({digit, X_OW * p_W, (R_WO.transpose() * n_W).normalized()});
  };
  // The posture the pose search starts from.
  HandJoints q_nominal = MakeClawPosture();
  if (spec.grasp_style == SynthGraspStyle::kFingertipDisc) {
    // Kang §8.5 first grasp: tips on the side wall 35 % of the height below the top.
    const double radius = 0.5 * (b.max.x() - b.min.x()), height = b.max.z() - b.min.z();
    const Eigen::Vector3d centre = X_WO * Eigen::Vector3d(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()), b.max.z());
    p_W_top = centre;
    const double angles[4] = {DegToRad(130), DegToRad(50), DegToRad(10), DegToRad(-30)};  // thumb, index, middle, ring
    for (int digit = 0; digit < 4; ++digit) {
      const Eigen::Vector3d n(std::cos(angles[digit]), std::sin(angles[digit]), 0.0);
      add(digit, centre + radius * n - Eigen::Vector3d(0, 0, 0.35 * height), n);
    }
    // The fingers spread round the rim, the little finger curled out of the way.
    q_nominal[kIndexAbd] = DegToRad(10);
    q_nominal[kRingAbd] = DegToRad(8);
    q_nominal[kLittleMcp] = DegToRad(75);
    q_nominal[kLittlePip] = DegToRad(95);
  } else {
    // Kang §8.5 second grasp, on an object lying along +y_W: the finger pads 30° above the far
    // side's equator, 1.6 cm apart along it (index at +y_W), centred 1 cm towards its +z_O end (the end that stays out of the hole);
    // the thumb's on the near side opposite the index–middle gap.
    const double radius = 0.5 * (b.max.x() - b.min.x());
    const Eigen::Vector3d axis_W = R_WO * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d mid = X_WO * Eigen::Vector3d(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()),
                                                      0.5 * (b.min.z() + b.max.z()) + 0.01);
    p_W_top = mid + radius * Eigen::Vector3d::UnitZ();
    const double up = DegToRad(30);
    const Eigen::Vector3d n_far(std::cos(up), 0, std::sin(up)), n_near(-std::cos(up), 0, std::sin(up));
    for (int digit = 1; digit <= 4; ++digit) add(digit, mid + (2.5 - digit) * 0.016 * axis_W + radius * n_far, n_far);
    add(0, mid + 0.008 * axis_W + radius * n_near, n_near);
  }
  CoupleDipsToPips(&q_nominal);
  FingertipGraspParams params;
  params.tip_clearance = 0.003;
  params.margin = 0.002;
  params.max_evaluations = 1000;
  params.reach_tolerance = 0.0015;  // the tip 1.5–4.5 mm off the surface: touching, not penetrating
  params.up_O = R_WO.transpose() * Eigen::Vector3d::UnitZ();
  params.support_O = Eigen::Hyperplane<double, 3>(R_WO.transpose() * Eigen::Vector3d::UnitZ(),
                                                  X_WO.inverse() * Eigen::Vector3d(p_W_top.x(), p_W_top.y(), 0.0));
  const HandModel hand_model = HandModel::Make(hand);
  const FingertipGrasp g = SolveFingertipGrasp(hand_model, object, targets, q_nominal, params);
  if (!g.found) throw InputError("task synthesis: " + model + ": " + g.reason);
  return {g.X_OH, g.q};
}

// A pose between two others: translation along the straight line plus an upward bow, rotation by
// slerp, both by the progress s.
Eigen::Isometry3d Blend(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double s, double bow) {
  const Eigen::Quaterniond qa(A.linear()), qb(B.linear());
  const Eigen::Vector3d p = A.translation() + s * (B.translation() - A.translation()) +
                            Eigen::Vector3d(0, 0, bow * std::sin(kPi * s));
  return MakePose(qa.slerp(s, qb).normalized().toRotationMatrix(), p);
}

void CheckPositive(double v, double min, const std::string& what) {
  if (!(v >= min) || !std::isfinite(v)) {
    throw InputError("task synthesis: " + what + ": expected a finite number ≥ " + FormatNumber(min) +
                     ", got " + FormatNumber(v));
  }
}

// The exact (noise-free) state at time t.
struct Sample {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  HandJoints q = HandJoints::Zero();
  int held = -1;  // subtask whose object is held, -1 none
};

struct Plan {
  struct Sub {
    SubtaskSpec spec;
    ObjectInfo obj;
    Eigen::Isometry3d X_WO_before, X_WO_after, X_OH;
    Eigen::Isometry3d X_WH_from, X_WH_grasp, X_WH_release;
    HandJoints q_from, q_pre, q_contact, q_grasp, q_release;
    double t0 = 0, t_reach_end = 0, t_manip = 0, t_manip_end = 0, t_end = 0;
    ReachProgress progress;
    explicit Sub(const SubtaskSpec& s) : spec(s), progress(s) {}
  };
  std::vector<Sub> subs;
  Eigen::Isometry3d X_WH_depart_from, X_WH_end;
  HandJoints q_depart_from;
  double t_depart = 0, t_end = 0;
};

// X_WO of subtask `sub`'s object during its manipulation at progress u ∈ [0, 1] of the phase.
Eigen::Isometry3d ManipulatedObjectPose(const Plan::Sub& sub, double u, double* finger_wave) {
  const Eigen::Vector3d p0 = sub.X_WO_before.translation(), p1 = sub.X_WO_after.translation();
  *finger_wave = 0;
  switch (sub.spec.kind) {
    case ManipulationKind::kPickAndPlace: {
      const double s = MinimumJerk(u);
      return MakePose(Eigen::Matrix3d::Identity(), p0 + s * (p1 - p0) + Eigen::Vector3d(0, 0, 0.08 * std::sin(kPi * s)));
    }
    case ManipulationKind::kInsert: {
      // Transport to 6 cm above the hole (first 60 % of the phase), overlapped from 45 % on by the
      // slow final approach down the insertion axis (the last 55 %).
      const Eigen::Vector3d above = p1 + Eigen::Vector3d(0, 0, 0.06);
      const double s1 = MinimumJerk(u / 0.6);
      const double s2 = MinimumJerk((u - 0.45) / 0.55);
      // A lying object is stood up over the transport (rotation by slerp).
      const Eigen::Matrix3d R =
          sub.spec.start_lying ? Eigen::Quaterniond(sub.X_WO_before.linear())
                                     .slerp(s1, Eigen::Quaterniond(sub.X_WO_after.linear()))
                                     .normalized()
                                     .toRotationMatrix()
                               : Eigen::Matrix3d::Identity();
      return MakePose(R, p0 + s1 * (above - p0) + Eigen::Vector3d(0, 0, 0.06 * std::sin(kPi * s1)) + s2 * (p1 - above));
    }
    case ManipulationKind::kScrew: {
      // Transport to 1.5 cm above the hole (first 35 %), then turning: periodic wrist roll about the
      // screw axis (±25°, about one cycle per second) while the screw descends into the hole.
      const Eigen::Vector3d above = p1 + Eigen::Vector3d(0, 0, 0.015);
      const double s1 = MinimumJerk(u / 0.35);
      const double w = std::clamp((u - 0.35) / 0.65, 0.0, 1.0);
      const double turn_s = 0.65 * sub.spec.manipulation_s;
      const double cycles = std::max(1.0, std::round(turn_s / 1.0));
      const double envelope = std::sin(kPi * w);
      const double roll = DegToRad(25) * std::sin(2 * kPi * cycles * w) * envelope;
      *finger_wave = std::cos(2 * kPi * cycles * w) * envelope;
      const Eigen::Vector3d p = p0 + s1 * (above - p0) + Eigen::Vector3d(0, 0, 0.05 * std::sin(kPi * s1)) +
                                MinimumJerk(w) * (p1 - above);
      return MakePose(Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix(), p);
    }
  }
  return sub.X_WO_before;
}

Sample Evaluate(const Plan& plan, double t, Eigen::Isometry3d* X_WO_held) {
  Sample out;
  for (size_t i = 0; i < plan.subs.size(); ++i) {
    const Plan::Sub& s = plan.subs[i];
    if (t > s.t_end && i + 1 < plan.subs.size()) continue;
    if (t > s.t_end) break;
    const SubtaskSpec& sp = s.spec;
    if (t <= s.t_reach_end) {  // reach: min-jerk transport; aperture peaks at peak_aperture_at
      const double tau = (t - s.t0) / sp.reach_s;
      // An upward bow of 15 % of the distance (keeps the speed single-peaked).
      const double bow = 0.15 * (s.X_WH_grasp.translation() - s.X_WH_from.translation()).norm();
      out.X_WH = Blend(s.X_WH_from, s.X_WH_grasp, s.progress(tau), bow);
      const HandJoints& q_pre = s.q_pre;
      out.q = tau < sp.peak_aperture_at
                  ? HandJoints(s.q_from + MinimumJerk(tau / sp.peak_aperture_at) * (q_pre - s.q_from))
                  : HandJoints(q_pre + MinimumJerk((tau - sp.peak_aperture_at) / (1 - sp.peak_aperture_at)) *
                                           (s.q_contact - q_pre));
      if (sp.narrow_at > 0 && sp.narrow_at < 1) {  // Kang §4.4.4: the aperture narrowed mid-reach
        const double d = (tau - sp.narrow_at) / sp.narrow_width;
        out.q += sp.narrow_depth * std::exp(-0.5 * d * d) * HandJoints(s.q_contact - out.q);
      }
      return out;
    }
    if (t <= s.t_manip) {  // grasp rest: the fingers close onto the object
      out.X_WH = s.X_WH_grasp;
      out.q = s.q_contact + MinimumJerk((t - s.t_reach_end) / (0.7 * sp.grasp_rest_s)) * (s.q_grasp - s.q_contact);
      out.held = static_cast<int>(i);
      *X_WO_held = s.X_WO_before;
      return out;
    }
    if (t <= s.t_manip_end) {  // manipulation: the object moves rigidly with the hand
      double wave = 0;
      *X_WO_held = ManipulatedObjectPose(s, (t - s.t_manip) / sp.manipulation_s, &wave);
      out.X_WH = *X_WO_held * s.X_OH;
      out.q = s.q_grasp;
      for (int f = 0; f < 4; ++f) {
        out.q[kIndexMcp + 4 * f] += DegToRad(4) * wave;
        out.q[kIndexPip + 4 * f] += DegToRad(6) * wave;
      }
      out.q[kThumbIp] -= DegToRad(5) * wave;
      out.held = static_cast<int>(i);
      return out;
    }
    // ungrasp rest: the fingers open, the hand still
    out.X_WH = s.X_WH_release;
    out.q = s.q_grasp + MinimumJerk((t - s.t_manip_end) / (0.7 * sp.ungrasp_rest_s)) * (s.q_release - s.q_grasp);
    return out;
  }
  // depart: back away and up, the hand relaxing
  const double s = MinimumJerk((t - plan.t_depart) / (plan.t_end - plan.t_depart));
  out.X_WH = Blend(plan.X_WH_depart_from, plan.X_WH_end, s, 0.0);
  out.q = plan.q_depart_from + s * (OpenPosture() - plan.q_depart_from);
  return out;
}

int NearestFrame(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) return 0;
  if (it == times.end()) return static_cast<int>(times.size()) - 1;
  const int j = static_cast<int>(it - times.begin());
  return (*it - t) < (t - times[static_cast<size_t>(j - 1)]) ? j : j - 1;
}

}  // namespace

const char* ManipulationKindName(ManipulationKind kind) {
  switch (kind) {
    case ManipulationKind::kPickAndPlace: return "pick_and_place";
    case ManipulationKind::kInsert: return "insert";
    case ManipulationKind::kScrew: return "screw";
  }
  return "unknown";
}

ManipulationKind ParseManipulationKind(std::string_view name) {
  for (ManipulationKind k : {ManipulationKind::kPickAndPlace, ManipulationKind::kInsert, ManipulationKind::kScrew}) {
    if (name == ManipulationKindName(k)) return k;
  }
  throw InputError("unknown manipulation kind '" + std::string(name) +
                   "', expected pick_and_place, insert or screw");
}

std::vector<int> TaskTruth::Breakpoints() const {
  std::vector<int> b;
  for (const SubtaskTruth& s : subtasks) {
    b.push_back(s.grasp_frame);
    b.push_back(s.ungrasp_frame);
  }
  return b;
}

SynthesizedTask MakeTaskDemonstration(const TaskSynthesisParams& p) {
  CheckPositive(p.rate, 1e-3, "rate (Hz)");
  if (p.subtasks.empty()) throw InputError("task synthesis: subtasks: expected at least 1, got 0");
  CheckPositive(p.depart_s, 0.2, "depart_s");
  CheckPositive(p.joint_noise, 0, "joint_noise");
  CheckPositive(p.position_noise, 0, "position_noise");
  CheckPositive(p.orientation_noise, 0, "orientation_noise");
  CheckPositive(p.drift_rate, 0, "drift_rate");
  CheckPositive(p.layout_jitter, 0, "layout_jitter");
  if (!(p.drop_probability >= 0 && p.drop_probability <= 0.9)) {
    throw InputError("task synthesis: drop_probability: expected a number in [0, 0.9], got " +
                     FormatNumber(p.drop_probability));
  }
  for (size_t i = 0; i < p.subtasks.size(); ++i) {
    const SubtaskSpec& s = p.subtasks[i];
    const std::string where = "subtask " + std::to_string(i + 1) + ": ";
    CheckPositive(s.reach_s, 0.05, where + "reach_s");
    CheckPositive(s.grasp_rest_s, 0.05, where + "grasp_rest_s");
    CheckPositive(s.manipulation_s, 0.05, where + "manipulation_s");
    CheckPositive(s.ungrasp_rest_s, 0.05, where + "ungrasp_rest_s");
    if (!(s.peak_aperture_at > 0.05 && s.peak_aperture_at < 0.95)) {
      throw InputError("task synthesis: " + where + "peak_aperture_at: expected a number in (0.05, 0.95), got " +
                       FormatNumber(s.peak_aperture_at));
    }
    if (s.narrow_at > 0 && s.narrow_at < 1) {
      CheckPositive(s.narrow_width, 0.01, where + "narrow_width");
      if (!(s.narrow_depth >= 0 && s.narrow_depth <= 1)) {
        throw InputError("task synthesis: " + where + "narrow_depth: expected a number in [0, 1], got " +
                         FormatNumber(s.narrow_depth));
      }
    }
    if (s.pause_at > 0 && s.pause_at < 1) {
      CheckPositive(s.pause_width, 0.01, where + "pause_width");
      CheckPositive(s.pause_depth, 0, where + "pause_depth");
    }
    if (s.start_lying && s.kind != ManipulationKind::kInsert) {
      throw InputError("task synthesis: " + where + "start_lying: only an insert stands its object up, got " +
                       ManipulationKindName(s.kind));
    }
  }

  Rng rng(p.seed);
  // Layout (all draws first, in a fixed order): object i starts on a 3 × 5 grid in front of the
  // subject and is moved 20 cm to the left (+y); fixtures (receptacle, threaded block) sit at the goal.
  Plan plan;
  const Eigen::Matrix3d R_WH_start =
      (Eigen::AngleAxisd(DegToRad(-50), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(DegToRad(20), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix() *
      GraspInObject(ManipulationKind::kPickAndPlace, ObjectInfo{}, p.hand).linear();
  Eigen::Isometry3d X_WH_prev = MakePose(R_WH_start, Eigen::Vector3d(0.05, -0.30, 0.20));
  HandJoints q_prev = OpenPosture();
  const HandModel hand_model = HandModel::Make(p.hand);
  double t = 0;
  Demonstration demo;
  demo.name = p.name;
  demo.source_format = "synthesized";
  demo.hand = p.hand;
  for (size_t i = 0; i < p.subtasks.size(); ++i) {
    Plan::Sub sub(p.subtasks[i]);
    const int ii = static_cast<int>(i);
    sub.obj = PickObject(sub.spec.kind, ii);
    if (!sub.spec.object_model.empty()) {
      const std::string model = sub.spec.object_model;
      const size_t slash = model.find_last_of('/');
      std::string stem = model.substr(slash == std::string::npos ? 0 : slash + 1);
      stem = stem.substr(0, stem.find('.'));
      sub.obj = {sub.spec.object_id.empty() ? stem + "_" + std::to_string(i + 1) : sub.spec.object_id, model,
                 sub.spec.object_grasp_radius, sub.spec.object_grasp_height};
    }
    const double jx = rng.Uniform(-p.layout_jitter, p.layout_jitter);
    const double jy = rng.Uniform(-p.layout_jitter, p.layout_jitter);
    const Eigen::Vector3d p_start(0.36 + 0.07 * (ii % 3) + jx, -0.22 + 0.05 * (ii % 5) + jy, 0.0);
    Eigen::Vector3d p_goal = p_start + Eigen::Vector3d(0.0, 0.20, 0.0);
    const int from = sub.spec.receptacle_from;
    const bool into_earlier = sub.spec.kind == ManipulationKind::kInsert && from >= 0;
    if (into_earlier) {  // the hole of the object subtask `from` placed
      if (from >= ii) {
        throw InputError("task synthesis: subtasks[" + std::to_string(i) + "].receptacle_from: expected an earlier subtask, got " +
                         std::to_string(from));
      }
      p_goal = plan.subs[from].X_WO_after.translation();
    }
    if (sub.spec.kind == ManipulationKind::kInsert) p_goal.z() = 0.01;  // 1 cm into the receptacle's floor
    sub.X_WO_before = MakePose(Eigen::Matrix3d::Identity(), p_start);
    if (sub.spec.start_lying) sub.X_WO_before = LyingPose(p_start, CollisionObject::Make(ThesisObjectMesh(sub.obj.model), sub.obj.model).bounds());
    sub.X_WO_after = MakePose(Eigen::Matrix3d::Identity(), p_goal);
    if (sub.spec.grasp_style == SynthGraspStyle::kWrap) {
      sub.X_OH = GraspInObject(sub.spec.kind, sub.obj, p.hand);
      sub.q_grasp = GraspPosture(sub.obj.grasp_radius);
    } else {
      const FingertipPlan fingertip = PlanFingertipGrasp(sub.spec, sub.obj.model, p.hand, sub.X_WO_before);
      sub.X_OH = fingertip.X_OH;
      sub.q_grasp = fingertip.q_grasp;
    }
    sub.X_WH_from = X_WH_prev;
    sub.X_WH_grasp = sub.X_WO_before * sub.X_OH;
    sub.X_WH_release = sub.X_WO_after * sub.X_OH;
    sub.q_from = q_prev;
    sub.q_pre = PreshapePosture();
    if (sub.spec.grasp_style != SynthGraspStyle::kWrap) {
      // The wider of the usual preshape and the fingertip grasp opened (by fingertip polygon area).
      const HandJoints opened = OpenedFrom(sub.q_grasp);
      if (FingertipArea(hand_model, opened) > FingertipArea(hand_model, sub.q_pre)) sub.q_pre = opened;
    }
    sub.q_contact = sub.q_pre + 0.8 * (sub.q_grasp - sub.q_pre);
    sub.q_release = sub.q_pre + 0.3 * (sub.q_grasp - sub.q_pre);
    sub.t0 = t;
    sub.t_reach_end = t + sub.spec.reach_s;
    sub.t_manip = sub.t_reach_end + sub.spec.grasp_rest_s;
    sub.t_manip_end = sub.t_manip + sub.spec.manipulation_s;
    sub.t_end = sub.t_manip_end + sub.spec.ungrasp_rest_s;
    t = sub.t_end;
    X_WH_prev = sub.X_WH_release;
    q_prev = sub.q_release;

    DemoObject obj;
    obj.id = sub.obj.id;
    obj.model = sub.obj.model;
    obj.X_WO_before = sub.X_WO_before;
    obj.X_WO_after = sub.X_WO_after;
    demo.objects.push_back(obj);
    if (sub.spec.kind != ManipulationKind::kPickAndPlace && !into_earlier) {
      DemoObject fixture;
      const bool insert = sub.spec.kind == ManipulationKind::kInsert;
      fixture.id = (insert ? "receptacle_" : "threaded_block_") + std::to_string(i + 1);
      fixture.model = insert ? "objects/receptacle.obj" : "objects/threaded_block.obj";
      fixture.X_WO_before = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(p_goal.x(), p_goal.y(), 0.0));
      fixture.X_WO_after = fixture.X_WO_before;
      demo.objects.push_back(fixture);
    }
    plan.subs.push_back(std::move(sub));
  }
  plan.t_depart = t;
  plan.t_end = t + p.depart_s;
  plan.X_WH_depart_from = X_WH_prev;
  plan.q_depart_from = q_prev;
  plan.X_WH_end = X_WH_prev;
  plan.X_WH_end.translation() += 0.15 * X_WH_prev.linear().col(2) + Eigen::Vector3d(0, 0, 0.10);

  // Tracker drift direction (3 draws), then per nominal sample: the drop draw, position (3),
  // orientation (3) and glove (16 independent joints) noise — always drawn, so the noise of a
  // sample does not depend on which samples are dropped.
  Eigen::Vector3d drift_dir = rng.NormalVector();
  drift_dir = drift_dir.norm() > 0 ? drift_dir.normalized() : Eigen::Vector3d::UnitX();
  const int n_nominal = static_cast<int>(std::floor(plan.t_end * p.rate + 1e-9)) + 1;
  if (n_nominal < 3) {
    throw InputError("task synthesis: the recording would have " + std::to_string(n_nominal) +
                     " frame(s) at " + FormatNumber(p.rate) + " Hz; expected at least 3");
  }
  TaskTruth truth;
  truth.rate = p.rate;
  truth.seed = p.seed;
  std::vector<double> times;
  demo.frames.reserve(static_cast<size_t>(n_nominal));
  for (int i = 0; i < n_nominal; ++i) {
    const double ti = i / p.rate;
    const double drop = rng.Uniform01();
    const Eigen::Vector3d dp = rng.NormalVector();
    const Eigen::Vector3d dr = rng.NormalVector();
    HandJoints dq = HandJoints::Zero();
    for (int d = 0; d < kNumHandDofs; ++d) {
      if (d > kThumbIp && d % 4 == 3) continue;  // DIP follows PIP (the glove does not measure it)
      dq[d] = rng.Normal();
    }
    if (i > 0 && i + 1 < n_nominal && drop < p.drop_probability) {
      truth.dropped.push_back(i);
      continue;
    }
    Eigen::Isometry3d X_WO_held = Eigen::Isometry3d::Identity();
    const Sample s = Evaluate(plan, ti, &X_WO_held);
    Frame f;
    f.t = ti;
    f.q = s.q + p.joint_noise * dq;
    CoupleDipsToPips(&f.q);
    const double angle = p.orientation_noise * dr.norm();
    const Eigen::Matrix3d R_noise =
        angle > 0 ? Eigen::AngleAxisd(angle, dr.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    f.X_WH = MakePose(Eigen::Quaterniond(R_noise * s.X_WH.linear()).normalized().toRotationMatrix(),
                      s.X_WH.translation() + p.position_noise * dp + p.drift_rate * ti * drift_dir);
    if (p.track_objects) {
      size_t k = 0;
      for (size_t j = 0; j < plan.subs.size(); ++j) {
        const Plan::Sub& sub = plan.subs[j];
        Eigen::Isometry3d X_WO = ti <= sub.t_manip ? sub.X_WO_before : sub.X_WO_after;
        if (s.held == static_cast<int>(j)) X_WO = X_WO_held;
        f.objects.push_back({demo.objects[k].id, X_WO});
        ++k;
        if (sub.spec.kind != ManipulationKind::kPickAndPlace && sub.spec.receptacle_from < 0) {  // its fixture
          f.objects.push_back({demo.objects[k].id, *demo.objects[k].X_WO_before});
          ++k;
        }
      }
    }
    times.push_back(ti);
    demo.frames.push_back(std::move(f));
  }

  // Ground truth: breakpoints at the rest middles (Kang §4.4.2: the hand pauses during the grasp).
  for (const Plan::Sub& sub : plan.subs) {
    SubtaskTruth st;
    st.kind = sub.spec.kind;
    st.object_id = sub.obj.id;
    st.reach_start = sub.t0;
    st.grasp_rest_start = sub.t_reach_end;
    st.grasp_time = 0.5 * (sub.t_reach_end + sub.t_manip);
    st.manipulation_start = sub.t_manip;
    st.ungrasp_rest_start = sub.t_manip_end;
    st.ungrasp_time = 0.5 * (sub.t_manip_end + sub.t_end);
    st.ungrasp_rest_end = sub.t_end;
    st.grasp_frame = NearestFrame(times, st.grasp_time);
    st.ungrasp_frame = NearestFrame(times, st.ungrasp_time);
    st.X_WO_before = sub.X_WO_before;
    st.X_WO_after = sub.X_WO_after;
    st.X_OH_grasp = sub.X_OH;
    truth.subtasks.push_back(st);
  }
  truth.depart_start = plan.t_depart;
  truth.end = plan.t_end;
  const int n = static_cast<int>(times.size());
  truth.frame_phase.assign(static_cast<size_t>(n), Phase::kDepart);
  int from = 0;
  for (const SubtaskTruth& st : truth.subtasks) {
    for (int i = from; i < n; ++i) {
      Phase ph = Phase::kDepart;
      if (i < st.grasp_frame) ph = Phase::kPregrasp;
      else if (i == st.grasp_frame) ph = Phase::kGrasp;
      else if (i < st.ungrasp_frame) ph = Phase::kManipulation;
      else if (i == st.ungrasp_frame) ph = Phase::kUngrasp;
      else break;
      truth.frame_phase[static_cast<size_t>(i)] = ph;
      from = i + 1;
    }
  }
  return {std::move(demo), std::move(truth)};
}

TaskSynthesisParams MakeRandomTaskParams(const RandomTaskOptions& o) {
  if (o.subtasks < 1) {
    throw InputError("task synthesis: subtasks: expected at least 1, got " + std::to_string(o.subtasks));
  }
  CheckPositive(o.duration_scale, 1e-3, "duration_scale");
  CheckPositive(o.noise_scale, 0, "noise_scale");
  if (!(o.pause_probability >= 0 && o.pause_probability <= 1)) {
    throw InputError("task synthesis: pause_probability: expected a number in [0, 1], got " +
                     FormatNumber(o.pause_probability));
  }
  const double k = o.duration_scale;
  Rng rng(o.seed ^ 0x9e3779b9u);
  TaskSynthesisParams p;
  p.name = "synthesized_" + std::to_string(o.subtasks) + "_task";
  p.rate = o.rate;
  p.seed = o.seed;
  p.joint_noise *= o.noise_scale;
  p.position_noise *= o.noise_scale;
  p.orientation_noise *= o.noise_scale;
  p.drop_probability = o.drop_probability;
  p.drift_rate = o.drift_rate;
  p.track_objects = o.track_objects;
  const std::vector<ManipulationKind> kinds =
      o.kinds.empty() ? std::vector<ManipulationKind>{ManipulationKind::kPickAndPlace} : o.kinds;
  for (int i = 0; i < o.subtasks; ++i) {
    SubtaskSpec s;
    const double pick = rng.Uniform01();
    s.kind = kinds[std::min(kinds.size() - 1, static_cast<size_t>(pick * static_cast<double>(kinds.size())))];
    s.reach_s = k * rng.Uniform(1.2, 2.0);
    s.grasp_rest_s = k * rng.Uniform(0.4, 0.6);
    const double lo = s.kind == ManipulationKind::kScrew ? 2.4 : (s.kind == ManipulationKind::kInsert ? 2.0 : 1.2);
    s.manipulation_s = k * rng.Uniform(lo, lo + (s.kind == ManipulationKind::kScrew ? 1.2 : 0.8));
    s.ungrasp_rest_s = k * rng.Uniform(0.4, 0.6);
    const double pause = rng.Uniform01();
    const double at = rng.Uniform(0.3, 0.6);
    const double depth = rng.Uniform(0.5, 0.8);
    if (pause < o.pause_probability) {
      s.pause_at = at;
      s.pause_depth = depth;
    }
    p.subtasks.push_back(s);
  }
  p.depart_s = k * rng.Uniform(1.2, 1.6);
  return p;
}

}  // namespace pbd

namespace pbd {

const std::vector<std::string>& ScenarioNames() {
  static const std::vector<std::string> names{"chapter8_peg_insertion", "four_task_screw"};
  return names;
}

TaskSynthesisParams MakeScenarioParams(std::string_view name) {
  TaskSynthesisParams p;
  p.name = std::string(name);
  p.rate = 4.5;
  p.track_objects = true;
  if (name == "chapter8_peg_insertion") {
    SubtaskSpec receptacle;  // Kang §8.2: the receptacle first, §8.5's four-fingered disc grasp
    receptacle.kind = ManipulationKind::kPickAndPlace;
    receptacle.grasp_style = SynthGraspStyle::kFingertipDisc;
    receptacle.object_model = "objects/receptacle.obj";
    receptacle.object_id = "receptacle";
    receptacle.object_grasp_radius = 0.04;
    receptacle.object_grasp_height = 0.02;
    receptacle.reach_s = 1.8;
    receptacle.manipulation_s = 2.4;  // slow enough that its volume sweep rate stays below the reaches' (§4.4.2)
    SubtaskSpec peg;  // then the peg, picked up lying (§8.5's five-fingered prismatic grasp) and
                      // stood up into the receptacle where it now stands
    peg.kind = ManipulationKind::kInsert;
    peg.grasp_style = SynthGraspStyle::kFingertipPrismatic;
    peg.start_lying = true;
    peg.object_model = "objects/peg.obj";
    peg.object_id = "peg";
    peg.object_grasp_radius = 0.0125;
    peg.object_grasp_height = 0.06;
    peg.receptacle_from = 0;
    peg.reach_s = 1.8;
    peg.manipulation_s = 2.6;
    p.subtasks = {receptacle, peg};
    p.seed = 8;
    return p;
  }
  if (name == "four_task_screw") {
    SubtaskSpec a, b, c, d;
    a.kind = ManipulationKind::kPickAndPlace;
    b.kind = ManipulationKind::kInsert;
    b.manipulation_s = 2.4;
    c.kind = ManipulationKind::kScrew;
    c.manipulation_s = 6.5;
    d.kind = ManipulationKind::kPickAndPlace;
    p.subtasks = {a, b, c, d};
    p.seed = 4;
    return p;
  }
  throw InputError("unknown scenario '" + std::string(name) + "', expected chapter8_peg_insertion or four_task_screw");
}

}  // namespace pbd
