#pragma once
// Calibrating the multi-camera rig (Kang Appendix C.2): "A planar dot pattern arranged in a 7x7
// equally spaced grid is used in calibrating the cameras; the images of this pattern is taken at
// various depth positions (five in our case)"; the pinhole model; the dots detected and tracked from
// one camera to the next; "the simultaneous recovery of the camera parameters of all the four
// cameras ... using the non-linear least-squares technique described by Szeliski and Kang [143]".
//
// Here: OpenCV's blob detector and grid finder (cv::findCirclesGrid) find and order the dots (its
// structural grid search plays the part of the thesis's nearest / second-nearest neighbour
// filter); cv::calibrateCamera gives each camera's intrinsics and board poses as a start; then one
// Levenberg–Marquardt over every camera and view at once (Eigen's, numerical Jacobian) refines all
// intrinsics (fx, fy, cx, cy; no distortion: the pinhole model of §C.2), every camera's pose
// relative to the reference and every board pose, minimising the reprojection error of every dot
// seen. The reference camera (the first, "the leftmost", §C.2) is the rig's origin.
// docs/stereo.md "Calibration".

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera_rig.h"
#include "core/gray_image.h"

namespace pbd {

/// The planar target: rows × cols dark dots `spacing` apart on a light board with `margin` around
/// them. Board frame B: origin at the first dot, x along a row (to the right as the cameras see
/// it), y down the columns, z into the board (away from the cameras); metres.
struct DotGrid {
  int rows = 7;
  int cols = 7;
  double spacing = 0.1;      ///< m between dot centres
  double dot_radius = 0.025; ///< m
  double margin = 0.1;       ///< m of board beyond the outer dots' centres
};

/// The dot centres in B, row-major (row 0 first).
std::vector<Eigen::Vector3d> DotGridPoints(const DotGrid& grid);

struct CalibrationImageParams {
  double board = 0.9;       ///< the board's intensity
  double dot = 0.1;         ///< the dots'
  double background = 0.2;  ///< beyond the board
  double noise_sigma = 0.005;
  int supersampling = 3;    ///< rays per pixel side (anti-aliased dot edges)
  std::uint32_t seed = 1;
};

/// Test images of the target at pose X_WB, one per camera of the rig (item 4 of issue 9: known
/// truth without hardware). Throws InputError for a bad rig or grid.
std::vector<GrayImage> RenderCalibrationImages(const CameraRig& rig, const DotGrid& grid, const Eigen::Isometry3d& X_WB,
                                               const CalibrationImageParams& params = {});

/// The dots' image centres (px) in the order of DotGridPoints, or nullopt when the grid is not
/// found (too few dots, clutter, the board cut off). The order is made the board's: the first dot
/// the one nearest the image's top-left, its row running to the right.
std::optional<std::vector<Eigen::Vector2d>> DetectDotGrid(const GrayImage& image, const DotGrid& grid);

struct RigCalibration {
  /// The recovered rig: the reference camera at the origin of W (X_WC = identity), the others
  /// relative to it; names and image sizes from the input.
  CameraRig rig;
  double rms_error = 0;     ///< px, over every dot of every view and camera
  double max_error = 0;     ///< px
  std::vector<double> camera_rms_error;  ///< px, per camera
  int views = 0;
  int iterations = 0;       ///< of the joint refinement
};

/// Calibrates from views[v][c], the image of camera c at target position v; `names` and each
/// image's size give the rig's cameras. Every camera must find the grid in at least 3 views and
/// share at least 1 with the reference. Throws InputError naming the problem: fewer than 3 views,
/// a view without an image per camera, images of one camera of different sizes, a camera whose grid
/// is found in fewer than 3 views ("camera 'camera3': the dot grid found in 2 of 5 views, need ≥ 3").
RigCalibration CalibrateRig(const std::vector<std::vector<GrayImage>>& views, const std::vector<std::string>& names,
                            const DotGrid& grid);

}  // namespace pbd
