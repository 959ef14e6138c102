#pragma once
// Depth from the active multibaseline stereo rig (Kang §3.2, Appendix C.3–C.4, after Kang et al.
// [74] and Okutomi & Kanade's SSSD in inverse distance): for every pixel of the reference camera,
// the depth whose summed local matching error over all camera pairs (reference, other) is least.
//
// Choices (docs/stereo.md):
// - The exact mapping (Fig. 107), not the thesis's approximation (Fig. 108): depth hypotheses are
//   fronto-parallel planes z = 1/ζ of the reference camera, evenly spaced in inverse depth ζ; each
//   other image is warped onto the reference by the plane's homography H = K_j (R + t nᵀ ζ) K_ref⁻¹
//   (exact for every camera, verged or not). Rectification (§C.4) is the same mapping organised by
//   scanlines; a plane sweep needs none.
// - Band-pass filtering first (§C.3): a difference of Gaussians (σ_fine removes noise, σ_coarse
//   the low frequencies, hence each camera's offset and most of its gain difference).
// - The matching error: squared differences summed over a square window and over the pairs; the
//   minimum refined by a parabola through its neighbours in ζ.
// - Visibility: each pixel is matched by the pairs whose camera sees its whole window over the whole
//   depth range; none: out of view.
// - Outliers (§8.1 "at object borders"): a pixel is invalid where the reference image has too
//   little texture there (background, shadows: a dark pixel next to a lit surface would take its
//   depth through the window), where the best error is not clearly below the best error of a depth
//   far from it (an ambiguous match), or where its depth departs from the median of its
//   neighbourhood.

#include <string>
#include <vector>

#include "core/camera_rig.h"
#include "core/range_image.h"
#include "core/gray_image.h"

namespace pbd {

struct StereoDepthParams {
  double z_min = 1.5;         ///< m, nearest depth hypothesis (in the reference camera)
  double z_max = 3.5;         ///< m, farthest
  int planes = 64;            ///< depth hypotheses, evenly spaced in 1/z
  int window = 9;             ///< px, odd: the matching window's side
  double sigma_fine = 0.8;    ///< px, band-pass: the noise removed
  double sigma_coarse = 4.0;  ///< px, band-pass: the low frequencies removed
  /// Ambiguity: the best error must be below this fraction of the best error at least
  /// `ambiguity_planes` planes away from the minimum.
  double ambiguity_ratio = 0.8;
  int ambiguity_planes = 3;
  /// Border outliers: |z − median of the 5 × 5 neighbourhood| above this fraction of z is invalid.
  double median_tolerance = 0.01;
  /// Texture: a pixel whose reference image has a 5 × 5 standard deviation below this fraction of
  /// the image's 95th percentile of it cannot be matched (background, the projector's shadows) — and a
  /// dark pixel beside a lit surface would otherwise take the surface's depth through the window
  /// ("fattening", the outliers at object borders of §8.1). 0 turns the test off.
  double min_texture = 0.15;
};

/// What a depth recovery did (for the docs and the benchmark).
struct StereoDepthStats {
  int valid = 0;                 ///< pixels with a depth
  int out_of_view = 0;           ///< pixels no pair of cameras sees over the whole depth range
  int untextured = 0;            ///< rejected by the texture test
  int ambiguous = 0;             ///< rejected by the ambiguity test
  int border_outliers = 0;       ///< rejected by the median test
};

/// §C.3: the band-pass (difference-of-Gaussians) image: G(σ_fine) ∗ I − G(σ_coarse) ∗ I. Throws
/// InputError for an empty image or σ_fine ≥ σ_coarse.
GrayImage BandPassFilter(const GrayImage& image, double sigma_fine, double sigma_coarse);

/// §C.4: the range image of the reference camera (rig.cameras[0]) from one image per camera, in
/// the rig's order (the reference's pose and intrinsics carried into the range image). Throws
/// InputError when the rig is invalid or has fewer than 2 cameras, the image count differs from the
/// camera count, an image's size differs from its camera's, an image holds a non-finite pixel, or
/// the parameters are out of range (0 < z_min < z_max, planes 2..1024, window odd 1..31, 0 < σ_fine <
/// σ_coarse, ambiguity ratio in (0, 1], ambiguity planes ≥ 1, median tolerance > 0, min texture in
/// [0, 1)).
RangeImage RecoverStereoDepth(const CameraRig& rig, const std::vector<GrayImage>& images,
                              const StereoDepthParams& params = {}, StereoDepthStats* stats = nullptr);

}  // namespace pbd
