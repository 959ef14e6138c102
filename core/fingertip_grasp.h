#pragma once
// Human fingertip precision grasps posed on an object, for synthesised demonstrations (the
// Chapter 8 receptacle's four-fingered disc grasp and the peg's five-fingered prismatic grasp,
// Kang §8.5): each touching digit's tip on a given surface point, every other hand part farther
// from the object than grasp recognition's contact tolerance (Kang §6.3.3: 1.0 cm), so that the
// contact web counts one segment per finger (N0 = N1, §5.8.3's fingertip grasp). The hand pose is
// searched by Nelder–Mead from a rigid fit of a nominal posture; the digits reach their points by
// damped least squares with the glove's DIP = ⅔ PIP coupling. Deterministic.
// docs/segmentation.md "Synthesizer".

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/hand_model.h"

namespace pbd {

/// Where one digit's tip goes: a point on the object's surface and the outward normal there (O).
struct FingertipTarget {
  int digit = 0;  ///< 0 thumb .. 4 little
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();
};

struct FingertipGraspParams {
  /// The fingertip's cap (the distal capsule's end) stands this far off its surface point along
  /// the normal (m): several times the recordings' sensor noise at a fingertip, well inside the
  /// tolerance.
  double tip_clearance = 0.002;
  /// Grasp recognition's contact tolerance (m) and the margin every other part keeps beyond it.
  double tolerance = 0.01;
  double margin = 0.002;
  /// A target digit's segment behind its tip (HandPartProximity::behind_tip: its nearest approach
  /// the distal joint, the tip nearer), which grasp recognition does not count as a contact, may
  /// come within the tolerance, not within 2 mm (twice kTouchingDistance, where recognition counts
  /// it after all). Lets a tip touch a surface end-on: its middle phalanx then stands about 1 cm
  /// off (core/hand_contacts.h).
  bool allow_behind_tip = false;
  /// A digit reaches its point when its tip is within this of the target (m).
  double reach_tolerance = 0.0005;
  /// Optional support plane in O (the table): every part stays this far above it (m).
  std::optional<Eigen::Hyperplane<double, 3>> support_O;
  double support_clearance = 0.002;
  /// Nelder–Mead evaluations per start.
  int max_evaluations = 400;
  /// The start pose puts this digit's tip on its point with its distal segment end-on (the first
  /// target's digit when it has none), the hand's radial axis along up_O × n there (O).
  int anchor_digit = 2;
  Eigen::Vector3d up_O = Eigen::Vector3d::UnitZ();
};

struct FingertipGrasp {
  bool found = false;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  ///< the chosen hand pose
  HandJoints q = HandJoints::Zero();                       ///< rad, within the model's limits
  int evaluations = 0;             ///< hand poses evaluated
  double clearance = 0.0;          ///< nearest non-contact part to the object (m)
  double max_tip_error = 0.0;      ///< worst tip distance from its target (m)
  /// Why no candidate serves (one line, counting what each test rejected); empty when found.
  std::string reason;
};

/// The clawed posture fingertip grasps start from: the fingers MCP 30°, PIP 90°, DIP ⅔ PIP (the
/// distal segments meet a surface end-on, which keeps the middle phalanges out of the tolerance),
/// the thumb opposed (CMC flexion 0°, abduction 65°, MCP 10°, IP 20°).
HandJoints MakeClawPosture();

/// Poses the hand for `targets` (at most one per digit, at least three) on `object` (O). The hand
/// pose starts as `q_nominal` with the anchor digit's tip on its point, its distal segment end-on
/// (FingertipGraspParams::anchor_digit), and NLopt's Nelder–Mead moves it (from there, then —
/// while no start has ended on an acceptable pose — pitched ±15° about H's y) to drive a
/// penalty to 0: each evaluation solves every target digit's joints for its tip from
/// `q_nominal`'s (damped least squares, three starts; the other digits keep q_nominal's), then
/// sums the squared shortfalls — tips off their points, a target digit's distal segment beyond
/// the tolerance, any other part (the palm, the other segments, the other digits) nearer than
/// tolerance + margin + 1 mm, parts under the support — plus a large term for a penetration.
/// found: every tip reached, nothing penetrating or under the support, every other part beyond
/// tolerance + margin. Throws InputError for a digit outside 0..4, a repeated digit, a non-unit
/// normal, fewer than three targets.
FingertipGrasp SolveFingertipGrasp(const HandModel& model, const CollisionObject& object,
                                   const std::vector<FingertipTarget>& targets, const HandJoints& q_nominal,
                                   const FingertipGraspParams& params = {});

}  // namespace pbd
