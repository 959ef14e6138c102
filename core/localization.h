#pragma once
// 3-D object localisation in range data, 3DTM-like (Kang Appendix A, §6.3.1 Pass 1, after Wheeler
// & Ikeuchi [153]): the pose minimising the Lorentzian-weighted distances of the range points to
// the model surface, found by iteratively reweighted Gauss–Newton steps over a coarse-to-fine
// schedule of Lorentzian scales σ and step limits; refinements (a) three orthogonal initial poses,
// the one with the least error kept, (b) the coarse-to-fine step sizes, and the two-pass 180°
// ambiguity check of Appendix A.2. The initial position comes from the difference of the before /
// after elevation maps (core/range_image.h CalcElevationChange). docs/task-analysis.md.
#include <functional>
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "core/mesh.h"
#include "core/range_image.h"

namespace pbd {

struct LocalizationParams {
  /// Lorentzian scale per level (m), coarse to fine; ρ(d) = log(1 + d² / (2σ²)).
  std::vector<double> sigmas = {0.008, 0.004, 0.002, 0.001};
  /// Largest translation step per level (m); the rotation step is limited to this / model radius.
  std::vector<double> max_steps = {0.01, 0.005, 0.002, 0.001};
  int iterations_per_level = 6;
  /// A level ends early when a step moves every model point by less than this (m).
  double converged_step = 2e-5;
  /// Range points used (evenly subsampled to at most this many).
  int max_points = 500;
  /// Region of interest: points within the model's bounding radius + this margin (m) of the initial
  /// position; fixed for all starts so that their errors compare.
  double roi_margin = 0.02;
  /// Points at or below this world height (m) are the support surface and ignored (the table, z = 0).
  double min_height = 0.003;
  /// Kang §6.3.1 refinement (a): also start from the initial rotation turned 90° about the model's
  /// x and y axes (about its bounding-box centre).
  bool orthogonal_starts = true;
  /// Kang Appendix A.2: refine again from the best pose turned 180° about `flip_axis_O` and keep
  /// the lower error.
  bool check_flip = true;
  Eigen::Vector3d flip_axis_O = Eigen::Vector3d::UnitX();
  /// A later start (or the flip pass) replaces the best so far only when its score is lower by more
  /// than this fraction, so a symmetric model keeps the pose nearest the initial one.
  double tie_margin = 0.05;
  /// Optional hook applied to the pose after every step (e.g. the collision repulsion of §6.5.2).
  std::function<Eigen::Isometry3d(const Eigen::Isometry3d&)> pose_constraint;
};

struct LocalizationResult {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double score = 0;          // mean Lorentzian ρ at the finest σ over the ROI points (lower is better)
  double rms = 0;            // m, RMS distance of the inliers (distance < 3σ_finest)
  double inlier_fraction = 0;
  int points = 0;            // ROI points used
  int start = 0;             // 0 initial, 1 turned about x, 2 turned about y
  bool flipped = false;      // the 180° pass won
  int iterations = 0;        // total over all starts
  std::vector<double> start_scores;  // score of each start (and the flip pass last, when run)
};

/// Localises `mesh` (frame O) in the world points `points_W` from the initial pose X_WO_init (the
/// first start; the region of interest is centred on the model's bounding-box centre there). Throws InputError for bad params (sizes of sigmas and max_steps differ or
/// are empty, non-positive values), a bad mesh (ValidateMesh), a non-rigid initial pose, or fewer
/// than 10 points in the region of interest ("localization: 3 range points near the initial
/// position; expected at least 10").
LocalizationResult LocalizeObject(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& points_W,
                                  const Eigen::Isometry3d& X_WO_init, const LocalizationParams& params = {});

/// The same on a range image; pixels whose `mask` entry is non-zero are left out (stationary
/// objects masked out, §6.5.2). Throws InputError from ValidateRangeImage, "… all pixels invalid",
/// or a mask of the wrong size.
LocalizationResult LocalizeObjectInRangeImage(const TriangleMesh& mesh, const RangeImage& image,
                                              const Eigen::Isometry3d& X_WO_init, const LocalizationParams& params = {},
                                              const std::vector<char>* mask = nullptr);

/// The initial pose for localisation from an elevation change position (Kang §6.3.1): rotation
/// R_WO_guess, bounding-box centre of `mesh` at (p_W.x, p_W.y, support_z + half the model height).
Eigen::Isometry3d MakeInitialPose(const TriangleMesh& mesh, const Eigen::Vector3d& p_W,
                                  const Eigen::Matrix3d& R_WO_guess = Eigen::Matrix3d::Identity(),
                                  double support_z = 0);

}  // namespace pbd
