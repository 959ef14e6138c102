#include "core/camera_rig.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace pbd {

void ValidateCameraRig(const CameraRig& rig, const std::string& source) {
  if (rig.cameras.empty()) throw InputError(source + ": cameras: expected at least one camera, got none");
  std::set<std::string> names;
  for (const RigCamera& c : rig.cameras) {
    const std::string where = source + ": camera '" + c.name + "'";
    if (c.name.empty()) throw InputError(source + ": cameras: expected every camera to have a name");
    if (!names.insert(c.name).second) throw InputError(where + ": expected unique camera names");
    if (c.width < 1 || c.width > 16384 || c.height < 1 || c.height > 16384) {
      throw InputError(where + ": size: expected 1..16384 pixels, got " + std::to_string(c.width) + "×" +
                       std::to_string(c.height));
    }
    const CameraIntrinsics& K = c.intrinsics;
    if (!std::isfinite(K.fx) || !std::isfinite(K.fy) || !std::isfinite(K.cx) || !std::isfinite(K.cy) || !(K.fx > 0) ||
        !(K.fy > 0)) {
      throw InputError(where + ": intrinsics: expected finite values with fx, fy > 0");
    }
    const Eigen::Matrix3d& R = c.X_WC.linear();
    if (!c.X_WC.matrix().allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        R.determinant() < 0) {
      throw InputError(where + ": pose: expected a finite rigid transform");
    }
  }
}

Eigen::Vector3d ProjectToCamera(const RigCamera& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = camera.X_WC.inverse() * p_W;
  const CameraIntrinsics& K = camera.intrinsics;
  return {K.fx * p_C.x() / p_C.z() + K.cx, K.fy * p_C.y() / p_C.z() + K.cy, p_C.z()};
}

CameraRig MakeVergedRig(const Eigen::Vector3d& p_W_bar_origin, const Eigen::Vector3d& bar_direction_W,
                        const std::vector<double>& positions, const Eigen::Vector3d& p_W_fixation,
                        const CameraIntrinsics& intrinsics, int width, int height) {
  if (positions.size() < 2) throw InputError("verged rig: expected at least 2 camera positions");
  if (!(bar_direction_W.norm() > 0)) throw InputError("verged rig: expected a bar direction");
  const Eigen::Vector3d along = bar_direction_W.normalized();
  CameraRig rig;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    RigCamera c;
    c.name = "camera" + std::to_string(i + 1);
    c.width = width;
    c.height = height;
    c.intrinsics = intrinsics;
    const Eigen::Vector3d eye = p_W_bar_origin + positions[i] * along;
    if ((p_W_fixation - eye).norm() < 1e-6) throw InputError("verged rig: the fixation point lies on the bar");
    c.X_WC = MakeLookAtPose(eye, p_W_fixation);
    rig.cameras.push_back(c);
  }
  ValidateCameraRig(rig, "verged rig");
  return rig;
}

double CalcMaxVergence(const CameraRig& rig) {
  double worst = 0;
  for (std::size_t i = 0; i < rig.cameras.size(); ++i) {
    for (std::size_t j = i + 1; j < rig.cameras.size(); ++j) {
      const double c = rig.cameras[i].X_WC.linear().col(2).dot(rig.cameras[j].X_WC.linear().col(2));
      worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)));
    }
  }
  return worst;
}

}  // namespace pbd
