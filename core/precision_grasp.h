#pragma once
// Kang §7.8: generating a fingertip precision grasp on a robot hand from the human grasp — the
// robot contact points estimated from the human ones (§7.8.2), the contact frame F_c (§7.8.1), the
// initial hand pose from F_c, and the two-level local optimisation of Chiu's compatibility index
// (§7.8.3): NLopt's Nelder–Mead over the hand pose (outer), Yoshikawa's null-space gradient over
// the finger joints with the fingertips held on the contacts (inner). The choices the thesis leaves
// open are in docs/translator.md "Fingertip precision grasp (§7.8)". Units: m, rad; W the world
// frame, O the object frame, P the hand's pivot frame, B the hand's base (root link).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/collision.h"
#include "core/contact_web.h"
#include "core/grasp_quality.h"
#include "core/robot_grasp.h"
#include "core/robot_model.h"
#include "core/surface_sampling.h"
#include "core/units.h"

namespace pbd {

/// Kang §7.8.1: the contact frame F_c, in W. Axes (l, m, n) are right-handed unit vectors.
struct ContactFrame {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();      ///< centre ½(p_c0 + mean p_ci) (m)
  Eigen::Vector3d l = Eigen::Vector3d::UnitX();     ///< Σ(p_ci − p_c0), in the plane Π, normalised
  Eigen::Vector3d m = Eigen::Vector3d::UnitY();     ///< n × l
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();     ///< ±v, the normal of the best-fit plane Π
  /// Pose of F_c in W: origin c, rotation columns (l, m, n).
  Eigen::Isometry3d X_WC() const;
};

/// Kang §7.8.1: c = ½(p_c0 + (1/N) Σ p_ci); l = Σ (p_ci − p_c0); v the unit normal of the
/// least-squares plane Π through all N + 1 points (smallest covariance eigenvector); n = v if
/// (v × l̂)·(p_cN − p_c0) > 0, else −v; l is then made orthogonal to n (l − (l·n)n; exact for
/// coplanar points) and m = n × l. When the points are collinear (N = 1, or the two smallest
/// covariance eigenvalues both below 1e-12 × the largest + 1e-18 m²) v is `fallback_normal` made
/// orthogonal to l. When the sign rule cannot decide (p_cN − p_c0 along l: two contacts, or
/// collinear ones) and `p_inside` is given (a point inside the object), n points from c towards
/// it, so the palm (behind c along −n) stays outside the object. Throws InputError "contact
/// frame: ..." for N = 0, non-finite points, all p_ci summing to p_c0 (l = 0), or a fallback
/// normal parallel to l when it is needed.
ContactFrame CalcContactFrame(const Eigen::Vector3d& p_c0, const std::vector<Eigen::Vector3d>& p_ci,
                              const Eigen::Vector3d& fallback_normal = Eigen::Vector3d::UnitZ(),
                              const Eigen::Vector3d* p_inside = nullptr);

/// Parameters of the precision-grasp mapping. Angles in rad, lengths in m.
struct PrecisionGraspParams {
  // --- §7.8.2 contact estimation ---
  double face_cull_angle = DegToRad(45.0);   ///< θ_f: cull face points with |n_f·n| > cos θ_f
  double edge_cull_angle = DegToRad(75.0);   ///< θ_e: cull edge points with |n_e·n| > cos θ_e
  double edge_margin = 0.01;                 ///< β_m: margin of a face contact from the nearest edge
  /// A face point's "face" (for the margin rule): face points with normals within this angle of
  /// its own and within same_face_offset of its tangent plane (a planar face, a strip of a curved one).
  double same_face_angle = DegToRad(10.0);
  double same_face_offset = 0.003;
  /// Several robot fingers on a VF of one human finger: spaced this far apart along Π, across the
  /// direction from the grasp's centre (m).
  double single_finger_vf_spacing = 0.02;
  /// Robot fingertips placed side by side on one VF are at least 2 × their tip radius plus this
  /// apart (the hypotheses are spread about their centre when the human spacing is narrower).
  double fingertip_clearance = 0.005;

  // --- §7.8.3 criterion ---
  GraspQualityParams quality;  ///< w_i = 1 (normals), w_j = 10 (tangents); μ, cone edges for ε

  /// The compatibility index grows without bound as a finger nears a singular posture (the
  /// tangential velocity ratio → 0); postures whose finger Jacobian (3 × n, at the contact) has a
  /// singular value below this (m/rad) count as infeasible, so the optimum stays well-conditioned.
  double min_singular_value = 0.005;

  // --- §7.8.1 inner level: Yoshikawa's null-space gradient (fingers with > 3 joints) ---
  /// λδt is set so that the first step θ̇δt has this norm (rad); it then stays fixed.
  double inner_first_step = 0.05;
  double inner_step_threshold = 1e-3;  ///< stop when |θ̇δt| falls below this (rad)
  int inner_max_iterations = 8;
  double gradient_step = 1e-5;         ///< finite-difference step of ∂C/∂θ (rad)

  // --- fingertip IK (core/chain_ik) ---
  int ik_max_iterations = 40;
  double ik_tolerance = 1e-5;          ///< converged tip error (m)

  // --- §7.8.1 outer level: NLopt LN_NELDERMEAD over the pivot pose (t, r) in P ---
  double nm_initial_translation = 0.01;  ///< initial simplex step (m)
  double nm_initial_rotation = 0.1;      ///< initial simplex step (rad)
  double nm_ftol_rel = 1e-4;             ///< relative tolerance on C
  double nm_xtol_abs = 1e-4;             ///< absolute tolerance on the pose parameters (m, rad)
  /// Cap on objective evaluations over both phases (feasibility search: at most half): sized for
  /// < 500 ms (≈ 0.15 ms per evaluation for a 16-DOF hand; docs/performance.md).
  int nm_max_evaluations = 600;
  /// Optional NLopt wall-clock cap (s); 0: none (the default, so results do not depend on the load).
  double nm_max_time = 0.0;

  // --- initial pose ---
  /// The pivot lies at −d n̂ in F_c with d the mean height (along P's z) of the contact fingers'
  /// tips at the mid posture, at least this much (m).
  double min_pivot_offset = 0.01;

  // --- feasibility ---
  double contact_tolerance = 0.002;      ///< every fingertip within this of its contact / the surface
  /// A contact finger's tip link may overlap the object by this much (its pad rests on the surface);
  /// any other link must not penetrate at all.
  double tip_link_allowance = 0.0005;

  // --- the scene: the support (the table) and the other objects ---
  /// Optional support plane z_W = support_z (the table top) and the scene's other objects: every
  /// hand link stays clear of them at the grasp and, the hand fixed on the object, at each object
  /// pose in also_X_WO (its release, where it may stand lower or inside another object). The
  /// search keeps support_clearance (m) from them; the result is infeasible when a link is under
  /// the support or inside an obstacle.
  struct Obstacle {
    const CollisionObject* object = nullptr;  ///< not owned; must outlive the call
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    std::string name;
  };
  struct ObjectPose {
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    std::string name;                 ///< for the reason, e.g. "release"
    std::vector<Obstacle> obstacles;  ///< the other objects there
  };
  std::optional<double> support_z;
  std::vector<Obstacle> obstacles;  ///< the other objects at the grasp
  std::vector<ObjectPose> also_X_WO;
  double support_clearance = 0.003;
};

/// Kang §7.8.2 steps 1–4 for one hand: where its contact fingers touch the object.
struct RobotContactEstimate {
  /// The contact fingers (indices into the hand's fingers): the primary VF's first, then the
  /// other VFs' in mapping order, each VF's robot fingers in the order of their mid-posture tips
  /// along the pivot frame's y (matched to the VF's line from its lowest- to its highest-numbered
  /// human finger); a finger listed in two VFs is used once (its first VF). The non-primary VFs'
  /// fingers are those the mapping gave them, dealt again in the order of their tips along the
  /// pivot's y to the VFs in the order of their lowest human finger (each VF keeps its count): the
  /// physical finger order follows the human's index → little order whatever the fingers' names.
  std::vector<int> fingers;
  std::vector<int> finger_vfs;                ///< the VF (index into the mapping) each finger plays
  std::vector<Eigen::Vector3d> hypotheses_W;  ///< step 3: hypothesised points, one per finger
  std::vector<int> point_indices;             ///< step 4: chosen surface points (into the points given)
  std::vector<Eigen::Vector3d> p_W;           ///< their positions in W
  std::vector<Eigen::Vector3d> n_W;           ///< their outward normals in W
  int primary_count = 0;                      ///< how many leading fingers play the primary VF
  Eigen::Vector3d plane_normal_W = Eigen::Vector3d::UnitZ();  ///< n̂ of Π fitted to the human contacts
  /// Why no estimate could be made (one line); empty on success.
  std::string failure;
};

/// Kang §7.8.2 step 2: indices of the points that stay candidates for a contact: faces with
/// |n_f·n| ≤ cos θ_f, edges with |n_e·n| ≤ cos θ_e; corners are never candidates. n_O unit, in
/// the points' frame.
std::vector<int> CullSurfacePoints(const std::vector<OrientedPoint>& points_O, const Eigen::Vector3d& n_O,
                                   const PrecisionGraspParams& params = {});

/// Kang §7.8.2 step 3: `count` points spaced equally along the least-squares line through
/// `points` (ordered; the line is directed from the first towards the last), over the extent of
/// their projections: count = 1 → the centroid's projection (the centroid); count ≥ 2 → both
/// ends and equal steps between. PBD_DEMAND: ≥ 2 points, count ≥ 1.
std::vector<Eigen::Vector3d> CalcLineSpacedPoints(const std::vector<Eigen::Vector3d>& points, int count);

/// Kang §7.8.2 step 4: the candidate (index into points_O, from `candidates`) for hypothesis
/// p_O: the nearest candidate s, faces favoured (an edge point only when it is more than β_m
/// nearer than every face candidate); if s is a face point, the nearest point of its face (see
/// same_face_*) at least β_m from every edge or corner point whose normal faces its side
/// (n_e·n_s > 0), else (the face narrower than 2β_m) the face point farthest from the edges (the
/// centre between opposite edges; ties within 0.5 mm → the nearer to p_O). Returns -1 when
/// `candidates` is empty.
int FindContactSurfacePoint(const std::vector<OrientedPoint>& points_O, const std::vector<int>& candidates,
                            const Eigen::Vector3d& p_O, const PrecisionGraspParams& params = {});

/// Kang §7.8.2: the robot contact points for `mapping` from the human contacts (W; each human
/// finger's most distal contact stands for it) on the object (points_O in O, the object at X_WO).
/// A VF of several human fingers gets CalcLineSpacedPoints for its robot fingers; a VF of one gets
/// its contact (several robot fingers: spaced single_finger_vf_spacing apart across the direction
/// from the human contacts' centroid, in Π). Robot fingertips of one VF are kept 2 r_tip +
/// fingertip_clearance apart. Palm VFs are skipped. Failures (a VF without human contacts, fewer
/// than 2 human fingertip contacts, no candidate points, two chosen points closer than the sum of
/// their fingertips' radii) are reported in `failure`.
RobotContactEstimate EstimateRobotContacts(const RobotModel& hand, const FunctionalMapping& mapping,
                                           const std::vector<ContactPoint>& human_contacts_W,
                                           const std::vector<OrientedPoint>& points_O, const Eigen::Isometry3d& X_WO,
                                           const PrecisionGraspParams& params = {});

/// Everything the precision-grasp mapping produced.
struct PrecisionGraspResult {
  /// kind kPrecision; contacts one per contact finger (p_WC the surface point nearest the tip,
  /// gap the tip pad's signed distance to the surface), quality filled, feasible + reason.
  MappedGrasp grasp;
  RobotContactEstimate estimate;
  ContactFrame contact_frame;               ///< F_c of the estimated robot contacts
  Eigen::Isometry3d X_WP_initial = Eigen::Isometry3d::Identity();  ///< the initial pivot pose
  double initial_compatibility = 0.0;       ///< C at the initial pose and IK posture (0 if unreachable)
  double compatibility = 0.0;               ///< C of the result (the optimised criterion)
  int evaluations = 0;                      ///< outer objective evaluations
};

/// Kang §7.8: the fingertip precision grasp of `hand` (a RobotModel with a hand declaration) for
/// `mapping` on the object `object` (mesh in O, at X_WO; `points_O` its oriented surface points
/// with features, CalcOrientedSurfacePoints). p_O_centre: the object's centre for ε (O).
/// Never throws for an unreachable grasp: grasp.feasible = false with the reason. Throws
/// InputError for a model without a hand declaration ("<model>: precision grasp: expected a hand
/// declaration, got none") and as CalcContactWrenches for bad quality params.
PrecisionGraspResult CalcPrecisionGrasp(const RobotModel& hand, const FunctionalMapping& mapping,
                                        const std::vector<ContactPoint>& human_contacts_W,
                                        const CollisionObject& object, const std::vector<OrientedPoint>& points_O,
                                        const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_O_centre,
                                        const PrecisionGraspParams& params = {});

}  // namespace pbd
