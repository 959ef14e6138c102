#pragma once
// Synthetic human grasps with known labels, for testing grasp recognition (Kang §5.7.1 Tables 3
// and 7 objects): the hand model approaches an object and closes each joint, proximal to distal,
// until the link it moves touches the object (the wrapping behaviour of Kang §7.7.3 applied to
// the human hand). Deterministic. docs/grasp-recognition.md "Synthetic grasps" lists the choices.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/grasp_taxonomy.h"
#include "core/hand_model.h"
#include "core/mesh.h"

namespace pbd {

/// The synthetic grasps (the list), each with its intended label.
enum class SyntheticGraspKind {
  kCylindricalPower,     ///< 3.3 cm cylinder, thumb adducted, wrapping (cylindrical_power)
  kCoalHammerType1,      ///< 1.47 cm cylinder, thumb off the object (coal_hammer_type1)
  kCoalHammerType2,      ///< 3.3 cm cylinder, thumb abducted on the object (coal_hammer_type2)
  kSphericalPower,       ///< 3.26 cm sphere, fingers spread (spherical_power)
  kTripod,               ///< 2.4 cm disc, thumb + index + middle fingertips on its rim (tripod; core/fingertip_grasp.h)
  kPrismaticPrecision,   ///< 3.0 × 16 cm plate, five fingertips on its long edges (five-fingered prismatic; core/fingertip_grasp.h)
  kLateralPinch,         ///< thin plate between the thumb pad and the index's side (lateral_pinch)
};

/// Every kind, in declaration order.
const std::vector<SyntheticGraspKind>& AllSyntheticGraspKinds();
/// "cylindrical_power", "coal_hammer_type1", ... (the GraspTypeId of the intended label).
const char* SyntheticGraspKindName(SyntheticGraspKind kind);
/// The label a recogniser should give: type and number of fingers (5 for the prismatic grasp).
GraspLabel IntendedGraspLabel(SyntheticGraspKind kind);
/// The bundled primitive object of each kind (O: origin at the footprint centre, +z up, m).
TriangleMesh MakeSyntheticGraspObject(SyntheticGraspKind kind);

/// One synthesised grasp: joint angles, hand pose, the object and its pose, the intended label.
struct SyntheticGrasp {
  SyntheticGraspKind kind = SyntheticGraspKind::kCylindricalPower;
  GraspLabel intended;
  HandJoints q = HandJoints::Zero();                   ///< rad
  /// The open posture the digits closed from (rad): the kind's preshape with the thumb placed; the
  /// fingertip kinds: the fingertip solver's nominal posture.
  HandJoints preshape = HandJoints::Zero();
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< palm frame H in W
  TriangleMesh mesh;                                   ///< the object in O
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

struct GraspSynthesisParams {
  /// A link stops closing when it comes this close to the object (m).
  double contact_clearance = 0.001;
  /// Joint closing step (rad); approach step (m).
  double joint_step = 0.5 * 3.14159265358979323846 / 180.0;
  double approach_step = 0.0005;
};

/// Kang §7.7.3 wrapping, for the human hand: starting from `q`, for each digit whose `close` flag
/// is set (0 thumb .. 4 little), flexes its joints in turn, proximal to distal (thumb MCP, IP;
/// fingers MCP, PIP with DIP = ⅔ PIP, then DIP alone), each until a link it moves comes within the
/// clearance of the object or of another digit, or reaches its upper limit. Returns the closed
/// joints. Throws InputError for non-finite joints or a non-rigid pose.
HandJoints CloseHandOnObject(const HandModel& model, const HandJoints& q, const Eigen::Isometry3d& X_WH,
                             const CollisionObject& object, const Eigen::Isometry3d& X_WO,
                             const std::array<bool, kNumDigits>& close, const GraspSynthesisParams& params = {});

/// Synthesises `kind` on `mesh` (O, placed at X_WO = identity, +z up), which should be the kind's
/// object or a similar one (the YCB soup can for the 3.3 cm cylinder): power grasps approach the
/// object along +y_W until the palm or a finger is within the clearance, precision grasps place the
/// object against the preshape fingertips; the thumb is placed, then the digits close. Throws
/// InputError for an empty or invalid mesh.
SyntheticGrasp MakeSyntheticGrasp(const HandModel& model, SyntheticGraspKind kind, const TriangleMesh& mesh,
                                  const GraspSynthesisParams& params = {});
/// The same on the kind's bundled object (MakeSyntheticGraspObject).
SyntheticGrasp MakeSyntheticGrasp(const HandModel& model, SyntheticGraspKind kind,
                                  const GraspSynthesisParams& params = {});

}  // namespace pbd
