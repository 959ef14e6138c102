#include "core/range_image.h"

#include <cmath>

#include "core/demonstration.h"
#include "core/error.h"

namespace pbd {

Eigen::Isometry3d MakeLookAtPose(const Eigen::Vector3d& p_W_eye, const Eigen::Vector3d& p_W_target) {
  const Eigen::Vector3d d = p_W_target - p_W_eye;
  if (!(d.norm() > 0) || !d.allFinite()) throw InputError("camera: look-at: expected eye and target to differ");
  const Eigen::Vector3d z = d.normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) throw InputError("camera: look-at: expected a view direction that is not vertical");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down, i.e. roughly world −z
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p_W_eye;
  return X;
}

void ValidateRangeImage(const RangeImage& image, const std::string& source) {
  if (image.width < 1 || image.width > 16384) {
    throw InputError(source + ": width: expected 1..16384, got " + std::to_string(image.width));
  }
  if (image.height < 1 || image.height > 16384) {
    throw InputError(source + ": height: expected 1..16384, got " + std::to_string(image.height));
  }
  const size_t n = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  if (image.depth.size() != n) {
    throw InputError(source + ": depth: expected " + std::to_string(n) + " pixels (" + std::to_string(image.width) +
                     "x" + std::to_string(image.height) + "), got " + std::to_string(image.depth.size()));
  }
  const CameraIntrinsics& K = image.intrinsics;
  if (!(K.fx > 0) || !(K.fy > 0) || !std::isfinite(K.fx) || !std::isfinite(K.fy) || !std::isfinite(K.cx) ||
      !std::isfinite(K.cy)) {
    throw InputError(source + ": intrinsics: expected finite fx, fy > 0 and finite cx, cy, got fx " +
                     FormatNumber(K.fx) + ", fy " + FormatNumber(K.fy) + ", cx " + FormatNumber(K.cx) + ", cy " +
                     FormatNumber(K.cy));
  }
  if (!IsFiniteRigid(image.X_WC)) throw InputError(source + ": camera pose: expected a finite rigid transform");
  for (size_t i = 0; i < n; ++i) {
    const float z = image.depth[i];
    if (std::isnan(z)) continue;
    if (!(z > 0) || !std::isfinite(z)) {
      throw InputError(source + ": depth at pixel (" + std::to_string(i % static_cast<size_t>(image.width)) + ", " +
                       std::to_string(i / static_cast<size_t>(image.width)) +
                       "): expected a finite positive depth or NaN, got " + FormatNumber(z));
    }
  }
}

int CountValidPixels(const RangeImage& image) {
  int n = 0;
  for (float z : image.depth) n += std::isnan(z) ? 0 : 1;
  return n;
}

Eigen::Vector3d BackProject(const CameraIntrinsics& K, double u, double v, double z) {
  return Eigen::Vector3d((u - K.cx) / K.fx * z, (v - K.cy) / K.fy * z, z);
}

std::vector<Eigen::Vector3d> CalcWorldPoints(const RangeImage& image, int stride) {
  if (stride < 1) throw InputError("range image: stride: expected ≥ 1, got " + std::to_string(stride));
  std::vector<Eigen::Vector3d> out;
  if (image.depth.size() != static_cast<size_t>(image.size())) return out;
  out.reserve(image.depth.size() / static_cast<size_t>(stride * stride));
  for (int v = 0; v < image.height; v += stride) {
    for (int u = 0; u < image.width; u += stride) {
      const float z = image.at(u, v);
      if (std::isnan(z)) continue;
      out.push_back(image.X_WC * BackProject(image.intrinsics, u, v, z));
    }
  }
  return out;
}

ElevationMap CalcElevationMap(const RangeImage& image, const Eigen::Vector2d& xy_min, const Eigen::Vector2d& xy_max,
                              double cell) {
  if (!(cell > 0) || !std::isfinite(cell)) throw InputError("elevation map: cell: expected a positive size, got " + FormatNumber(cell));
  const Eigen::Vector2d ext = xy_max - xy_min;
  if (!ext.allFinite() || !(ext.x() > 0) || !(ext.y() > 0)) {
    throw InputError("elevation map: extent: expected finite x_max > x_min and y_max > y_min");
  }
  ElevationMap m;
  m.origin = xy_min;
  m.cell = cell;
  const double nx = std::ceil(ext.x() / cell), ny = std::ceil(ext.y() / cell);
  if (nx * ny > 16e6) throw InputError("elevation map: expected at most 16M cells, got " + FormatNumber(nx * ny));
  m.nx = static_cast<int>(nx);
  m.ny = static_cast<int>(ny);
  m.z.assign(static_cast<size_t>(m.nx) * static_cast<size_t>(m.ny), std::nan(""));
  for (const Eigen::Vector3d& p : CalcWorldPoints(image)) {
    const double fx = (p.x() - xy_min.x()) / cell, fy = (p.y() - xy_min.y()) / cell;
    if (!(fx >= 0 && fy >= 0 && fx < m.nx && fy < m.ny)) continue;
    double& z = m.z[static_cast<size_t>(fy) * static_cast<size_t>(m.nx) + static_cast<size_t>(fx)];
    if (std::isnan(z) || p.z() > z) z = p.z();
  }
  return m;
}

ElevationChange CalcElevationChange(const ElevationMap& before, const ElevationMap& after, double threshold,
                                    double floor_z) {
  if (before.nx != after.nx || before.ny != after.ny || before.cell != after.cell || before.origin != after.origin) {
    throw InputError("elevation change: expected the before and after maps on the same grid");
  }
  if (!(threshold > 0)) throw InputError("elevation change: threshold: expected > 0, got " + FormatNumber(threshold));
  ElevationChange c;
  Eigen::Vector3d sum_r = Eigen::Vector3d::Zero(), sum_a = Eigen::Vector3d::Zero();
  for (int iy = 0; iy < before.ny; ++iy) {
    for (int ix = 0; ix < before.nx; ++ix) {
      const size_t i = static_cast<size_t>(iy) * static_cast<size_t>(before.nx) + static_cast<size_t>(ix);
      const double zb = before.z[i], za = after.z[i];
      const double b = std::isnan(zb) ? floor_z : zb, a = std::isnan(za) ? floor_z : za;
      if (std::isnan(zb) && std::isnan(za)) continue;
      const Eigen::Vector2d xy = before.origin + before.cell * Eigen::Vector2d(ix + 0.5, iy + 0.5);
      if (b - a > threshold) {
        ++c.removed_cells;
        sum_r += Eigen::Vector3d(xy.x(), xy.y(), b);
      } else if (a - b > threshold) {
        ++c.added_cells;
        sum_a += Eigen::Vector3d(xy.x(), xy.y(), a);
      }
    }
  }
  if (c.removed_cells > 0) c.p_W_removed = sum_r / c.removed_cells;
  if (c.added_cells > 0) c.p_W_added = sum_a / c.added_cells;
  return c;
}

}  // namespace pbd
