#pragma once
// Analytic grasp measures (Kang §7.3.2, §7.8.3; docs/translator.md "Grasp quality"): Yoshikawa's
// manipulability, Chiu's task compatibility index, and the Ferrari–Canny wrench-space ε that
// today's grasp planners report. Units: m, rad, N; W the world frame.
//
// The Jacobian J of a robot grasp (CalcGraspJacobian): 3 rows per finger contact (the linear
// velocity in W of the point of the contact link that coincides with the contact point), columns
// = the joints of the contact fingers (each finger's own RobotFinger::positions, fingers in
// ascending index order), entry (contact k, joint j) = ∂ṗ_k/∂θ̇_j when joint j belongs to contact
// k's finger and 0 otherwise, so J is block-diagonal per finger. Palm contacts have no row.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"
#include "core/robot_grasp.h"
#include "core/robot_model.h"

namespace pbd {

using Wrench = Eigen::Matrix<double, 6, 1>;  ///< (force (N), torque / ρ (N)) in W

/// Kang §7.3.2 (Yoshikawa [159]): manipulability √det(J Jᵀ) of an m × n Jacobian; 0 when
/// m > n or J is rank-deficient. PBD_DEMAND: finite entries.
double CalcManipulability(const Eigen::MatrixXd& jacobian);

/// One term of Chiu's compatibility index (Kang §7.8.3).
struct CompatibilityTerm {
  /// Task direction u (size m = J.rows(), unit length).
  Eigen::VectorXd u;
  double weight = 1.0;
  /// True: velocity transmission ratio β = [uᵀ(JJᵀ)⁻¹u]^(-1/2); false: force ratio
  /// α = [uᵀ(JJᵀ)u]^(-1/2).
  bool velocity = false;
  /// True: the magnitude along u is of interest, the term is α² (β²) = [uᵀ(JJᵀ)^{±1}u]⁻¹; false:
  /// accuracy along u is of interest, the term is α⁻² (β⁻²) = uᵀ(JJᵀ)^{±1}u.
  bool magnitude = false;
};

/// Kang §7.8.3 (Chiu [25]): C = Σ_i w_i α_i^{±2} + Σ_j w_j β_j^{±2}. (JJᵀ)⁻¹ is the Moore–Penrose
/// pseudo-inverse: eigenvalues of JJᵀ below 1e-12 × the largest count as 0 (a direction the
/// fingers cannot move along contributes nothing to a velocity term rather than ∞). A magnitude
/// term whose quadratic form is 0 contributes 0. PBD_DEMAND: every u sized J.rows(), finite.
double CalcCompatibilityIndex(const Eigen::MatrixXd& jacobian, const std::vector<CompatibilityTerm>& terms);

/// Kang §7.8.3, the thesis's instance: with contact k's block of rows (3k..3k+2) of J, its unit
/// outward normal n_k (force-accuracy direction, w = `normal_weight`, default 1) and two unit
/// tangents spanning the tangent plane (velocity-accuracy directions, w = `tangent_weight`,
/// default 10): C = Σ_k w_n n_kᵀ(JJᵀ)n_k + Σ_k Σ_{t ⊥ n_k} w_t tᵀ(JJᵀ)⁻¹t (the value does not
/// depend on which orthonormal tangents are used). PBD_DEMAND: J.rows() == 3 · normals.size().
double CalcContactCompatibilityIndex(const Eigen::MatrixXd& jacobian, const std::vector<Eigen::Vector3d>& normals_W,
                                     double normal_weight = 1.0, double tangent_weight = 10.0);

/// Two unit tangents (t1, t2) with (t1, t2, n) right-handed, for a unit n (deterministic).
void CalcTangentBasis(const Eigen::Vector3d& n, Eigen::Vector3d* t1, Eigen::Vector3d* t2);

/// A point contact with friction on the object.
struct WrenchContact {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact point (m)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< outward object normal (unit); the force pushes along −n_W
};

struct WrenchSpaceParams {
  double friction = 0.5;   ///< Coulomb coefficient μ (≥ 0; 0 frictionless: one wrench per contact)
  int cone_edges = 8;      ///< edges of the linearised friction cone (≥ 3)
  /// Soft-finger contacts: the largest torsional friction moment about the normal per unit normal
  /// force, γ (m, ≥ 0; 0: hard-finger point contacts). SoftFingerTorsion gives it for a pad.
  double torsional_friction = 0.0;
};

/// γ of a soft fingertip pressing a contact patch of radius `patch_radius` (m) with a Hertzian
/// pressure distribution: (3π/16) μ a (Johnson, Contact Mechanics, 1985, §5.7; the soft-finger
/// model of Salisbury 1982 and Howe & Cutkosky 1996). PBD_DEMAND: μ, a finite and ≥ 0.
double SoftFingerTorsion(double friction, double patch_radius);

/// Point contacts with Coulomb friction (Ferrari–Canny): per contact and cone edge k the force
/// f = −n + μ(cos φ_k t1 + sin φ_k t2), φ_k = 2πk/edges (unit normal component), and the wrench
/// (f, (p − p_W_centre) × f / ρ). Soft fingers (γ > 0) add, per contact, the two pure-normal-force
/// wrenches with the extreme torsional moments, (−n, ((p − c) × (−n) ± γ n) / ρ): with the cone
/// edges they span the linearised soft-contact set |f_t|/μ + |τ_n|/γ ≤ f_n. ρ > 0 (the object's
/// radius). Throws InputError for μ < 0 or non-finite, edges < 3, γ < 0 or non-finite, ρ ≤ 0 or
/// non-finite, a non-unit normal.
std::vector<Wrench> CalcContactWrenches(const std::vector<WrenchContact>& contacts, const Eigen::Vector3d& p_W_centre,
                                        double object_radius, const WrenchSpaceParams& params = {});

/// Result of the Ferrari–Canny ε computation.
struct WrenchSpaceQuality {
  /// Radius of the largest origin-centred ball in the convex hull of the wrenches; 0 when the
  /// origin is not strictly inside (or the set is degenerate).
  double epsilon = 0.0;
  bool force_closure = false;
  /// Unit outward normal of the hull facet nearest the origin (the weakest wrench direction);
  /// zero when there is no force closure.
  Wrench weakest_direction = Wrench::Zero();
  /// Why there is no force closure ("3 wrenches span 3 of 6 dimensions", "origin outside the
  /// wrench hull", "qhull failed: ..."); empty with force closure.
  std::string note;
};

/// Ferrari–Canny ε (L1: the hull of the union of the primitive wrenches, as GraspIt's ε) via Qhull
/// in 6-D. Sets of fewer than 7 wrenches or spanning fewer than 6 dimensions (singular values
/// below 1e-9 × the largest) give ε = 0 without calling Qhull; a Qhull failure gives ε = 0 with
/// the note (Qhull never prints). PBD_DEMAND: finite wrenches.
WrenchSpaceQuality CalcFerrariCannyEpsilon(const std::vector<Wrench>& wrenches);

/// Radius ρ of an object about a centre: the largest distance of a vertex of `mesh` from p_centre
/// (= the largest distance of the surface). PBD_DEMAND: a non-empty mesh.
double CalcObjectRadius(const TriangleMesh& mesh, const Eigen::Vector3d& p_centre);

struct GraspQualityParams {
  /// μ 0.5, 8 cone edges; soft fingers pressing a 5 mm patch (γ = SoftFingerTorsion(0.5, 0.005)
  /// ≈ 1.5 mm): robot fingertips and jaws are padded, and two hard point contacts can never resist
  /// a torque about the line through them (docs/translator.md "Grasp quality").
  WrenchSpaceParams wrench{0.5, 8, 3.0 * 3.14159265358979323846 / 16.0 * 0.5 * 0.005};
  double normal_weight = 1.0;    ///< Kang §7.8.3: w_i along the contact normals
  double tangent_weight = 10.0;  ///< Kang §7.8.3: w_j along the tangents
};

/// The grasp Jacobian described at the top of this header for `grasp` (q, X_WB, contacts) on
/// `model`. PBD_DEMAND: a hand model, q sized, contacts naming existing fingers (or -1) and links.
Eigen::MatrixXd CalcGraspJacobian(const RobotModel& model, const MappedGrasp& grasp);

/// RobotGraspQuality of a mapped grasp: manipulability and compatibility of CalcGraspJacobian
/// (finger contacts), ε and force closure of every contact (palm included) about p_W_centre with
/// the given object radius (m). Throws InputError as CalcContactWrenches.
RobotGraspQuality CalcRobotGraspQuality(const RobotModel& model, const MappedGrasp& grasp,
                                        const Eigen::Vector3d& p_W_centre, double object_radius,
                                        const GraspQualityParams& params = {});

}  // namespace pbd
