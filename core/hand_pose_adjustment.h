#pragma once
// Hand-pose adjustment at the grasp frame (Kang §6.3.1 Pass 2, item 2): the tracker and glove
// errors leave the posed hand intersecting the object or hovering off it, so the hand is
// reoriented about the tracker sensor point (its position stays fixed) by direct search — every
// rotation in 1.15° increments up to 60° about 80 axes (the face centres of a once-tessellated
// icosahedron) — keeping the orientation with no interpenetration that minimises the weighted sum
// of distances between the hand's contact points and the object. docs/grasp-recognition.md
// "Hand-pose adjustment" states the choices.

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/hand_contacts.h"
#include "core/hand_model.h"
#include "core/units.h"

namespace pbd {

struct HandPoseAdjustmentParams {
  double angle_step = DegToRad(1.15);  ///< rad (Kang §6.3.1)
  double max_angle = DegToRad(60.0);   ///< rad (Kang §6.3.1)
  /// The hand's contact points are the points of the parts (palm, segments) nearest the object at
  /// the input pose, for every part whose surface is within this distance of it then (m).
  double candidate_distance = 0.03;
  /// Weight of each part in the objective, in hand-part order (core/hand_contacts.h: 0 palm, then
  /// 1 + (finger - 1) * 3 + segment). Default 1 each.
  std::array<double, kNumHandParts> weights = MakeUnitWeights();

  static std::array<double, kNumHandParts> MakeUnitWeights() {
    std::array<double, kNumHandParts> w{};
    w.fill(1.0);
    return w;
  }
};

struct HandPoseAdjustment {
  /// The adjusted hand pose: the best orientation without interpenetration; when every
  /// orientation interpenetrates (!found), the one minimising the objective plus 3 × the parts'
  /// summed penetration depth (docs/grasp-recognition.md "Hand-pose adjustment").
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  /// The rotation applied about the sensor point, in W: X_WH = [R(axis, angle) about p_W_sensor] · X_WH_in.
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
  double angle = 0.0;  ///< rad; 0 when the input pose is kept
  /// Weighted sum of contact-point-to-object distances (m) at the input and the adjusted pose.
  double objective_before = 0.0;
  double objective_after = 0.0;
  bool penetrating_before = false;  ///< did the input pose interpenetrate?
  bool found = false;               ///< a non-penetrating orientation was found
  /// When !found: the deepest part's penetration (m, on the signed-distance grid) at the input
  /// and at the returned pose; 0 otherwise.
  double penetration_before = 0.0;
  double penetration_after = 0.0;
  int orientations_evaluated = 0;   ///< objective evaluations (the input pose included)
  int collision_checks = 0;         ///< orientations tested for interpenetration
  int contact_points = 0;           ///< hand contact points in the objective
};

/// The 80 unit axes of Kang §6.3.1: face centres of an icosahedron whose faces are each split
/// into four, projected on the unit sphere (40 antipodal pairs). Deterministic order.
const std::vector<Eigen::Vector3d>& IcosahedronAxes();

/// Kang §6.3.1 Pass 2: reorients the hand (joints q, rad; pose X_WH) about p_W_sensor (the tracker
/// sensor, W, m) against the object at X_WO. Orientations are ordered by objective (ties: smaller
/// angle, then axis order) and the first without interpenetration wins (none: interpenetration
/// penalised instead, found = false); the objective is
/// evaluated for every orientation (on CollisionObject::CalcApproxSignedDistance's grid, built
/// on the object's first adjustment) and the costlier interpenetration test only in that order.
/// X_WO is the object's pose (W); the result's X_WH is in W.
/// Throws InputError (one line) for non-finite joints, a non-finite sensor point, a non-rigid
/// pose, or a non-positive/non-finite step, angle or candidate distance.
HandPoseAdjustment AdjustHandPose(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                                  const Eigen::Vector3d& p_W_sensor, const CollisionObject& object,
                                  const Eigen::Isometry3d& X_WO, const HandPoseAdjustmentParams& params = {});

}  // namespace pbd
