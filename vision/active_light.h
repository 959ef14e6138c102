#pragma once
// Test images of the active multibaseline stereo rig (Kang §3.2: "a sinusoidally-varying intensity
// pattern is projected onto the scene to increase the local discriminability at each image
// point"), made here so that stereo depth is tested against known truth without hardware: the
// scene's meshes ray cast (core/ray_casting.h) from every camera of the rig, each surface point lit
// by a projector through a sinusoidal slide plus ambient light, shadowed where the projector cannot
// see it, then each camera's own gain and offset (the "slightly different output characteristics"
// of §C.3) and Gaussian noise. Seeded: the same inputs give the same images on every build.
// docs/stereo.md "Test images".

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera_rig.h"
#include "core/ray_casting.h"
#include "core/gray_image.h"

namespace pbd {

/// The projector: a pinhole at X_WP (frame P, OpenCV convention) whose slide is the sum of two
/// sinusoids in its pixel coordinates (s, t): 0.5 + 0.25 sin(2π s / period1) + 0.25 sin(2π (s cos θ +
/// t sin θ) / period2) — two non-commensurate gratings, so a window of the pattern does not repeat
/// along the baselines.
struct ActiveProjector {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  CameraIntrinsics intrinsics{1000, 1000, 511.5, 383.5};
  int width = 1024, height = 768;
  double period1 = 9.0;       ///< px of the slide
  double period2 = 14.3;      ///< px of the slide
  double angle2 = 1.0471975511965976;  ///< θ (rad): 60°
};

struct ActiveImageParams {
  double albedo = 0.8;
  double ambient = 0.15;            ///< light everywhere (shadows get only this)
  double projector_power = 0.85;    ///< the projected light's weight
  double noise_sigma = 0.005;       ///< per pixel, after gain and offset
  double gain_spread = 0.1;         ///< each camera's gain uniform in 1 ± this
  double offset_spread = 0.05;      ///< each camera's offset uniform in ± this
  int supersampling = 2;            ///< rays per pixel side (2: 4 rays per pixel)
  std::uint32_t seed = 1;
};

/// One image per camera of `rig`, in its order. Background (no surface) is black plus noise.
/// Throws InputError for a bad rig (ValidateCameraRig), supersampling outside 1..4, or a negative
/// or non-finite noise, spread, ambient or power.
std::vector<GrayImage> RenderActiveStereoImages(const RayCastScene& scene, const CameraRig& rig,
                                                const ActiveProjector& projector, const ActiveImageParams& params = {});

}  // namespace pbd
