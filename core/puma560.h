#pragma once
// The PUMA 560 arm (Kang §7.9: the arm the thesis's grasps were executed on): standard
// Denavit–Hartenberg kinematics, forward kinematics, the closed-form inverse kinematics with all
// (up to 8) solutions and their configuration flags, the choice of the solution nearest a previous
// configuration, and the same arm as a generic RobotModel (so FK, Jacobian and damped least-squares
// IK of core/chain_ik can be checked against the closed form). docs/translator.md "Arm kinematics".
//
// Frames: B the robot base (at the floor when d1 > 0, at the shoulder when d1 = 0 as in Corke);
// DH frames 0 … 6 (frame 0 = B); F the flange, X_6F = Tz(d6). Standard (distal) DH:
// X_{i-1,i} = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i), α = (π/2, 0, −π/2, π/2, −π/2, 0).
// Units: m, rad.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/robot_model.h"
#include "core/units.h"

namespace pbd {

using Puma560Vector = Eigen::Matrix<double, 6, 1>;

/// Kinematic parameters and joint limits. Defaults: Corke, "A robotics toolbox for MATLAB",
/// IEEE RAM 3(1) 1996 (mdl_puma560: standard DH, d3 = 0.15005 m, limits of Wang & Chen 1991).
struct Puma560Params {
  double d1 = 0.0;      ///< base B to the shoulder along z0 (m); 0.67183 puts B on the floor
  double a2 = 0.4318;   ///< upper arm (m)
  double a3 = 0.0203;   ///< elbow offset (m)
  double d3 = 0.15005;  ///< shoulder offset (m)
  double d4 = 0.4318;   ///< forearm (m)
  double d6 = 0.0;      ///< wrist centre to flange along z6 (m); Corke: 0
  /// Joint limits (rad): −160…160, −45…225, −225…45, −110…170, −100…100, −266…266 degrees.
  Puma560Vector lower = (Puma560Vector() << DegToRad(-160), DegToRad(-45), DegToRad(-225), DegToRad(-110),
                         DegToRad(-100), DegToRad(-266)).finished();
  Puma560Vector upper = (Puma560Vector() << DegToRad(160), DegToRad(225), DegToRad(45), DegToRad(170),
                         DegToRad(100), DegToRad(266)).finished();
  /// Joint velocity limits (rad/s). Not part of the DH source: 1 rad/s per joint, as the
  /// shared puma560_dh.urdf; a conservative placeholder for trajectory timing.
  Puma560Vector velocity_limits = Puma560Vector::Constant(1.0);
};

/// Forward kinematics: the flange pose in the base, X_BF(q). No checks, no allocation.
Eigen::Isometry3d CalcPuma560Fk(const Puma560Params& params, const Puma560Vector& q);

/// The DH frame poses X_B1 … X_B6 (index 0 … 5) for q.
std::array<Eigen::Isometry3d, 6> CalcPuma560DhFrames(const Puma560Params& params, const Puma560Vector& q);

/// Shoulder: kRighty when the wrist centre lies in front of the shoulder (u = p·(c1, s1, 0) ≥ 0,
/// as at q = 0; Paul's "righty"), kLefty when it is reached over the back (u < 0).
enum class Puma560Shoulder : std::uint8_t { kRighty, kLefty };
/// Elbow: kUp when the elbow lies above the straight line from the shoulder (joint-2 axis) to the
/// wrist centre (as at Corke's qn), kDown below it (as at q = 0).
enum class Puma560Elbow : std::uint8_t { kUp, kDown };
/// Wrist: kNoFlip has θ5 ≥ 0, kFlip θ5 < 0 (θ4 + π, −θ5, θ6 + π: the same flange orientation;
/// at θ5 = 0 the branch with θ4 + π).
enum class Puma560Wrist : std::uint8_t { kNoFlip, kFlip };

/// "righty" / "lefty", "up" / "down", "noflip" / "flip".
const char* Puma560ShoulderName(Puma560Shoulder shoulder);
const char* Puma560ElbowName(Puma560Elbow elbow);
const char* Puma560WristName(Puma560Wrist wrist);

/// One closed-form solution.
struct Puma560Solution {
  /// Joint angles (rad). Each angle is the representative θ + 2πk that lies within its joint's
  /// limits (the one nearest 0 when several do); a joint with none keeps θ in (−π, π].
  Puma560Vector q = Puma560Vector::Zero();
  Puma560Shoulder shoulder = Puma560Shoulder::kRighty;
  Puma560Elbow elbow = Puma560Elbow::kDown;
  Puma560Wrist wrist = Puma560Wrist::kNoFlip;
  bool within_limits = true;
  /// Bit j set: joint j + 1 has no representative within its limits.
  std::uint8_t limit_violations = 0;
  /// |sin θ5| below the singularity tolerance: only θ4 + θ6 (θ5 = 0) or θ4 − θ6 (θ5 = π) is
  /// determined; θ4 was set to Puma560IkOptions::singular_q4 and θ6 follows.
  bool wrist_singular = false;
  /// The wrist centre on the cylinder of radius |d3| about z0 (u = 0): righty and lefty coincide.
  bool shoulder_singular = false;
  /// Arm fully stretched or folded (elbow up and down coincide).
  bool elbow_singular = false;
};

struct Puma560IkOptions {
  /// false: only solutions within the joint limits are returned; true: all, with their limit status.
  bool keep_out_of_limits = false;
  /// Tolerance of the limit test (rad).
  double limit_tolerance = 1e-9;
  /// Tolerance of reachability (m): a wrist centre up to this far outside the workspace is
  /// treated as on its boundary.
  double reach_tolerance = 1e-9;
  /// |sin θ5| below this is a wrist singularity.
  double wrist_singular_tolerance = 1e-10;
  /// θ4 chosen at a wrist singularity (rad); pass the previous θ4 to stay put.
  double singular_q4 = 0.0;
};

/// Up to 8 solutions in a fixed order: index = 4·shoulder + 2·elbow + wrist (enumerator values),
/// those dropped for limits left out (order kept). Carries the limits for the nearest selection.
struct Puma560IkSolutions {
  std::array<Puma560Solution, 8> solutions;
  int count = 0;
  Puma560Vector lower = Puma560Vector::Zero();
  Puma560Vector upper = Puma560Vector::Zero();

  bool empty() const { return count == 0; }
  const Puma560Solution* begin() const { return solutions.data(); }
  const Puma560Solution* end() const { return solutions.data() + count; }
  const Puma560Solution& operator[](int i) const { return solutions[static_cast<std::size_t>(i)]; }
};

/// Closed-form inverse kinematics of the flange pose X_BF (wrist centre → θ1 (shoulder), θ2, θ3
/// (elbow) by the law of cosines → θ4, θ5, θ6 from R_36 = Rz(θ4) Ry(−θ5) Rz(θ6)). An unreachable
/// pose gives no solutions (count 0), never NaN. No allocation.
/// PBD_DEMAND: X_BF finite; params with a2 > 0 and (a3, d4) ≠ 0.
Puma560IkSolutions CalcPuma560Ik(const Puma560Params& params, const Eigen::Isometry3d& X_BF,
                                 const Puma560IkOptions& options = {});

/// The within-limits solution nearest q_previous by the weighted distance Σ w_j (q_j − q_prev,j)²,
/// each angle taken as the representative θ_j + 2πk within its limits nearest q_prev,j (so a
/// wrist angle near ±π does not jump by 2π), and at a wrist singularity θ4 set to q_prev,4 (clamped
/// to its limits) with θ6 keeping θ4 ± θ6. The returned q is that adjusted configuration. Ties
/// go to the lower index. nullopt when no solution is within limits.
/// PBD_DEMAND: q_previous finite, weights finite and ≥ 0.
std::optional<Puma560Solution> SelectNearestPuma560Solution(const Puma560IkSolutions& solutions,
                                                            const Puma560Vector& q_previous,
                                                            const Puma560Vector& weights = Puma560Vector::Ones());

/// The same arm as a RobotModel "puma560": links "base", "link1" … "link6" (link i's frame is
/// DH frame i−1 rotated by θ_i about z: the DH offsets Tz(d)Tx(a)Rx(α) of row i−1 form joint i's
/// X_PJ), revolute joints "joint1" … "joint6" about z, primitive cylinder/box geometry, and the
/// arm declaration: flange on link6 at X_LF = Tz(d6). Its FK equals CalcPuma560Fk.
/// Throws InputError (from RobotModel::Make) for non-finite or inconsistent parameters.
RobotModel MakePuma560RobotModel(const Puma560Params& params = {});

}  // namespace pbd
