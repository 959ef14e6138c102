#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/units.h"

namespace pbd::render {
namespace {

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string FormatVector(const Eigen::Vector3d& v) {
  return "(" + FormatNumber(v.x()) + ", " + FormatNumber(v.y()) + ", " + FormatNumber(v.z()) + ")";
}

}  // namespace

Eigen::Vector3d CalcPresetDirection(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kFront: return Eigen::Vector3d(0, -1, 0);
    case CameraPreset::kSide: return Eigen::Vector3d(1, 0, 0);
    case CameraPreset::kTop: return Eigen::Vector3d(0, 0, 1);
    case CameraPreset::kIso: return Eigen::Vector3d(1.0, -1.2, 0.9).normalized();
  }
  return Eigen::Vector3d(0, -1, 0);
}

std::string_view CameraPresetName(CameraPreset preset) {
  switch (preset) {
    case CameraPreset::kFront: return "front";
    case CameraPreset::kSide: return "side";
    case CameraPreset::kTop: return "top";
    case CameraPreset::kIso: return "iso";
  }
  return "front";
}

CameraPreset ParseCameraPreset(std::string_view name) {
  for (CameraPreset p : {CameraPreset::kFront, CameraPreset::kSide, CameraPreset::kTop, CameraPreset::kIso}) {
    if (CameraPresetName(p) == name) return p;
  }
  throw InputError("camera preset '" + std::string(name) + "': expected front, side, top or iso");
}

Camera MakeFramingCamera(const Eigen::AlignedBox3d& bounds, CameraPreset preset, double aspect, double margin) {
  return MakeFramingCameraFrom(bounds, CalcPresetDirection(preset), aspect, margin);
}

Camera MakeFramingCameraFrom(const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& direction_W, double aspect,
                             double margin) {
  if (!(AllFinite(direction_W) && direction_W.norm() > 0)) {
    throw InputError("camera framing: direction: expected a finite non-zero vector, got " + FormatVector(direction_W));
  }
  const Eigen::Vector3d direction = direction_W.normalized();
  if (!(std::isfinite(aspect) && aspect > 0)) throw InputError("camera framing: aspect: expected > 0, got " + FormatNumber(aspect));
  if (!(std::isfinite(margin) && margin >= 1)) throw InputError("camera framing: margin: expected >= 1, got " + FormatNumber(margin));
  Eigen::AlignedBox3d box = bounds;
  if (box.isEmpty()) box = Eigen::AlignedBox3d(Eigen::Vector3d(-0.25, -0.25, 0), Eigen::Vector3d(0.25, 0.25, 0.25));
  if (!box.min().allFinite() || !box.max().allFinite()) {
    throw InputError("camera framing: bounds: expected finite, got " + FormatVector(box.min()) + " .. " + FormatVector(box.max()));
  }
  Camera camera;
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(0.5 * box.diagonal().norm(), 1e-3) * margin;
  const double half_v = 0.5 * camera.vertical_fov;
  const double half_h = std::atan(std::tan(half_v) * aspect);
  const double distance = radius / std::sin(std::min(half_v, half_h));
  camera.p_WT = centre;
  camera.p_WE = centre + distance * direction;
  camera.up_W = std::abs(direction.z()) > std::cos(DegToRad(0.1)) ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  camera.near = std::max(distance - 2 * radius, 0.02 * distance);
  camera.far = distance + 20 * radius;
  return camera;
}

void ValidateCamera(const Camera& c) {
  if (!AllFinite(c.p_WE)) throw InputError("camera: eye: expected finite coordinates, got " + FormatVector(c.p_WE));
  if (!AllFinite(c.p_WT)) throw InputError("camera: target: expected finite coordinates, got " + FormatVector(c.p_WT));
  if (!AllFinite(c.up_W)) throw InputError("camera: up: expected finite coordinates, got " + FormatVector(c.up_W));
  const Eigen::Vector3d forward = c.p_WT - c.p_WE;
  if (!(forward.norm() > 1e-9)) throw InputError("camera: target: expected a point other than the eye, got " + FormatVector(c.p_WT));
  if (!(forward.normalized().cross(c.up_W).norm() > 1e-6 * c.up_W.norm()) || !(c.up_W.norm() > 0)) {
    throw InputError("camera: up: expected a direction not parallel to the view direction, got " + FormatVector(c.up_W));
  }
  if (!(std::isfinite(c.vertical_fov) && c.vertical_fov > 0 && c.vertical_fov < kPi)) {
    throw InputError("camera: vertical_fov: expected an angle in (0, pi) rad, got " + FormatNumber(c.vertical_fov));
  }
  if (!(std::isfinite(c.near) && std::isfinite(c.far) && c.near > 0 && c.far > c.near)) {
    throw InputError("camera: near/far: expected 0 < near < far, got " + FormatNumber(c.near) + " / " + FormatNumber(c.far));
  }
}

Eigen::Matrix3d CalcCameraRotation(const Camera& camera) {
  const Eigen::Vector3d back = (camera.p_WE - camera.p_WT).normalized();
  const Eigen::Vector3d right = camera.up_W.cross(back).normalized();
  const Eigen::Vector3d up = back.cross(right);
  Eigen::Matrix3d R;
  R.col(0) = right;
  R.col(1) = up;
  R.col(2) = back;
  return R;
}

Eigen::Matrix4d CalcViewProjection(const Camera& camera, double aspect) {
  const Eigen::Matrix3d R_WC = CalcCameraRotation(camera);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.topLeftCorner<3, 3>() = R_WC.transpose();
  view.topRightCorner<3, 1>() = -R_WC.transpose() * camera.p_WE;
  const double f = 1.0 / std::tan(0.5 * camera.vertical_fov);
  const double n = camera.near, fa = camera.far;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = f / aspect;
  proj(1, 1) = f;
  proj(2, 2) = (fa + n) / (n - fa);
  proj(2, 3) = 2 * fa * n / (n - fa);
  proj(3, 2) = -1;
  return proj * view;
}

bool ProjectToPixel(const Camera& camera, int width, int height, const Eigen::Vector3d& p_W, Eigen::Vector2d* pixel) {
  const Eigen::Matrix3d R_WC = CalcCameraRotation(camera);
  const Eigen::Vector3d p_C = R_WC.transpose() * (p_W - camera.p_WE);
  if (p_C.z() >= 0) return false;
  const double t = std::tan(0.5 * camera.vertical_fov);
  const double aspect = static_cast<double>(width) / height;
  const double ndc_x = p_C.x() / (-p_C.z() * t * aspect);
  const double ndc_y = p_C.y() / (-p_C.z() * t);
  *pixel = Eigen::Vector2d(0.5 * (ndc_x + 1) * width, 0.5 * (1 - ndc_y) * height);
  return true;
}

}  // namespace pbd::render
