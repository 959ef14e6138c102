#pragma once
// Contacts between the posed hand model and an object at one frame (Kang §5.4.1, §5.7.1, §6.3.1):
// which of the 15 finger segments and the palm touch the object, where, with which object normal,
// and with which force — the input of MakeContactWeb (core/contact_web.h). Also the thumb
// abduction angle that ClassifyGrasp needs (core/grasp_taxonomy.h). docs/grasp-recognition.md
// "Contacts from the hand model" states every choice.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/contact_web.h"
#include "core/hand_model.h"

namespace pbd {

/// Within this (m) a hand part touches by any measure — the distance at which the §7.7.3 wrapping
/// of the synthetic grasps stops a joint (GraspSynthesisParams::contact_clearance) — so that a
/// segment behind its fingertip this near is a contact all the same (HandPartProximity::behind_tip).
inline constexpr double kTouchingDistance = 0.001;

/// Hand parts in contact order: 0 the palm (its convex pieces), then segment s of digit f (1 thumb
/// .. 5 little) at 1 + (f - 1) * 3 + s — the HandPose::segments order shifted by one.
inline constexpr int kNumHandParts = 1 + kNumSegments;

struct HandContactParams {
  /// A part touches when its surface is within this distance of the object (m; Kang §6.3.3: 1.0 cm).
  double tolerance = 0.01;
  /// Measured force magnitude per finger (N), indexed by Chapter 5 finger (0 palm .. 5 little),
  /// split equally over that finger's contacts along the inward object normal. Absent: no force
  /// is set and MakeContactWeb applies the §5.7.1 equal-force assumption (1 N per finger).
  std::optional<std::array<double, kNumContactFingers>> finger_forces;
  /// The order in which the palm's pieces that may be within tolerance get their exact (costly)
  /// distance, until one is within tolerance. false: nearest bound first. true: smallest piece
  /// first — about half the time when the palm touches a dense mesh (the slab's distance is most of
  /// it). Which parts touch, the contacts and interpenetration are the same either way; only the
  /// palm's reported `distance` when it touches may be another piece's (docs/grasp-recognition.md
  /// "Contacts from the hand model"). The pipeline uses true; the synthesizers, whose solvers read
  /// the palm's distance, false.
  bool palm_smallest_first = false;
};

/// Proximity of one hand part to the object, in W.
struct HandPartProximity {
  int finger = 0;   ///< Chapter 5 finger (0 palm .. 5 little)
  int segment = 0;  ///< 0 proximal .. 2 distal; the palm 0
  /// Signed surface-to-surface distance (m): ≤ 0 when the part penetrates the object. Beyond the
  /// tolerance it may be a lower bound (from bounding volumes). The palm: of its pieces, the
  /// nearest one queried — once one is within tolerance the others are only tested for
  /// interpenetration (the costly convex distance is skipped; HandContactParams::palm_smallest_first
  /// says in which order); beyond the tolerance, the nearest piece.
  double distance = 0.0;
  bool penetrating = false;
  Eigen::Vector3d p_WQ = Eigen::Vector3d::Zero();  ///< nearest object point
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< outward object normal at p_WQ
  /// Within tolerance, but the line from the part to p_WQ passes through another hand part: a
  /// hand-on-hand contact, discarded (Kang §5.7.1).
  bool on_hand = false;
  /// A digit's segment next to the fingertip (fingers: the middle phalanx; the thumb: its
  /// proximal phalanx) whose nearest approach to the object is its distal joint — the nearest
  /// object point lies beyond the plane through that joint normal to the segment's axis — while
  /// the distal segment is nearer: it reaches towards the object only through that joint, behind
  /// the fingertip, and within tolerance makes no contact of its own — unless within
  /// kTouchingDistance, where it touches all the same (a finger lying along a face, tilted tip
  /// down). Our reading of §5.7.1's "invalid" contact points that "can be determined by analyzing
  /// the hand configuration" (docs/grasp-recognition.md "Contacts from the hand model"). Set for
  /// every such segment whose exact distance was computed, at any distance (the fingertip solver
  /// reads it).
  bool behind_tip = false;
  bool touching = false;  ///< within tolerance, not on_hand, not behind_tip (beyond 1 mm): in `contacts`
};

struct HandContacts {
  /// The contacts, ready for MakeContactWeb: one per touching part, sorted by (finger, segment).
  /// A segment's contact is the object point nearest the segment's capsule; the palm's is the
  /// object point nearest its effective contact point (HandPose::p_HP, Kang §5.4.1).
  std::vector<ContactPoint> contacts;
  /// Every part, kNumHandParts entries in the order above.
  std::vector<HandPartProximity> parts;
  /// True when any part penetrates the object (Kang §6.3.1: the hand pose needs adjusting).
  bool penetrating = false;
  /// Thumb abduction (rad), CalcThumbAbduction(model, q).
  double thumb_abduction = 0.0;
};

/// Kang §5.4.1 / §5.7.1: poses the hand (joint angles q in rad, palm frame H at X_WH) against the
/// object whose model `object` sits at X_WO, and returns its contacts. Throws InputError with a
/// one-line message for a non-finite joint angle ("hand contacts: joint 'index_pip': expected a
/// finite angle, got nan"), a pose that is non-finite or not rigid (rotation part not orthonormal
/// with determinant +1 within 1e-6: "hand contacts: X_WH: ..."), a tolerance that is not a finite
/// number > 0, or a measured force that is negative or non-finite.
HandContacts CalcHandContacts(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                              const CollisionObject& object, const Eigen::Isometry3d& X_WO,
                              const HandContactParams& params = {});

/// Thumb abduction (rad) for ClassifyGrasp: the elevation of the thumb's metacarpal out of the
/// palm plane towards the volar side, asin(-d·z_H) for its unit axis d in H — 0 in the standard
/// position (extended, in the palm plane), positive volar. For this model it equals the CMC
/// abduction angle q[kThumbCmcAbd] (CMC flexion turns the thumb within the palm plane). Same for
/// a left hand. Throws InputError for a non-finite joint angle.
double CalcThumbAbduction(const HandModel& model, const HandJoints& q);

/// Checks that X is finite and rigid (orthonormal rotation, det +1, within 1e-6). Throws
/// InputError "<context>: <name>: expected a rigid transform (...)".
void CheckRigidTransform(const Eigen::Isometry3d& X, const char* context, const char* name);
/// Checks every joint angle is finite. Throws InputError "<context>: joint '<dof name>': ...".
void CheckFiniteJoints(const HandJoints& q, const char* context);

}  // namespace pbd
