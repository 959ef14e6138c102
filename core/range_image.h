#pragma once
// A range image (Kang §3.1 light-stripe rangefinder, §3.2 multibaseline stereo): per-pixel depth
// from a pinhole camera C at pose X_WC. Camera frame C (OpenCV convention): +z along the optical
// axis, +x to the right of the image, +y down; pixel (u, v) has its centre at column u, row v.
// Depth is the z coordinate of the surface point in C (m), not the ray length; invalid pixels
// (no return, dropout, shadow) hold NaN. docs/formats-range.md.
#include <cmath>
#include <string>
#include <vector>
#include <Eigen/Geometry>

namespace pbd {

/// Pinhole intrinsics in pixels: u = fx x / z + cx, v = fy y / z + cy.
struct CameraIntrinsics {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
};

struct RangeImage {
  int width = 0;
  int height = 0;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  std::vector<float> depth;  // m, row-major (v * width + u), NaN where invalid
  float at(int u, int v) const { return depth[static_cast<size_t>(v) * static_cast<size_t>(width) + static_cast<size_t>(u)]; }
  int size() const { return width * height; }
};

/// A camera looking from p_W_eye at p_W_target with world +z as "up" (image −y); throws InputError
/// when the two points coincide or the view direction is vertical within 1e-9.
Eigen::Isometry3d MakeLookAtPose(const Eigen::Vector3d& p_W_eye, const Eigen::Vector3d& p_W_target);

/// Checks the image: width, height in 1..16384, depth.size() == width·height, intrinsics finite
/// with fx, fy > 0, X_WC a finite rigid transform, every valid depth finite and > 0. Throws
/// InputError "<source>: <field>: expected <...>, got <...>".
void ValidateRangeImage(const RangeImage& image, const std::string& source);

/// Number of valid (non-NaN) pixels.
int CountValidPixels(const RangeImage& image);

/// The point of pixel (u, v) at depth z in C (m).
Eigen::Vector3d BackProject(const CameraIntrinsics& K, double u, double v, double z);

/// Back-projects every `stride`-th valid pixel in both directions (stride ≥ 1) to world points p_W.
/// Throws InputError when stride < 1.
std::vector<Eigen::Vector3d> CalcWorldPoints(const RangeImage& image, int stride = 1);

/// Elevation map (Kang §6.3.1): the highest world z of the range points in each cell of a grid in
/// the world xy plane; NaN where a cell received no point.
struct ElevationMap {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // world (x, y) of the corner of cell (0, 0), m
  double cell = 0.005;                               // m
  int nx = 0, ny = 0;
  std::vector<double> z;                             // m, index iy * nx + ix
};

/// Elevation map over [x_min, x_max] × [y_min, y_max] (m) with square cells. Throws InputError for
/// a non-positive cell, an empty or non-finite extent, or more than 16M cells.
ElevationMap CalcElevationMap(const RangeImage& image, const Eigen::Vector2d& xy_min, const Eigen::Vector2d& xy_max,
                              double cell);

/// Where the scene changed between two elevation maps of the same grid (Kang §6.3.1, Pass 1 item 1:
/// "subtracting the 3-D elevation map of the scene after the task from that before").
struct ElevationChange {
  int removed_cells = 0;   // cells where before − after > threshold (an object left)
  int added_cells = 0;     // cells where after − before > threshold (an object arrived)
  /// Centroid (x, y) of the removed / added cells and the mean height there (before / after), m.
  Eigen::Vector3d p_W_removed = Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Vector3d p_W_added = Eigen::Vector3d::Constant(std::nan(""));
};
/// Cells empty in one map and not the other count as changed only when the other's height exceeds
/// `floor_z` + threshold (an object appears where the table was unseen). Throws InputError when the
/// grids differ or the threshold is not positive.
ElevationChange CalcElevationChange(const ElevationMap& before, const ElevationMap& after, double threshold,
                                    double floor_z = 0);

}  // namespace pbd
