#include "vision/active_light.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/seeded_random.h"

namespace pbd {
namespace {

void RequireNonNegative(const char* what, double v) {
  if (!(v >= 0) || !std::isfinite(v)) {
    throw InputError(std::string("active images: ") + what + ": expected a finite value ≥ 0, got " + std::to_string(v));
  }
}

// The slide's intensity at projector pixel (s, t), in [0, 1].
double Slide(const ActiveProjector& p, double s, double t) {
  const double a = std::sin(2 * M_PI * s / p.period1);
  const double b = std::sin(2 * M_PI * (s * std::cos(p.angle2) + t * std::sin(p.angle2)) / p.period2);
  return 0.5 + 0.25 * a + 0.25 * b;
}

}  // namespace

std::vector<GrayImage> RenderActiveStereoImages(const RayCastScene& scene, const CameraRig& rig,
                                                const ActiveProjector& projector, const ActiveImageParams& params) {
  ValidateCameraRig(rig, "active images: rig");
  if (params.supersampling < 1 || params.supersampling > 4) {
    throw InputError("active images: supersampling: expected 1..4, got " + std::to_string(params.supersampling));
  }
  RequireNonNegative("noise_sigma", params.noise_sigma);
  RequireNonNegative("gain_spread", params.gain_spread);
  RequireNonNegative("offset_spread", params.offset_spread);
  RequireNonNegative("ambient", params.ambient);
  RequireNonNegative("projector_power", params.projector_power);
  RequireNonNegative("albedo", params.albedo);
  if (!(projector.period1 > 0) || !(projector.period2 > 0) || !(projector.intrinsics.fx > 0) ||
      !(projector.intrinsics.fy > 0)) {
    throw InputError("active images: projector: expected positive periods and focal lengths");
  }
  SeededRandom random(params.seed);
  const int ss = params.supersampling;
  const Eigen::Isometry3d X_PW = projector.X_WP.inverse();
  const Eigen::Vector3d p_W_projector = projector.X_WP.translation();
  std::vector<GrayImage> images;
  for (const RigCamera& cam : rig.cameras) {
    const double gain = random.Uniform(1.0 - params.gain_spread, 1.0 + params.gain_spread);
    const double offset = random.Uniform(-params.offset_spread, params.offset_spread);
    const int w = cam.width, h = cam.height;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(ss * ss);
    std::vector<RayQuery> rays(n);
    const CameraIntrinsics& K = cam.intrinsics;
    const Eigen::Matrix3d R = cam.X_WC.linear();
    const Eigen::Vector3f origin = cam.X_WC.translation().cast<float>();
    std::size_t k = 0;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        for (int j = 0; j < ss; ++j) {
          for (int i = 0; i < ss; ++i, ++k) {
            const double uu = u - 0.5 + (i + 0.5) / ss, vv = v - 0.5 + (j + 0.5) / ss;
            const Eigen::Vector3d d = R * Eigen::Vector3d((uu - K.cx) / K.fx, (vv - K.cy) / K.fy, 1.0);
            rays[k].origin_W = origin;
            rays[k].direction_W = d.normalized().cast<float>();
          }
        }
      }
    }
    std::vector<RayBatchHit> hits;
    scene.CastRays(rays, &hits);
    // Each hit's projector light: the slide at the point's projector pixel, Lambert's cosine, and a
    // shadow ray towards the projector.
    std::vector<double> radiance(n, 0.0);
    std::vector<std::size_t> lit;
    std::vector<RayQuery> shadow_rays;
    for (std::size_t q = 0; q < n; ++q) {
      if (hits[q].object < 0) continue;
      const Eigen::Vector3d p_W =
          rays[q].origin_W.cast<double>() + static_cast<double>(hits[q].distance) * rays[q].direction_W.cast<double>();
      const TriangleMesh& mesh = scene.mesh(hits[q].object);
      const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(hits[q].triangle)];
      Eigen::Vector3d n_W = scene.pose(hits[q].object).linear() *
                            (mesh.vertices[static_cast<std::size_t>(tri[1])] - mesh.vertices[static_cast<std::size_t>(tri[0])])
                                .cross(mesh.vertices[static_cast<std::size_t>(tri[2])] - mesh.vertices[static_cast<std::size_t>(tri[0])]);
      n_W.normalize();
      if (n_W.dot(rays[q].direction_W.cast<double>()) > 0) n_W = -n_W;  // the side the camera sees
      radiance[q] = params.ambient;
      const Eigen::Vector3d p_P = X_PW * p_W;
      if (p_P.z() <= 0) continue;
      const double s = projector.intrinsics.fx * p_P.x() / p_P.z() + projector.intrinsics.cx;
      const double t = projector.intrinsics.fy * p_P.y() / p_P.z() + projector.intrinsics.cy;
      if (s < -0.5 || t < -0.5 || s > projector.width - 0.5 || t > projector.height - 0.5) continue;
      const Eigen::Vector3d to_projector = p_W_projector - p_W;
      const double cosine = n_W.dot(to_projector.normalized());
      if (cosine <= 0) continue;
      radiance[q] += params.projector_power * cosine * Slide(projector, s, t);
      RayQuery sr;
      sr.origin_W = (p_W + 1e-4 * n_W).cast<float>();
      sr.direction_W = to_projector.normalized().cast<float>();
      sr.t_max = static_cast<float>(to_projector.norm() - 2e-3);
      shadow_rays.push_back(sr);
      lit.push_back(q);
    }
    std::vector<RayBatchHit> shadow_hits;
    scene.CastRays(shadow_rays, &shadow_hits);
    for (std::size_t i = 0; i < lit.size(); ++i) {
      if (shadow_hits[i].object >= 0) radiance[lit[i]] = params.ambient;  // the projector cannot see it
    }
    GrayImage image;
    image.width = w;
    image.height = h;
    image.pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    k = 0;
    for (std::size_t p = 0; p < image.pixels.size(); ++p) {
      double sum = 0;
      for (int i = 0; i < ss * ss; ++i, ++k) sum += radiance[k];
      const double value = gain * params.albedo * sum / (ss * ss) + offset + params.noise_sigma * random.Normal();
      image.pixels[p] = static_cast<float>(value);
    }
    images.push_back(std::move(image));
  }
  return images;
}

}  // namespace pbd
