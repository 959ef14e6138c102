#pragma once
// Damped least-squares (Levenberg–Marquardt) inverse kinematics for any RobotModel: one or more
// targets — the pose, or only the position, of a frame E fixed in a link — reached from an initial
// q, with the joint limits held by projecting every step (and said so in the result). The general
// solver behind the arm's non-PUMA chains (Kang §7.5 trajectory) and the fingertip placement of
// the precision grasp (§7.8: several fingertips on their contact points at once).
// docs/translator.md "Arm kinematics". Units: m, rad; W the world, the model's base at X_WB.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/robot_model.h"

namespace pbd {

/// One target: frame E fixed in `link` at (p_LE, R_LE) should lie at p_WE_desired and, when
/// R_WE_desired is given, be oriented as R_WE_desired.
struct ChainIkTarget {
  int link = -1;                                       ///< index into RobotModel::links()
  Eigen::Vector3d p_LE = Eigen::Vector3d::Zero();      ///< m
  Eigen::Matrix3d R_LE = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WE_desired = Eigen::Vector3d::Zero();
  std::optional<Eigen::Matrix3d> R_WE_desired;         ///< nullopt: position only
  /// Residual weights: the cost is ½ Σ (w_p² |Δp|² + w_o² |Δθ|²), Δθ the axis-angle of
  /// R_WE_desired · R_WEᵀ. w_p in 1/m, w_o in 1/rad, both > 0.
  double position_weight = 1.0;
  double orientation_weight = 1.0;
};

struct ChainIkParams {
  /// Iterations (trial steps, accepted or not) per start.
  int max_iterations = 200;
  /// Converged when every target is within both tolerances (m, rad).
  double position_tolerance = 1e-9;
  double orientation_tolerance = 1e-9;
  /// Levenberg–Marquardt damping λ of (JᵀJ + λI) Δq = Jᵀe (J and e weighted): starts at
  /// initial_damping, × damping_decrease after an accepted step (not below min_damping), ×
  /// damping_increase after a rejected one; above max_damping the search has stalled.
  double initial_damping = 1e-3;
  double min_damping = 1e-12;
  double max_damping = 1e10;
  double damping_decrease = 0.3;
  double damping_increase = 10.0;
  /// Largest change of any joint in one step (rad or m); longer steps are scaled down.
  double max_step = 0.5;
  /// Stalled when an accepted step lowers the cost by less than this fraction of it.
  double min_relative_decrease = 1e-14;
  /// The entries of q the solver may move (indices into q); empty: all. Others stay as given.
  std::vector<int> free_positions;
  /// When the first start does not converge: this many restarts from random q uniform within the
  /// limits (SeededRandom(restart_seed)); the best result (lowest cost) is returned.
  int num_random_restarts = 0;
  std::uint32_t restart_seed = 1;
};

enum class ChainIkStop {
  kConverged,      ///< every target within tolerance
  kIterationCap,   ///< max_iterations reached
  kStalled,        ///< no step lowers the cost any more (a local minimum, an unreachable target)
};

/// "converged", "iteration_cap", "stalled".
const char* ChainIkStopName(ChainIkStop stop);

struct ChainIkResult {
  Eigen::VectorXd q;                 ///< the best configuration found (within limits)
  bool converged = false;
  ChainIkStop stop = ChainIkStop::kIterationCap;
  int iterations = 0;                ///< over all starts and independent target groups
  int restarts = 0;                  ///< random restarts used
  std::vector<double> position_residuals;     ///< |Δp| per target (m)
  std::vector<double> orientation_residuals;  ///< |Δθ| per target (rad; 0 for position-only)
  double max_position_residual = 0.0;
  double max_orientation_residual = 0.0;
  double cost = 0.0;                 ///< ½ Σ weighted squared residuals
  /// The initial q lay outside the limits and was projected onto them before the first step.
  bool initial_projected = false;
  /// Accepted steps that the limit projection shortened.
  int clamped_steps = 0;
  /// Entries of q (indices) that end at a limit (within 1e-12).
  std::vector<int> positions_at_limit;
};

/// Solves for all targets at once (stacked rows). Targets whose links share no free position (the
/// fingers of a hand) are solved as separate problems, each with its own damping and restarts;
/// their residuals, iterations and restarts add up in the one result. Throws InputError "chain IK target <i>: <field>:
/// expected <...>, got <...>" for a link out of range, non-finite target values, weights ≤ 0, a
/// free position out of range, or an empty target list. PBD_DEMAND: q_initial sized and finite,
/// params sensible (positive iterations, tolerances, damping factors).
ChainIkResult SolveChainIk(const RobotModel& model, const std::vector<ChainIkTarget>& targets,
                           const Eigen::VectorXd& q_initial, const ChainIkParams& params = {},
                           const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

/// One pose target: frame E at X_LE in `link` to X_WE_desired. Throws like SolveChainIk.
ChainIkResult SolveChainIkPose(const RobotModel& model, int link, const Eigen::Isometry3d& X_LE,
                               const Eigen::Isometry3d& X_WE_desired, const Eigen::VectorXd& q_initial,
                               const ChainIkParams& params = {},
                               const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

/// Several point targets at once: point p_LP[i] fixed in links[i] to p_WP_desired[i].
/// Throws like SolveChainIk, and when the three lists differ in length.
ChainIkResult SolveChainIkPoints(const RobotModel& model, const std::vector<int>& links,
                                 const std::vector<Eigen::Vector3d>& p_LP,
                                 const std::vector<Eigen::Vector3d>& p_WP_desired, const Eigen::VectorXd& q_initial,
                                 const ChainIkParams& params = {},
                                 const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

/// A hand's fingertips (RobotFinger::tip_link, p_LT) on given points, the hand base at X_WB:
/// fingers[i] (index into the hand declaration's fingers) to p_WT_desired[i]. Unless
/// params.free_positions is set, only those fingers' positions move. Throws InputError when the
/// model has no hand declaration, a finger index is out of range or repeated, the lists differ in
/// length, or like SolveChainIk.
ChainIkResult SolveFingertipPositions(const RobotModel& hand, const std::vector<int>& fingers,
                                      const std::vector<Eigen::Vector3d>& p_WT_desired,
                                      const Eigen::VectorXd& q_initial, const ChainIkParams& params = {},
                                      const Eigen::Isometry3d& X_WB = Eigen::Isometry3d::Identity());

}  // namespace pbd
