#pragma once
// A rig of calibrated pinhole cameras (Kang §3.2, Appendix C): the Version 2 system's four verged
// cameras on a supporting bar, the leftmost the reference ("the origin of the verged camera
// configuration coincides with that of the leftmost camera", §C.2). Frames: W world, C each
// camera (OpenCV convention as core/range_image.h: +z along the optical axis, +x right, +y down).
// Pure geometry; the image work is in vision/.

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/range_image.h"

namespace pbd {

struct RigCamera {
  std::string name;
  int width = 640;
  int height = 480;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// cameras[0] is the reference camera: depth is recovered in its frame.
struct CameraRig {
  std::vector<RigCamera> cameras;
};

/// Checks the rig: ≥ 1 camera, names unique and non-empty, sizes 1..16384, intrinsics finite with
/// fx, fy > 0, poses finite and rigid. Throws InputError "<source>: camera '<name>': ...".
void ValidateCameraRig(const CameraRig& rig, const std::string& source);

/// Where W point p projects in the camera: (u, v) pixels and the depth z (m, in C); z ≤ 0 is behind.
Eigen::Vector3d ProjectToCamera(const RigCamera& camera, const Eigen::Vector3d& p_W);

/// The verged rig of the Version 2 system (§3.2, §C.1): cameras on a horizontal bar through
/// `p_W_bar_origin` along `bar_direction_W` (horizontal), at the offsets `positions` (m; the first
/// camera, the reference, at the first offset), each looking at `p_W_fixation` (the centre of the
/// volume of interest, where the thesis placed its alignment globe), with the same intrinsics and
/// image size. Names "camera1", "camera2", ... Throws InputError for fewer than 2 positions, a
/// fixation on the bar, or a vertical view.
CameraRig MakeVergedRig(const Eigen::Vector3d& p_W_bar_origin, const Eigen::Vector3d& bar_direction_W,
                        const std::vector<double>& positions, const Eigen::Vector3d& p_W_fixation,
                        const CameraIntrinsics& intrinsics, int width, int height);

/// The largest vergence angle (rad) between the optical axes of any two cameras of the rig (the
/// thesis keeps it under 25° between the cameras at the extremes, §C.4).
double CalcMaxVergence(const CameraRig& rig);

}  // namespace pbd
