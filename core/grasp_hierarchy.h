#pragma once
// The grasp abstraction hierarchy (Kang §5.8, Fig. 40; worked hierarchies Figs. 42, 44, 46; the
// §5.8.3 schemata): WRIST+HAND at the top (the symbol), WRIST and HAND below it, the HAND holding
// the VOLAR element (the palm), the virtual fingers VF_k and the opposition spaces OPP_k (the
// signs), and the real fingers FINGER_i with their joints and segments (the signals). Each element
// is "active" when all or part of it touches the object (§5.8). Built from the results of the
// contact web, VF mapping, classification and opposition analyses; no new algorithm.
// Choices (numbering, WRIST slots, ordering): docs/grasp-recognition.md "Grasp abstraction hierarchy".

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/contact_web.h"
#include "core/grasp_taxonomy.h"
#include "core/hand_model.h"
#include "core/opposition_space.h"
#include "core/virtual_finger.h"

namespace pbd {

/// Joints per real finger in the hierarchy: J0 first joint (thumb CMC / finger MCP), J1, J2, and J3
/// the fingertip (a location only, as the thesis's FINGER1-J3 "the fingertip").
inline constexpr int kNumHierarchyJoints = 4;

/// FINGER_i-J_k (Kang §5.8: "the degree of flexion as well as the abduction angle, if applicable").
struct HierarchyJoint {
  int index = 0;                      ///< k, 0..3 (3 the fingertip)
  int dof = -1;                       ///< HandDof of the flexion, -1 for the fingertip
  std::optional<double> flex_angle;   ///< rad, positive towards the palm (when joint angles are given)
  std::optional<Eigen::Vector3d> p_WJ;  ///< joint centre (m, W) (when a hand model is given)
};

/// FINGER_i-S_k: segment k of a finger (0 proximal .. 2 distal; thumb 0 metacarpal).
struct HierarchySegment {
  int index = 0;
  bool active = false;                   ///< the segment has a contact
  int contact = -1;                      ///< index into ContactWeb::contacts, -1 inactive
  std::optional<Eigen::Vector3d> p_WQ;   ///< contact location (m, W)
  std::optional<Eigen::Vector3d> n_W;    ///< object's outward normal there (unit)
  std::optional<Eigen::Vector3d> f_W;    ///< effective force on the object there (N, W)
  std::optional<double> length;          ///< segment length (m, with a hand model)
  std::optional<double> radius;          ///< segment radius (m, with a hand model)
};

/// FINGER_i: a digit, i in Chapter 5 numbering (1 thumb .. 5 little).
struct HierarchyFinger {
  int finger = 1;
  bool active = false;     ///< any of its segments touches
  int vf = -1;             ///< index of the VF holding it, -1 when it does not touch
  /// Abduction (rad): the finger's abduction DOF; the thumb's is the thumb abduction of
  /// ClassifyGrasp (CMC abduction from the joint angles, else the classification's value).
  std::optional<double> abduct_angle;
  std::optional<double> radius;  ///< proximal segment radius (m, with a hand model)
  std::array<HierarchyJoint, kNumHierarchyJoints> joints;
  std::array<HierarchySegment, kNumFingerSegments> segments;
};

/// VOLAR: the palm surface (finger 0).
struct HierarchyVolar {
  bool active = false;
  int vf = -1;                          ///< index of the VF holding the palm, -1 inactive
  int contact = -1;                     ///< index into ContactWeb::contacts, -1 inactive
  std::optional<Eigen::Vector3d> p_WQ;  ///< effective palm contact location (m, W)
  std::optional<Eigen::Vector3d> n_W;
  std::optional<Eigen::Vector3d> f_W;
  /// Distance of the palm's volar face from the wrist-centre plane of H, |p_HP·z_H| (m, with a
  /// hand model): the thesis's HALF-THICKNESS.
  std::optional<double> half_thickness;
};

/// VF_k (Kang §5.6; 0-based as the §5.8.3 schemata).
struct HierarchyVirtualFinger {
  int index = 0;
  std::vector<int> fingers;      ///< real fingers ascending (0 palm = VOLAR)
  double cohesive_index = 1.0;   ///< C_VF
  int span = 0;                  ///< number of real fingers, the palm included (§5.8.3 SPAN)
  std::vector<int> oppositions;  ///< indices into GraspHierarchy::oppositions it belongs to, ascending
};

/// OPP_k (Kang §5.9).
struct HierarchyOpposition {
  int index = 0;
  int vf_a = 0;  ///< vf_a < vf_b
  int vf_b = 0;
  OppositionType type = OppositionType::kPad;
  double strength = 0.0;  ///< S in [0, 1]
};

/// WRIST: the pose of the palm frame H (Kang §5.8.3 WRIST PITCH, YAW). The thesis's glove had wrist
/// pitch/yaw sensors; this hand model has none, so the wrist carries X_WH and its Z-Y-X angles.
struct HierarchyWrist {
  std::optional<Eigen::Isometry3d> X_WH;
  /// R_WH = Rz(yaw)·Ry(pitch)·Rx(roll) (rad), pitch in [-π/2, π/2] (when X_WH is given).
  std::optional<double> roll, pitch, yaw;
};

/// HAND: the recognised grasp (the symbol level).
struct HierarchyHand {
  bool active = false;  ///< any contact
  GraspLabel label;
  std::string grasp_name;   ///< GraspLabelName, e.g. "TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP"
  std::string grasp_id;     ///< GraspTypeId, e.g. "coal_hammer_type2"
  bool power = false;
  bool volar = false;
  bool fingertip = false;
  double effective_cohesive_index = 0.0;  ///< C_eff of the configuration
  std::string configuration;              ///< §5.6.3 notation, e.g. "{(0)(1)(2345)}"
  std::string contact_code;               ///< e.g. "111111" (little .. palm)
  int n0 = 0;
  int n1 = 0;
  std::array<double, 3> gauss_values{};   ///< volar only (VolarCategories order)
};

/// The whole hierarchy of one grasp frame.
struct GraspHierarchy {
  int n_frames = 1;  ///< WRIST+HAND N-FRAMES: the hierarchy describes one grasp frame
  HierarchyWrist wrist;
  HierarchyHand hand;
  HierarchyVolar volar;
  std::vector<HierarchyVirtualFinger> vfs;
  std::vector<HierarchyOpposition> oppositions;
  std::array<HierarchyFinger, kNumDigits> fingers;  ///< thumb .. little (fingers[i - 1] is finger i)
};

/// The optional low-level hand state of the grasp frame.
struct GraspHierarchyHandState {
  std::optional<HandJoints> q;           ///< joint angles (rad): FLEX-ANGLE, ABDUCT-ANGLE
  std::optional<Eigen::Isometry3d> X_WH;  ///< palm frame pose: WRIST; with `model`, joint locations
  /// With X_WH: joint locations (W), segment lengths and radii, the palm half-thickness. Not owned;
  /// may be null. Joint locations need q too.
  const HandModel* model = nullptr;
};

/// Kang §5.8: assembles the hierarchy. `config` is the recognised configuration (mapping.best),
/// `oppositions` CalcOppositionSpaces(web, config). Throws InternalError when they disagree with
/// `web`: a VF finger that does not touch, a touching finger in no VF or in two, an opposition
/// naming a VF out of range. Throws InputError (from CheckRigidTransform / CheckFiniteJoints,
/// context "grasp hierarchy") for a non-rigid X_WH or a non-finite joint angle.
GraspHierarchy MakeGraspHierarchy(const ContactWeb& web, const VirtualFingerConfiguration& config,
                                  const GraspClassification& classification,
                                  const std::vector<OppositionSpace>& oppositions,
                                  const GraspHierarchyHandState& hand = {});

/// Schema names of the thesis: "WRIST+HAND", "FINGER2", "FINGER2-J1", "FINGER2-S0", "VF1", "OPP0".
std::string HierarchyFingerName(int finger);
std::string HierarchyJointName(int finger, int joint);
std::string HierarchySegmentName(int finger, int segment);

}  // namespace pbd
