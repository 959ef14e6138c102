#include "core/grasp_synthesizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/fingertip_grasp.h"
#include "core/hand_contacts.h"
#include "core/primitive_shapes.h"
#include "core/units.h"

namespace pbd {
namespace {

struct KindInfo {
  SyntheticGraspKind kind;
  const char* name;
  GraspType type;
  int n_fingers;
};
constexpr KindInfo kKinds[] = {
    {SyntheticGraspKind::kCylindricalPower, "cylindrical_power", GraspType::kCylindricalPower, 0},
    {SyntheticGraspKind::kCoalHammerType1, "coal_hammer_type1", GraspType::kCoalHammerType1, 0},
    {SyntheticGraspKind::kCoalHammerType2, "coal_hammer_type2", GraspType::kCoalHammerType2, 0},
    {SyntheticGraspKind::kSphericalPower, "spherical_power", GraspType::kSphericalPower, 0},
    {SyntheticGraspKind::kTripod, "tripod", GraspType::kTripod, 3},
    {SyntheticGraspKind::kPrismaticPrecision, "prismatic_precision", GraspType::kPrismaticPrecision, 5},
    {SyntheticGraspKind::kLateralPinch, "lateral_pinch", GraspType::kLateralPinch, 2},
};

const KindInfo& Info(SyntheticGraspKind kind) {
  for (const KindInfo& k : kKinds)
    if (k.kind == kind) return k;
  return kKinds[0];
}

// Smallest clearance (m) of the segments [first, last] of a pose (H) against the object and,
// when `other_digits`, against the capsules of every other digit.
double Clearance(const HandPose& pose, const Eigen::Isometry3d& X_OH, const CollisionObject& object, int first,
                 int last, bool other_digits) {
  double c = std::numeric_limits<double>::infinity();
  for (int i = first; i <= last; ++i) {
    const PosedSegment& s = pose.segments[static_cast<size_t>(i)];
    const Eigen::Vector3d a = X_OH * s.p_HA, b = X_OH * s.p_HB;
    const Eigen::Vector3d mid = 0.5 * (a + b);
    const double bound = object.CalcBoundsDistance(mid) - 0.5 * (b - a).norm() - s.radius;
    if (bound > 0.01) {
      c = std::min(c, bound);
    } else {
      c = std::min(c, object.CalcCapsuleDistance(a, b, s.radius).distance);
    }
    if (!other_digits) continue;
    const int digit = i / kSegmentsPerDigit;
    for (int j = 0; j < kNumSegments; ++j) {
      if (j / kSegmentsPerDigit == digit) continue;
      const PosedSegment& t = pose.segments[static_cast<size_t>(j)];
      // Closest points of the two axes, sampled (cheap and sufficient for stopping a closing digit).
      double d = std::numeric_limits<double>::infinity();
      for (int u = 0; u <= 4; ++u) {
        const Eigen::Vector3d p = s.p_HA + (u / 4.0) * (s.p_HB - s.p_HA);
        const Eigen::Vector3d ab = t.p_HB - t.p_HA;
        const double lambda = std::clamp((p - t.p_HA).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
        d = std::min(d, (p - (t.p_HA + lambda * ab)).norm());
      }
      c = std::min(c, d - s.radius - t.radius);
    }
  }
  return c;
}

// Kang §7.7.3 applied to the human hand, as documented in the header.
HandJoints Close(const HandModel& model, HandJoints q, const Eigen::Isometry3d& X_OH, const CollisionObject& object,
                 const std::array<bool, kNumDigits>& close, const GraspSynthesisParams& p) {
  HandPose pose;
  for (int digit = 0; digit < kNumDigits; ++digit) {
    if (!close[static_cast<size_t>(digit)]) continue;
    const int last = digit * kSegmentsPerDigit + 2;
    // (joint, first segment it moves, DIP coupled to PIP)
    struct Stage {
      int dof;
      int first_segment;
      bool couple_dip;
    };
    std::vector<Stage> stages;
    if (digit == 0) {
      stages = {{kThumbMcp, 1, false}, {kThumbIp, 2, false}};
    } else {
      const int base = 4 * digit;
      stages = {{base + 1, digit * 3, false}, {base + 2, digit * 3 + 1, true}, {base + 3, digit * 3 + 2, false}};
    }
    const bool thumb_vs_hand = digit == 0;  // the thumb stops on the fingers too (coal-hammer)
    for (const Stage& st : stages) {
      for (;;) {
        HandJoints next = q;
        next[st.dof] += p.joint_step;
        if (st.couple_dip) next[st.dof + 1] = std::max(next[st.dof + 1], EstimateDipFromPip(next[st.dof]));
        if (next[st.dof] > model.limit(st.dof).upper) break;
        if (st.couple_dip && next[st.dof + 1] > model.limit(st.dof + 1).upper) break;
        model.CalcForwardKinematics(next, &pose);
        if (Clearance(pose, X_OH, object, st.first_segment, last, thumb_vs_hand) < p.contact_clearance) break;
        q = next;
      }
    }
  }
  return q;
}

struct Spec {
  Eigen::Matrix3d R_WH;
  HandJoints preshape;
  std::array<bool, kNumDigits> close;
  // Placement: the point p_HT of H goes to the object's bounding-box centre plus offset_W; then,
  // when approach_W is non-zero, the hand moves along it until a part comes within clearance.
  Eigen::Vector3d p_HT;
  Eigen::Vector3d offset_W;
  Eigen::Vector3d approach_W;
  // Power grasps near the object's top end (+z_W = y_H): the top lies this far radially beyond
  // the index finger's radial edge (m), leaving the thumb free of the object's side. NaN: centred.
  double top_beyond_index = std::numeric_limits<double>::quiet_NaN();
  // Precision grasps (the kind; the power kinds: none): the object is placed against the
  // fingers' preshape tips and the thumb's tip aimed at it (PlacePrecision).
  std::optional<SyntheticGraspKind> precision;
};

HandJoints Flexed(double mcp, double pip, double abd_index, double abd_ring, double abd_little) {
  HandJoints q = HandJoints::Zero();
  for (int f = 0; f < 4; ++f) {
    q[kIndexMcp + 4 * f] = mcp;
    q[kIndexPip + 4 * f] = pip;
  }
  CoupleDipsToPips(&q);
  q[kIndexAbd] = abd_index;
  q[kRingAbd] = abd_ring;
  q[kLittleAbd] = abd_little;
  return q;
}

Spec MakeSpec(const HandModel& model, SyntheticGraspKind kind) {
  Spec s;
  s.offset_W.setZero();
  s.approach_W.setZero();
  s.close = {true, true, true, true, true};
  const HandPose rest = model.CalcForwardKinematics(HandJoints::Zero());
  // Power grasps: palm facing +y_W, fingers along +x_W, thumb up (+z_W); the object's axis along
  // y_H (Kang Fig. 41); the palm's effective point aims at the object's centre.
  Eigen::Matrix3d R_power;
  R_power.col(0) = Eigen::Vector3d::UnitX();
  R_power.col(1) = Eigen::Vector3d::UnitZ();
  R_power.col(2) = -Eigen::Vector3d::UnitY();
  // Precision grasps: palm down (dorsal +z_W), fingers along +x_W.
  const Eigen::Matrix3d R_down = Eigen::Matrix3d::Identity();
  switch (kind) {
    case SyntheticGraspKind::kCylindricalPower:
    case SyntheticGraspKind::kCoalHammerType2:
    case SyntheticGraspKind::kCoalHammerType1:
    case SyntheticGraspKind::kSphericalPower: {
      s.R_WH = R_power;
      s.p_HT = rest.p_HP;
      s.offset_W = Eigen::Vector3d(0, -0.10, 0);
      s.approach_W = Eigen::Vector3d::UnitY();
      s.preshape = Flexed(DegToRad(10), DegToRad(10), 0, 0, 0);
      if (kind == SyntheticGraspKind::kCylindricalPower) {
        s.preshape[kThumbCmcFlex] = DegToRad(30);
        s.preshape[kThumbCmcAbd] = DegToRad(15);
      } else if (kind == SyntheticGraspKind::kCoalHammerType2) {
        // Kang §5.8: the thumb "placed at an angle to the cylindrical object axis" and touching
        // it. The thick cylinder across the distal palm (4 cm distal of the palm's effective
        // point, mid-length), the thumb abducted 60°: it rises proximal of the cylinder and
        // closes round it.
        s.preshape[kThumbCmcFlex] = 0.0;
        s.preshape[kThumbCmcAbd] = DegToRad(60);
        s.p_HT = rest.p_HP + Eigen::Vector3d(0.04, 0, 0);
      } else if (kind == SyntheticGraspKind::kCoalHammerType1) {
        s.top_beyond_index = 0.01;
        // The thumb extended radially in the palm plane, not closed; the thin cylinder across the
        // distal palm (3.5 cm distal of the palm's effective point: every middle phalanx 5-9 mm
        // off it, inside the 1 cm tolerance with margin), clear of the thumb.
        s.preshape[kThumbCmcFlex] = DegToRad(-20);
        s.preshape[kThumbCmcAbd] = 0.0;
        s.close[0] = false;
        s.p_HT = rest.p_HP + Eigen::Vector3d(0.035, 0, 0);
      } else {
        s.preshape = Flexed(DegToRad(5), DegToRad(5), DegToRad(15), DegToRad(12), DegToRad(20));
        s.preshape[kThumbCmcFlex] = DegToRad(10);
        s.preshape[kThumbCmcAbd] = DegToRad(60);
      }
      break;
    }
    case SyntheticGraspKind::kTripod:
    case SyntheticGraspKind::kPrismaticPrecision:
    case SyntheticGraspKind::kLateralPinch: {
      s.R_WH = R_down;
      s.preshape = Flexed(DegToRad(90), DegToRad(100), 0, 0, 0);  // curled
      s.close = {true, false, false, false, false};
      s.p_HT = rest.p_HP;
      const int fingers = kind == SyntheticGraspKind::kTripod ? 2 : kind == SyntheticGraspKind::kLateralPinch ? 1 : 4;
      const double mcp = kind == SyntheticGraspKind::kLateralPinch ? DegToRad(45) : DegToRad(30);
      const double pip = kind == SyntheticGraspKind::kLateralPinch ? DegToRad(90) : DegToRad(60);
      for (int f = 1; f <= fingers; ++f) {
        s.close[static_cast<size_t>(f)] = kind != SyntheticGraspKind::kLateralPinch;
        s.preshape[kIndexMcp + 4 * (f - 1)] = mcp;
        s.preshape[kIndexPip + 4 * (f - 1)] = pip;
        s.preshape[kIndexDip + 4 * (f - 1)] = EstimateDipFromPip(pip);
      }
      s.precision = kind;
      break;
    }
  }
  return s;
}

}  // namespace

const std::vector<SyntheticGraspKind>& AllSyntheticGraspKinds() {
  static const std::vector<SyntheticGraspKind> kAll = [] {
    std::vector<SyntheticGraspKind> all;
    for (const KindInfo& k : kKinds) all.push_back(k.kind);
    return all;
  }();
  return kAll;
}

const char* SyntheticGraspKindName(SyntheticGraspKind kind) { return Info(kind).name; }

GraspLabel IntendedGraspLabel(SyntheticGraspKind kind) {
  GraspLabel label;
  label.type = Info(kind).type;
  label.n_fingers = Info(kind).n_fingers;
  return label;
}

TriangleMesh MakeSyntheticGraspObject(SyntheticGraspKind kind) {
  switch (kind) {
    case SyntheticGraspKind::kCylindricalPower:
    case SyntheticGraspKind::kCoalHammerType2: return MakeCylinder(CmToM(3.30), CmToM(15.0));
    case SyntheticGraspKind::kCoalHammerType1: return MakeCylinder(CmToM(1.47), CmToM(15.0));
    case SyntheticGraspKind::kSphericalPower: return MakeSphere(CmToM(3.26));
    case SyntheticGraspKind::kTripod: return MakeCylinder(CmToM(1.2), CmToM(0.5));
    case SyntheticGraspKind::kPrismaticPrecision: return MakeBox(CmToM(3.0), CmToM(16.0), CmToM(0.5));
    case SyntheticGraspKind::kLateralPinch: return MakeBox(CmToM(5.0), CmToM(0.3), CmToM(2.5));  // key-like plate, on edge
  }
  return MakeCylinder(CmToM(3.30), CmToM(15.0));
}

HandJoints CloseHandOnObject(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                             const CollisionObject& object, const Eigen::Isometry3d& X_WO,
                             const std::array<bool, kNumDigits>& close, const GraspSynthesisParams& params) {
  CheckFiniteJoints(q, "hand closing");
  CheckRigidTransform(X_WH, "hand closing", "X_WH");
  CheckRigidTransform(X_WO, "hand closing", "X_WO");
  return Close(model, q, X_WO.inverse() * X_WH, object, close, params);
}

namespace {

// The fingertip precision grasps (tripod, five-fingered prismatic) posed by core/fingertip_grasp.h:
// each touching digit's tip on a point of the object's rim, every other part beyond the 1 cm
// contact tolerance (§6.3.3), so the contact web counts one segment per finger (N0 = N1). Targets
// at mid-thickness with horizontal normals; the hand above (+z_O).
std::optional<SyntheticGrasp> MakeFingertipSyntheticGrasp(const HandModel& model, SyntheticGraspKind kind, const TriangleMesh& mesh,
                                                          const CollisionObject& object, std::string* reason) {
  const MeshBounds b = object.bounds();
  const Eigen::Vector3d c = 0.5 * (b.min + b.max);
  const Eigen::Vector3d half = 0.5 * b.size();
  std::vector<FingertipTarget> targets;
  HandJoints q_nominal = MakeClawPosture();
  if (kind == SyntheticGraspKind::kTripod) {
    // Thumb opposite the index and middle, 100° apart round the disc's rim.
    const double r = half.x();
    const double angles[3] = {DegToRad(180), DegToRad(50), DegToRad(-50)};
    for (int digit = 0; digit < 3; ++digit) {
      const Eigen::Vector3d n(std::cos(angles[digit]), std::sin(angles[digit]), 0.0);
      targets.push_back({digit, c + r * n, n});
    }
    // The ring and little fingers curled out of the way.
    for (int f : {2, 3}) {
      q_nominal[kIndexMcp + 4 * f] = DegToRad(75);
      q_nominal[kIndexPip + 4 * f] = DegToRad(95);
    }
    q_nominal[kIndexAbd] = DegToRad(8);
  } else {
    // The four fingers along the plate's +x edge, 1.6 cm apart (index at +y); the thumb on the −x
    // edge opposite the index–middle gap.
    const Eigen::Vector3d n_far = Eigen::Vector3d::UnitX(), n_near = -Eigen::Vector3d::UnitX();
    for (int digit = 1; digit <= 4; ++digit) targets.push_back({digit, c + Eigen::Vector3d(half.x(), (2.5 - digit) * 0.016, 0), n_far});
    targets.push_back({0, c + Eigen::Vector3d(-half.x(), 0.008, 0), n_near});
  }
  CoupleDipsToPips(&q_nominal);
  FingertipGraspParams params;
  params.tip_clearance = 0.0015;
  params.margin = 0.002;
  params.allow_behind_tip = true;
  params.max_evaluations = 1000;
  params.reach_tolerance = 0.001;
  params.up_O = Eigen::Vector3d::UnitZ();
  const FingertipGrasp f = SolveFingertipGrasp(model, object, targets, q_nominal, params);
  if (!f.found) {
    *reason = f.reason;
    return std::nullopt;
  }
  SyntheticGrasp g;
  g.kind = kind;
  g.intended = IntendedGraspLabel(kind);
  g.mesh = mesh;
  g.q = f.q;
  g.preshape = q_nominal;
  g.X_WH = f.X_OH;  // X_WO = identity
  return g;
}

}  // namespace

SyntheticGrasp MakeSyntheticGrasp(const HandModel& model, SyntheticGraspKind kind, const TriangleMesh& mesh,
                                  const GraspSynthesisParams& params) {
  const CollisionObject object = CollisionObject::Make(mesh, std::string("synthetic grasp object (") + Info(kind).name + ")");
  if (kind == SyntheticGraspKind::kTripod || kind == SyntheticGraspKind::kPrismaticPrecision) {
    std::string reason;
    if (std::optional<SyntheticGrasp> g = MakeFingertipSyntheticGrasp(model, kind, mesh, object, &reason)) return *g;
    throw InputError(std::string("synthetic grasp (") + Info(kind).name + "): no fingertip grasp found: " + reason);
  }
  const Spec spec = MakeSpec(model, kind);
  SyntheticGrasp g;
  g.kind = kind;
  g.intended = IntendedGraspLabel(kind);
  g.mesh = mesh;
  const MeshBounds b = object.bounds();
  const Eigen::Vector3d centre = 0.5 * (b.min + b.max);
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = spec.R_WH;
  Eigen::Vector3d p_HT = spec.p_HT;
  X_WH.translation() = centre + spec.offset_W - spec.R_WH * p_HT;
  HandJoints preshape = spec.preshape;
  if (spec.precision) {
    // The fingers' preshape tips (H = W orientation here: palm down, fingers along +x). Tripod /
    // prismatic: the object's +x face (rim) 3 mm short of the mean finger tip, centred on the
    // tips in y and z; the fingers then close onto it. Lateral pinch: the plate's -y face 1 mm
    // off the radial side of the index's middle segment. Then the thumb tip is aimed at the
    // object's +y side (tripod, lateral pinch: it closes towards -y onto it) or its -x face
    // (prismatic), 3 mm off, over CMC flexion and abduction (2.5° grid, nearest tip wins).
    const HandPose pre = model.CalcForwardKinematics(preshape);
    const Eigen::Vector3d half = 0.5 * b.size();
    Eigen::Vector3d p_HO;  // object centre in H
    // The tips' pads this far above the top face (m): the closing tips land on the rim's upper
    // edge, and the middle segments stay beyond the 1 cm tolerance.
    const double kTipAboveTop = 0.003;
    Eigen::Vector3d p_H_thumb_target;
    if (*spec.precision == SyntheticGraspKind::kLateralPinch) {
      const PosedSegment& mid = pre.segments[4];
      const Eigen::Vector3d c = 0.5 * (mid.p_HA + mid.p_HB);
      double side = 0;  // the index's radial side (its segments share one plane at zero abduction)
      for (int k = 3; k <= 5; ++k) side = std::max(side, pre.segments[static_cast<size_t>(k)].p_HA.y() + pre.segments[static_cast<size_t>(k)].radius);
      p_HO = Eigen::Vector3d(c.x(), side + 0.001 + half.y(), c.z());
      p_H_thumb_target = p_HO + Eigen::Vector3d(0, half.y() + 0.003 + 0.007, 0);
    } else {
      const int n = *spec.precision == SyntheticGraspKind::kTripod ? 2 : 4;
      Eigen::Vector3d tips = Eigen::Vector3d::Zero();
      for (int f = 1; f <= n; ++f) tips += pre.p_HF[static_cast<size_t>(f)];
      tips /= n;
      if (n == 4) {  // a straight edge: no tip may start inside it (the shortest and lowest tip)
        for (int f = 1; f <= n; ++f) {
          tips.x() = std::min(tips.x(), pre.p_HF[static_cast<size_t>(f)].x());
          tips.z() = std::min(tips.z(), pre.p_HF[static_cast<size_t>(f)].z());
        }
      }

      p_HO = tips - Eigen::Vector3d(half.x() + 0.003, 0, half.z() + kTipAboveTop);
      p_H_thumb_target = *spec.precision == SyntheticGraspKind::kTripod
                             ? Eigen::Vector3d(p_HO + Eigen::Vector3d(0, half.y() + 0.003 + 0.007, 0))
                             : Eigen::Vector3d(p_HO - Eigen::Vector3d(half.x() + 0.003 + 0.001, 0, 0));
    }
    X_WH.translation() = centre - spec.R_WH * p_HO;
    const Eigen::Isometry3d X_OH = X_WH;  // X_WO = identity
    double best = std::numeric_limits<double>::infinity();
    HandJoints best_q = preshape;
    HandPose pose;
    const JointLimit& lf = model.limit(kThumbCmcFlex);
    const JointLimit& la = model.limit(kThumbCmcAbd);
    for (double flex = lf.lower; flex <= lf.upper + 1e-9; flex += DegToRad(2.5)) {
      for (double abd = la.lower; abd <= la.upper + 1e-9; abd += DegToRad(2.5)) {
        HandJoints trial = preshape;
        trial[kThumbCmcFlex] = flex;
        trial[kThumbCmcAbd] = abd;
        model.CalcForwardKinematics(trial, &pose);
        const double d = (pose.p_HF[0] - p_H_thumb_target).norm();
        if (d >= best) continue;
        if (Clearance(pose, X_OH, object, 0, 2, false) < params.contact_clearance) continue;
        best = d;
        best_q = trial;
      }
    }
    preshape = best_q;
  }
  if (!std::isnan(spec.top_beyond_index)) {
    const HandPose rest = model.CalcForwardKinematics(HandJoints::Zero());
    const double y_edge = rest.p_HJ[1][0].y() + rest.segments[3].radius;  // index MCP, radial side
    // y_H = +z_W for the power grasps: put the object's top at y_edge + top_beyond_index.
    const Eigen::Vector3d p_W_edge = X_WH * Eigen::Vector3d(0, y_edge, 0);
    X_WH.translation().z() += b.max.z() - spec.top_beyond_index - p_W_edge.z();
  }
  if (!spec.precision && spec.approach_W.squaredNorm() > 0) {
    // Kang §7.7.3 approach phase: pure translation until the hand touches.
    HandPose pose = model.CalcForwardKinematics(spec.preshape);
    for (int k = 0; k < 1000; ++k) {
      Eigen::Isometry3d next = X_WH;
      next.translation() += params.approach_step * spec.approach_W;
      HandContactParams cp;
      cp.tolerance = params.contact_clearance;
      const HandContacts c = CalcHandContacts(model, spec.preshape, next, object, g.X_WO, cp);
      // The thumb takes no part in the approach: it is placed afterwards (below).
      bool touch = false;
      for (const HandPartProximity& part : c.parts)
        if (part.finger != 1) touch = touch || part.penetrating || part.distance < params.contact_clearance;
      if (touch) break;
      X_WH = next;
    }
    (void)pose;
  }
  // The thumb's CMC posture: the preshape's or, when its thumb meets the object, the clear one
  // with the most abduction not above the preshape's, then CMC flexion nearest the preshape's
  // (2.5° grid; the first found wins). With none clear, the hand backs off along the approach
  // (the palm stands off as little as lets the thumb clear, up to 8 mm).
  HandJoints start = preshape;
  {
    HandPose pose;
    const JointLimit& lf = model.limit(kThumbCmcFlex);
    bool found = spec.precision.has_value();  // precision: the thumb is aimed above
    const Eigen::Vector3d p_WH0 = X_WH.translation();
    for (int back = 0; back <= 8 && !found; ++back) {
      X_WH.translation() = p_WH0 - 0.001 * back * spec.approach_W;
      for (double abd = spec.preshape[kThumbCmcAbd]; abd >= -1e-9 && !found; abd -= DegToRad(2.5)) {
        for (int k = 0; k <= 60 && !found; ++k) {
          const double flex = spec.preshape[kThumbCmcFlex] + (k % 2 == 0 ? 1 : -1) * DegToRad(2.5) * ((k + 1) / 2);
          if (flex < lf.lower || flex > lf.upper) continue;
          HandJoints trial = spec.preshape;
          trial[kThumbCmcAbd] = std::max(0.0, abd);
          trial[kThumbCmcFlex] = flex;
          model.CalcForwardKinematics(trial, &pose);
          if (Clearance(pose, X_WH, object, 0, 2, false) >= params.contact_clearance) {
            start = trial;
            found = true;
          }
        }
      }
    }
    if (!found) X_WH.translation() = p_WH0;
  }
  g.X_WH = X_WH;
  g.preshape = start;
  g.q = Close(model, start, X_WH, object, spec.close, params);
  return g;
}

SyntheticGrasp MakeSyntheticGrasp(const HandModel& model, SyntheticGraspKind kind, const GraspSynthesisParams& params) {
  return MakeSyntheticGrasp(model, kind, MakeSyntheticGraspObject(kind), params);
}

}  // namespace pbd
