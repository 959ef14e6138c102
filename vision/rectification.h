#pragma once
// Rectification of a camera pair (Kang Appendix C.4: "transforms the original pair of image planes
// to another pair such that the resulting epipolar lines are parallel and equal along the new scan
// lines"), through OpenCV's cv::stereoRectify (Bouguet's method) for the pinhole cameras of a rig.
// The depth recovery (vision/stereo_depth.h) does not need it — it warps by the exact plane
// homographies instead (docs/stereo.md) — but a rectified pair is what a person checks a rig's
// calibration by (a point on the same row in both images), and what a scanline matcher wants.

#include <Eigen/Core>

#include "core/camera_rig.h"
#include "core/gray_image.h"

namespace pbd {

struct RectifiedPair {
  GrayImage first, second;               ///< the two images resampled onto the rectified planes
  CameraIntrinsics intrinsics;           ///< of both rectified cameras (the same)
  /// Original pixel → rectified pixel (homogeneous) of each camera.
  Eigen::Matrix3d H_first = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d H_second = Eigen::Matrix3d::Identity();
  double baseline = 0;                   ///< m, the distance between the optical centres
};

/// Rectifies `first_image` of camera `first` and `second_image` of `second` (same image size).
/// Throws InputError for images that do not match their cameras, cameras of different sizes, or
/// coincident optical centres.
RectifiedPair RectifyPair(const RigCamera& first, const GrayImage& first_image, const RigCamera& second,
                          const GrayImage& second_image);

}  // namespace pbd
