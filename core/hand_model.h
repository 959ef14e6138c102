#pragma once
// The articulated human hand model of Kang §5.2: 20 angular DOF (thumb CMC ×2, MCP, IP; each
// finger abduction, MCP, PIP, DIP), anatomical joint limits, segments as capsules, the palm as
// convex pieces. Built once per subject (immutable, shared read-only); FK results are per call.
//
// Hand frame H (right hand): origin at the wrist joint centre; +x distal (wrist towards the middle
// finger's MCP), +y radial (towards the thumb side), +z = x × y dorsal (out of the back of the
// hand). The volar (palmar) side faces −z. A left hand is the right hand mirrored through H's
// x–z plane (y → −y); its frames stay right-handed (R' = S R S, S = diag(1, −1, 1)).
// Joint angles are in radians. Flexion is positive towards the palm; abduction is positive away
// from the middle finger (radial for the index, ulnar for ring and little); the middle finger's
// abduction is positive radially. Thumb CMC: flexion across the palm (positive towards the little
// finger) and abduction (positive away from the palm plane, volar).

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace pbd {

/// Finger numbering of the thesis's Chapter 5 (used in everything a person reads): 0 is the palm.
enum class Finger : int { kPalm = 0, kThumb = 1, kIndex = 2, kMiddle = 3, kRing = 4, kLittle = 5 };

enum class Handedness { kRight, kLeft };

constexpr int kNumHandDofs = 20;
constexpr int kNumDigits = 5;            // thumb, index, middle, ring, little
constexpr int kSegmentsPerDigit = 3;     // proximal, middle, distal (thumb: metacarpal, proximal, distal)
constexpr int kNumSegments = kNumDigits * kSegmentsPerDigit;  // 15 contact segments (§5.4.1)

/// Degree-of-freedom indices into HandJoints.
enum HandDof : int {
  kThumbCmcFlex = 0, kThumbCmcAbd = 1, kThumbMcp = 2, kThumbIp = 3,
  kIndexAbd = 4, kIndexMcp = 5, kIndexPip = 6, kIndexDip = 7,
  kMiddleAbd = 8, kMiddleMcp = 9, kMiddlePip = 10, kMiddleDip = 11,
  kRingAbd = 12, kRingMcp = 13, kRingPip = 14, kRingDip = 15,
  kLittleAbd = 16, kLittleMcp = 17, kLittlePip = 18, kLittleDip = 19,
};

/// Joint angles in radians, indexed by HandDof.
using HandJoints = Eigen::Matrix<double, kNumHandDofs, 1>;

/// Stable snake_case DOF names used in files ("thumb_cmc_flex", "index_pip", ...).
std::string_view HandDofName(int dof);
/// Inverse of HandDofName; returns -1 when the name is unknown.
int FindHandDof(std::string_view name);
/// Digit (thesis finger number 1..5) that a DOF belongs to.
Finger HandDofFinger(int dof);
/// "thumb", "index", "middle", "ring", "little" (and "palm" for Finger::kPalm).
std::string_view FingerName(Finger finger);

struct JointLimit {
  double lower = 0;  // rad
  double upper = 0;  // rad
};

/// Subject parameters. Segment lengths and radii follow anthropometric ratios of hand length and
/// breadth (docs/hand-model.md names the source): lengths and distal positions scale with
/// hand_length, lateral positions and radii with hand_breadth.
struct HandModelParams {
  Handedness handedness = Handedness::kRight;
  double hand_length = 0.189;   // m, wrist crease to middle fingertip (adult male 50th pct.)
  double hand_breadth = 0.086;  // m, across the metacarpal heads
};

/// A finger segment modelled as a capsule from p_HA (proximal joint) to p_HB (distal end).
struct SegmentGeometry {
  double length = 0;  // m
  double radius = 0;  // m
};

/// One posed segment.
struct PosedSegment {
  Finger finger = Finger::kThumb;
  int index = 0;                      // 0 proximal, 1 middle, 2 distal
  Eigen::Isometry3d X_HS;             // segment frame: origin at the proximal joint, +x along the bone
  Eigen::Vector3d p_HA;               // capsule axis start (proximal joint centre)
  Eigen::Vector3d p_HB;               // capsule axis end: the distal joint centre, or for a distal
                                      // segment one radius short of the tip (the cap reaches the tip)
  double radius = 0;                  // m
  Eigen::Vector3d p_HC;               // nominal contact point: mid-segment on the volar surface
  Eigen::Vector3d n_HC;               // outward volar surface normal at p_HC (unit)
};

/// A convex piece of the palm: its vertices in H (the convex hull of these points).
struct PalmPiece {
  std::vector<Eigen::Vector3d> p_HV;
};

/// Forward kinematics of one posture, all in the hand frame H.
struct HandPose {
  /// Joint centres per digit: [digit][0] = first joint (thumb CMC / finger MCP), [1], [2], and [3] = tip.
  std::array<std::array<Eigen::Vector3d, 4>, kNumDigits> p_HJ;
  /// Segments in order thumb(3), index(3), ..., little(3): index = (finger-1)*3 + segment.
  std::array<PosedSegment, kNumSegments> segments;
  /// Fingertips p_HF (pad centre at the tip of the distal segment), indexed finger-1.
  std::array<Eigen::Vector3d, kNumDigits> p_HF;
  /// The palm's effective contact point and outward volar normal (§5.4.1).
  Eigen::Vector3d p_HP;
  Eigen::Vector3d n_HP;
  /// Unit rotation axis of each DOF in H, indexed by HandDof: increasing q[j] rotates everything
  /// distal of joint j by the right-hand rule about w_HJ[j] through its joint centre (the
  /// p_HJ entry of the segment it moves). Used for analytic Jacobians (core/landmark_ik.h).
  std::array<Eigen::Vector3d, kNumHandDofs> w_HJ;
  /// The palm's convex pieces (posture-independent; the same as HandModel::palm()).
  std::vector<PalmPiece> palm;
};

class HandModel {
 public:
  /// Builds a hand for one subject. Throws InputError when a parameter is non-finite or outside a
  /// plausible human range (hand length 0.10–0.30 m, breadth 0.05–0.15 m).
  static HandModel Make(const HandModelParams& params);

  const HandModelParams& params() const { return params_; }
  const JointLimit& limit(int dof) const;
  const std::array<JointLimit, kNumHandDofs>& limits() const { return limits_; }
  /// Geometry of segment i (same order as HandPose::segments).
  const SegmentGeometry& segment(int i) const;

  /// Forward kinematics (joint angles in rad; not clamped — check limits with FindLimitViolations).
  HandPose CalcForwardKinematics(const HandJoints& q) const;
  /// The same into an existing pose, allocating nothing: fills every field except `palm`, which is
  /// left untouched (it does not depend on q; see palm()). For per-frame loops.
  void CalcForwardKinematics(const HandJoints& q, HandPose* pose) const;

  /// The palm's convex pieces in H (built once by Make).
  const std::vector<PalmPiece>& palm() const { return palm_; }

  /// The "flat hand" reference posture (all zeros) is within limits; so is this neutral posture.
  HandJoints NeutralPosture() const;

 private:
  HandModelParams params_;
  std::array<JointLimit, kNumHandDofs> limits_{};
  std::array<SegmentGeometry, kNumSegments> segments_{};
  // Fixed offsets of each digit's base joint in H, set by Make().
  std::array<Eigen::Isometry3d, kNumDigits> X_HBase_;
  std::vector<PalmPiece> palm_;
  Eigen::Vector3d p_HP_ = Eigen::Vector3d::Zero();  // palm effective contact point
  Eigen::Vector3d n_HP_ = Eigen::Vector3d::UnitZ();
};

struct LimitViolation {
  int dof = 0;
  double value = 0;  // rad
  JointLimit limit;
};

/// Every DOF of `q` outside the model's anatomical limits (never clamps).
std::vector<LimitViolation> FindLimitViolations(const HandModel& model, const HandJoints& q);

/// DIP flexion estimated from PIP flexion when the glove does not measure DIP (Kang §3.1, ref. [21]):
/// θ_DIP = (2/3) θ_PIP (docs/hand-model.md states the source).
double EstimateDipFromPip(double pip_rad);
/// Sets each finger's DIP to EstimateDipFromPip of its PIP (the thumb has no DIP).
void CoupleDipsToPips(HandJoints* q);

}  // namespace pbd
