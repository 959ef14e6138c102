#pragma once
// The perspective camera both renderers share (docs/rendering.md "Camera"). World frame W: z up,
// metres. Image pixels: x to the right, y down, pixel (i, j) covers [i, i+1) × [j, j+1), so its
// centre is (i + 0.5, j + 0.5). Square pixels; the vertical field of view is given.

#include <string_view>

#include <Eigen/Geometry>

namespace pbd::render {

struct Camera {
  Eigen::Vector3d p_WE = Eigen::Vector3d(0, -1, 0.5);  // eye position (m)
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();      // looked-at target (m)
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();     // image "up" hint (need not be unit)
  double vertical_fov = 0.6981317007977318;            // rad (40°), in (0, π)
  double near = 0.01;                                  // m, 0 < near < far
  double far = 100.0;                                  // m
};

/// Preset viewing directions (docs/rendering.md): kFront looks along +y (x to the right),
/// kSide along −x (y to the right), kTop down −z (x right, y up in the image), kIso a
/// three-quarter view from (+x, −y, +z) looking at the target.
enum class CameraPreset { kFront, kSide, kTop, kIso };

/// "front", "side", "top", "iso".
std::string_view CameraPresetName(CameraPreset preset);
/// Inverse of CameraPresetName; throws InputError "camera preset '<name>': expected front, side,
/// top or iso".
CameraPreset ParseCameraPreset(std::string_view name);

/// A camera looking from `preset`'s direction at the centre of `bounds`, far enough that the
/// bounds' enclosing sphere, enlarged by `margin` (≥ 1), fits the narrower of the two fields of
/// view for an image of `aspect` = width / height. An empty box frames the default work volume
/// [−0.25, 0.25]² × [0, 0.25] m. Throws InputError for a non-finite box, aspect ≤ 0 or margin < 1.
Camera MakeFramingCamera(const Eigen::AlignedBox3d& bounds, CameraPreset preset, double aspect,
                         double margin = 1.1);

/// The unit direction from the target towards the eye of `preset` (iso: (1, −1.2, 0.9) normalised).
Eigen::Vector3d CalcPresetDirection(CameraPreset preset);

/// As MakeFramingCamera, looking from `direction_W` (target → eye, any length > 0) with z up — y up
/// when the direction is within 0.1° of ±z. Throws InputError also for a zero or non-finite direction.
Camera MakeFramingCameraFrom(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& direction_W, double aspect,
                             double margin = 1.1);

/// Checks a camera: every field finite, eye ≠ target, up not parallel to the view direction,
/// field of view in (0, π), 0 < near < far. Throws InputError "camera: <field>: expected <...>,
/// got <...>".
void ValidateCamera(const Camera& camera);

/// The camera's orthonormal frame in W: columns right, up, backward (OpenGL eye space:
/// the camera looks along −z). Precondition: a valid camera.
Eigen::Matrix3d CalcCameraRotation(const Camera& camera);

/// World → OpenGL clip space (projection · view) for an image of `aspect` = width / height.
Eigen::Matrix4d CalcViewProjection(const Camera& camera, double aspect);

/// Where the world point `p_W` lands in a width × height image (pixel coordinates as above;
/// the centre of pixel (i, j) is (i + 0.5, j + 0.5)). Returns false when the point is behind
/// the eye.
bool ProjectToPixel(const Camera& camera, int width, int height, const Eigen::Vector3d& p_W,
                    Eigen::Vector2d* pixel);

}  // namespace pbd::render
