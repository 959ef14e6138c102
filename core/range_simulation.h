#pragma once
// Simulated range images (Kang §3.1–3.2): the scene's depth rendered by ray casting from a stated
// camera, with a noise and dropout model of the Version 1 light-stripe rangefinder or the Version 2
// active multibaseline stereo rig. Occlusion is exact (first hit); a pixel whose surface point is
// hidden from the sensor's second viewpoint (the stripe projector, or the farthest stereo camera)
// is a shadow and left invalid, as is a surface seen too obliquely. Seeded (core/seeded_random.h):
// the same inputs give the same image on every build. docs/task-analysis.md "Range simulation".
#include <cstdint>
#include <vector>
#include <Eigen/Geometry>
#include "core/range_image.h"
#include "core/ray_casting.h"

namespace pbd {

/// Depth noise and dropout. The depth of a valid pixel gets Gaussian noise of 1σ
/// noise_constant + noise_quadratic · z² (triangulation error grows with the square of range).
struct RangeSensorModel {
  double noise_constant = 0.0002;   // m
  double noise_quadratic = 0.0003;  // 1/m (σ in m = this × z² with z in m)
  double dropout_probability = 0.01;  // each otherwise valid pixel is lost with this probability
  double max_incidence = 1.3962634015954636;  // rad (80°): more oblique surfaces give no return
  double min_range = 0.1, max_range = 6.0;    // m, depth limits of a return
  /// The second viewpoint in C (m): light-stripe projector or the stereo baseline's far camera. A
  /// point it cannot see is a shadow (invalid). Zero vector: no shadow test.
  Eigen::Vector3d p_C_secondary = Eigen::Vector3d::Zero();
  std::uint32_t seed = 1;
};

/// Version 1 (Kang §3.1): light-stripe rangefinder, 256×240 images; projector 25 cm to the camera's
/// side; 0.2 mm + 0.3 mm/m² noise, 1 % dropout. Choices documented in docs/task-analysis.md.
RangeSensorModel MakeLightStripeModel(std::uint32_t seed = 1);
/// Version 2 (Kang §3.2): active multibaseline stereo (< 1 mm average error at 1.5–3.5 m); far camera
/// 30 cm along the baseline; 0.3 mm + 0.08 mm/m² noise, 2 % dropout.
RangeSensorModel MakeMultibaselineStereoModel(std::uint32_t seed = 1);
/// No noise, no dropout, no shadows (for tests).
RangeSensorModel MakeIdealRangeModel();

/// Camera of a simulated image.
struct RangeCamera {
  int width = 640, height = 480;
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// Renders the range image of the enabled objects of `scene`. `labels`, when given, receives the
/// object index seen at each pixel (-1 none or invalid). Throws InputError for a camera whose size
/// is outside 1..16384, intrinsics that are not finite with fx, fy > 0, a pose that is not rigid, or
/// a model with a negative or non-finite noise, dropout outside [0, 1], or min_range ≥ max_range.
RangeImage SimulateRangeImage(const RayCastScene& scene, const RangeCamera& camera, const RangeSensorModel& model,
                              std::vector<int>* labels = nullptr);

}  // namespace pbd
