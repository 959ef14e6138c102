#include "core/hand_contacts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/geometry.h"

namespace pbd {
namespace {

constexpr const char* kContext = "hand contacts";

// Distance between segments p0–p1 and q0–q1.
double SegmentSegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                              const Eigen::Vector3d& q1) {
  Eigen::Vector3d cp, cq;
  return CalcClosestPointsOfSegments(p0, p1, q0, q1, &cp, &cq);
}

}  // namespace

void CheckRigidTransform(const Eigen::Isometry3d& X, const char* context, const char* name) {
  const Eigen::Matrix3d R = X.linear();
  const bool finite = X.matrix().allFinite();
  const double ortho = finite ? (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() : 0.0;
  const double det = finite ? R.determinant() : 0.0;
  const Eigen::RowVector4d last = X.matrix().row(3);
  if (!finite) {
    throw InputError(std::string(context) + ": " + name + ": expected a rigid transform, got non-finite entries");
  }
  if (ortho > 1e-6 || std::abs(det - 1.0) > 1e-6 || (last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 0) {
    throw InputError(std::string(context) + ": " + name +
                     ": expected a rigid transform (orthonormal rotation, determinant +1), got |RᵀR - I| = " +
                     FormatNumber(ortho) + ", det = " + FormatNumber(det));
  }
}

void CheckFiniteJoints(const HandJoints& q, const char* context) {
  for (int d = 0; d < kNumHandDofs; ++d) {
    if (!std::isfinite(q[d])) {
      throw InputError(std::string(context) + ": joint '" + std::string(HandDofName(d)) +
                       "': expected a finite angle, got " + FormatNumber(q[d]));
    }
  }
}

double CalcThumbAbduction(const HandModel& model, const HandJoints& q) {
  CheckFiniteJoints(q, "thumb abduction");
  HandPose pose;
  model.CalcForwardKinematics(q, &pose);
  const Eigen::Vector3d d = pose.segments[0].X_HS.linear().col(0).normalized();
  return std::asin(std::clamp(-d.z(), -1.0, 1.0));
}

HandContacts CalcHandContacts(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                              const CollisionObject& object, const Eigen::Isometry3d& X_WO,
                              const HandContactParams& params) {
  CheckFiniteJoints(q, kContext);
  CheckRigidTransform(X_WH, kContext, "X_WH");
  CheckRigidTransform(X_WO, kContext, "X_WO");
  if (!(params.tolerance > 0) || !std::isfinite(params.tolerance)) {
    throw InputError(std::string(kContext) + ": tolerance: expected a finite distance > 0 m, got " +
                     FormatNumber(params.tolerance));
  }
  if (params.finger_forces) {
    for (int f = 0; f < kNumContactFingers; ++f) {
      const double v = (*params.finger_forces)[static_cast<size_t>(f)];
      if (!(v >= 0) || !std::isfinite(v)) {
        throw InputError(std::string(kContext) + ": measured force of the " + ContactFingerName(f) +
                         ": expected a finite force >= 0 N, got " + FormatNumber(v));
      }
    }
  }
  HandPose pose;
  model.CalcForwardKinematics(q, &pose);
  const Eigen::Isometry3d X_OH = X_WO.inverse() * X_WH;
  const Eigen::Matrix3d& R_WO = X_WO.linear();
  const double tol = params.tolerance;

  HandContacts out;
  out.parts.resize(kNumHandParts);
  std::array<Eigen::Vector3d, kNumHandParts> p_OS;  // nearest point on each part (O)
  // Capsule axes in O, for the hand-on-hand test.
  std::array<Eigen::Vector3d, kNumSegments> a_O, b_O;
  for (int i = 0; i < kNumSegments; ++i) {
    a_O[i] = X_OH * pose.segments[i].p_HA;
    b_O[i] = X_OH * pose.segments[i].p_HB;
  }

  // The palm (Kang §5.4.1): touches when a convex piece is within tolerance; its contact is the
  // object point nearest its effective contact point p_HP.
  {
    HandPartProximity& part = out.parts[0];
    part.finger = 0;
    part.segment = 0;
    double best = std::numeric_limits<double>::infinity();
    bool penetrating = false;
    // Each piece's bound: its centroid's distance to the surface less its bounding radius. The
    // pieces that may be within tolerance (bound ≤ tolerance) are queried exactly (FCL, the costly
    // part: its cost grows with the piece's size) in ascending bound or, palm_smallest_first,
    // smallest first, until one is within tolerance; whether the palm touches does not depend on
    // the order.
    struct Piece {
      std::vector<Eigen::Vector3d> p_OV;
      double bound = 0;
      double radius = 0;  // bounding radius about the centroid
    };
    std::vector<Piece> pieces;
    for (const PalmPiece& piece : model.palm()) {
      Piece pc;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& v : piece.p_HV) {
        pc.p_OV.push_back(X_OH * v);
        c += pc.p_OV.back();
      }
      c /= static_cast<double>(pc.p_OV.size());
      for (const Eigen::Vector3d& v : pc.p_OV) pc.radius = std::max(pc.radius, (v - c).norm());
      const double box = object.CalcBoundsDistance(c) - pc.radius;
      pc.bound = box > tol ? box : object.CalcPointDistance(c).distance - pc.radius;
      pieces.push_back(std::move(pc));
    }
    const bool smallest_first = params.palm_smallest_first;
    std::stable_sort(pieces.begin(), pieces.end(), [tol, smallest_first](const Piece& a, const Piece& b) {
      const bool near_a = a.bound <= tol, near_b = b.bound <= tol;
      if (!smallest_first || near_a != near_b || !near_a) return a.bound < b.bound;
      return a.radius < b.radius;
    });
    for (const Piece& pc : pieces) {
      if (best <= tol) {
        // Touching already: the other pieces matter only if they interpenetrate.
        if (pc.bound <= 0 && object.CheckConvexCollision(pc.p_OV)) penetrating = true;
        continue;
      }
      if (pc.bound > tol) {
        best = std::min(best, pc.bound);
        continue;
      }
      const SurfaceDistance d = object.CalcConvexDistance(pc.p_OV);
      penetrating = penetrating || d.penetrating;
      if (d.distance < best) {
        best = d.distance;
        p_OS[0] = d.p_OS;
      }
    }
    part.distance = best;
    part.penetrating = penetrating;
    const Eigen::Vector3d p_OP = X_OH * pose.p_HP;
    if (best <= tol) {
      const SurfaceDistance dp = object.CalcPointDistance(p_OP);
      part.p_WQ = X_WO * dp.p_OQ;
      part.n_W = R_WO * dp.n_O;
      p_OS[0] = p_OP;
    }
  }
  // The 15 segments: the object point nearest the capsule.
  std::array<bool, kNumSegments> exact{};  // the distance is exact (not a bound) and p_WQ set
  for (int i = 0; i < kNumSegments; ++i) {
    const PosedSegment& s = pose.segments[i];
    HandPartProximity& part = out.parts[i + 1];
    part.finger = static_cast<int>(s.finger);
    part.segment = s.index;
    const Eigen::Vector3d mid = 0.5 * (a_O[i] + b_O[i]);
    const double bound = object.CalcBoundsDistance(mid) - 0.5 * (b_O[i] - a_O[i]).norm() - s.radius;
    if (bound > tol) {
      part.distance = bound;  // a lower bound; far enough that the exact value does not matter
      continue;
    }
    const SurfaceDistance d = object.CalcCapsuleDistance(a_O[i], b_O[i], s.radius);
    exact[i] = true;
    part.distance = d.distance;
    part.penetrating = d.penetrating;
    part.p_WQ = X_WO * d.p_OQ;
    part.n_W = R_WO * d.n_O;
    p_OS[i + 1] = d.p_OS;
  }

  // The segment behind a fingertip (HandPartProximity::behind_tip): its nearest approach is its
  // distal joint — the object point nearest it lies beyond the plane through that joint normal to
  // its axis — and the distal segment is nearer. A touching fingertip end-on keeps its middle
  // phalanx one distal length less one middle radius (about 1 cm, the tolerance itself) from the
  // surface; wrapped round an object the segment's nearest approach lies along its length.
  for (int i = 0; i < kNumSegments; ++i) {
    if (pose.segments[i].index != 1) continue;
    HandPartProximity& part = out.parts[i + 1];
    const HandPartProximity& tip = out.parts[i + 2];
    if (!exact[i] || !exact[i + 1] || part.penetrating || !(tip.distance < part.distance)) continue;
    const Eigen::Vector3d p_OQ = X_WO.inverse() * part.p_WQ;
    part.behind_tip = (p_OQ - b_O[i]).dot(b_O[i] - a_O[i]) >= 0.0;
  }

  // Kang §5.7.1: contacts of the hand on itself are disregarded — a part within tolerance whose
  // line to the object passes through another digit's segment (the thumb lying on the index
  // finger in the coal-hammer grasp). Segments of the same digit, and for the palm the fingers'
  // proximal segments that overlap it at the knuckles, are not obstacles.
  for (int k = 0; k < kNumHandParts; ++k) {
    HandPartProximity& part = out.parts[k];
    out.penetrating = out.penetrating || part.penetrating;
    if (part.distance > tol) continue;
    if (!part.penetrating) {
      const Eigen::Vector3d p_OQ = X_WO.inverse() * part.p_WQ;
      for (int j = 0; j < kNumSegments && !part.on_hand; ++j) {
        const int finger_j = j / kSegmentsPerDigit + 1;
        if (finger_j == part.finger) continue;
        if (k == 0 && j % kSegmentsPerDigit == 0) continue;
        const double r_j = pose.segments[j].radius;
        if (SegmentSegmentDistance(p_OS[k], p_OQ, a_O[j], b_O[j]) < r_j - 1e-4) part.on_hand = true;
      }
    }
    part.touching = !part.on_hand && !(part.behind_tip && part.distance > kTouchingDistance);
  }

  // Forces (Kang §5.7.1): measured per-finger magnitudes split over the finger's contacts along
  // the inward normal; otherwise left for MakeContactWeb's equal-force assumption.
  std::array<int, kNumContactFingers> count{};
  for (const HandPartProximity& part : out.parts)
    if (part.touching) ++count[static_cast<size_t>(part.finger)];
  for (const HandPartProximity& part : out.parts) {
    if (!part.touching) continue;
    ContactPoint c;
    c.finger = part.finger;
    c.segment = part.segment;
    c.p_WQ = part.p_WQ;
    c.n_W = part.n_W;
    if (params.finger_forces) {
      const double total = (*params.finger_forces)[static_cast<size_t>(part.finger)];
      c.f_W = -part.n_W * (total / count[static_cast<size_t>(part.finger)]);
    }
    out.contacts.push_back(c);
  }
  // parts are already in (finger, segment) order: palm, then thumb 0..2, index 0..2, ...
  const Eigen::Vector3d d = pose.segments[0].X_HS.linear().col(0).normalized();
  out.thumb_abduction = std::asin(std::clamp(-d.z(), -1.0, 1.0));
  return out;
}

}  // namespace pbd
