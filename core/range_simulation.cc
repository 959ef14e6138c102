#include "core/range_simulation.h"

#include <cmath>
#include <limits>
#include <string>

#include "core/demonstration.h"
#include "core/error.h"
#include "core/seeded_random.h"

namespace pbd {

RangeSensorModel MakeLightStripeModel(std::uint32_t seed) {
  RangeSensorModel m;
  m.noise_constant = 0.0002;
  m.noise_quadratic = 0.0003;
  m.dropout_probability = 0.01;
  m.p_C_secondary = Eigen::Vector3d(0.25, 0, 0);
  m.seed = seed;
  return m;
}

RangeSensorModel MakeMultibaselineStereoModel(std::uint32_t seed) {
  RangeSensorModel m;
  m.noise_constant = 0.0003;
  m.noise_quadratic = 0.00008;
  m.dropout_probability = 0.02;
  m.p_C_secondary = Eigen::Vector3d(0.30, 0, 0);
  m.seed = seed;
  return m;
}

RangeSensorModel MakeIdealRangeModel() {
  RangeSensorModel m;
  m.noise_constant = 0;
  m.noise_quadratic = 0;
  m.dropout_probability = 0;
  m.max_incidence = 1.5707963267948966;
  m.p_C_secondary = Eigen::Vector3d::Zero();
  return m;
}

RangeImage SimulateRangeImage(const RayCastScene& scene, const RangeCamera& camera, const RangeSensorModel& model,
                              std::vector<int>* labels) {
  RangeImage img;
  img.width = camera.width;
  img.height = camera.height;
  img.intrinsics = camera.intrinsics;
  img.X_WC = camera.X_WC;
  if (camera.width < 1 || camera.width > 16384 || camera.height < 1 || camera.height > 16384) {
    throw InputError("range simulation: camera size: expected 1..16384 pixels each way, got " +
                     std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  img.depth.assign(static_cast<size_t>(img.size()), std::nanf(""));
  ValidateRangeImage(img, "range simulation: camera");
  const auto bad = [](double v) { return !(v >= 0) || !std::isfinite(v); };
  if (bad(model.noise_constant) || bad(model.noise_quadratic)) {
    throw InputError("range simulation: noise: expected finite non-negative values");
  }
  if (!(model.dropout_probability >= 0 && model.dropout_probability <= 1)) {
    throw InputError("range simulation: dropout_probability: expected [0, 1], got " +
                     FormatNumber(model.dropout_probability));
  }
  if (!(model.min_range >= 0 && model.min_range < model.max_range)) {
    throw InputError("range simulation: range limits: expected 0 ≤ min_range < max_range");
  }
  const CameraIntrinsics& K = camera.intrinsics;
  const Eigen::Matrix3f R_WC = camera.X_WC.linear().cast<float>();
  const Eigen::Vector3f p_WC = camera.X_WC.translation().cast<float>();
  const size_t n = static_cast<size_t>(img.size());
  const size_t w = static_cast<size_t>(img.width);
  const float cos_max = static_cast<float>(std::cos(model.max_incidence));
  const bool shadows = model.p_C_secondary.squaredNorm() > 0;
  const Eigen::Vector3f p_WS = (camera.X_WC * model.p_C_secondary).cast<float>();
  const bool noisy = model.noise_constant > 0 || model.noise_quadratic > 0;
  if (labels != nullptr) labels->assign(n, -1);
  SeededRandom rng(model.seed);
  std::vector<float> x_C(w);
  for (size_t u = 0; u < w; ++u) x_C[u] = static_cast<float>((static_cast<double>(u) - K.cx) / K.fx);
  // One image row at a time (small buffers: no large allocations per image).
  std::vector<RayQuery> rays(w), back;
  std::vector<float> dir_z(w);
  std::vector<RayBatchHit> hits;
  std::vector<char> shadowed;
  bool have_spare = false;  // Box–Muller gives two normals per pair of draws: the sine one is kept
  double spare = 0;
  const auto Normal = [&]() {
    if (have_spare) {
      have_spare = false;
      return spare;
    }
    const double u1 = 1.0 - rng.Uniform01();  // (0, 1]
    const double u2 = rng.Uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare = r * std::sin(2 * 3.14159265358979323846 * u2);
    have_spare = true;
    return r * std::cos(2 * 3.14159265358979323846 * u2);
  };
  std::vector<size_t> valid;
  valid.reserve(w);
  // Dropout as i.i.d. Bernoulli(p) over the candidate pixels, drawn as geometric gaps (one uniform
  // per dropped pixel rather than one per pixel): `keep` pixels survive before the next one drops.
  const double p_drop = model.dropout_probability;
  const double log_keep = p_drop > 0 && p_drop < 1 ? std::log1p(-p_drop) : 0.0;
  const auto DrawGap = [&]() -> double {
    if (p_drop <= 0) return std::numeric_limits<double>::infinity();
    if (p_drop >= 1) return 0;
    return std::floor(std::log(1.0 - rng.Uniform01()) / log_keep);
  };
  double keep = DrawGap();
  for (int v = 0; v < img.height; ++v) {
    const float y = static_cast<float>((v - K.cy) / K.fy);
    for (size_t u = 0; u < w; ++u) {
      const float inv = 1.0f / std::sqrt(x_C[u] * x_C[u] + y * y + 1.0f);
      rays[u].origin_W = p_WC;
      rays[u].direction_W = R_WC * Eigen::Vector3f(x_C[u] * inv, y * inv, inv);
      rays[u].t_max = static_cast<float>(model.max_range) / inv;
      dir_z[u] = inv;
    }
    scene.CastRays(rays, &hits);
    valid.clear();
    for (size_t u = 0; u < w; ++u) {
      const RayBatchHit& h = hits[u];
      const float z = h.distance * dir_z[u];
      if (h.object < 0 || !(z >= model.min_range) || -h.cos_incidence < cos_max) continue;
      valid.push_back(u);
    }
    if (shadows) {
      // Kang §3.1–3.2 occlusion: the surface point must also be seen from the second viewpoint.
      back.resize(valid.size());
      for (size_t k = 0; k < valid.size(); ++k) {
        const size_t u = valid[k];
        const Eigen::Vector3f p = rays[u].origin_W + hits[u].distance * rays[u].direction_W;
        const Eigen::Vector3f d = p - p_WS;
        const float len = d.norm();
        back[k].origin_W = p_WS;
        back[k].direction_W = d / len;
        back[k].t_max = len * (1.0f - 1e-4f) - 1e-4f;
      }
      scene.CastOcclusionRays(back, &shadowed);
    }
    for (size_t k = 0; k < valid.size(); ++k) {
      const size_t u = valid[k];
      // Draws in a fixed order over the candidate pixels (row-major): dropout gaps, then the noise.
      if (keep <= 0) {
        keep = DrawGap();
        continue;
      }
      keep -= 1;
      const double z = static_cast<double>(hits[u].distance) * dir_z[u];
      const double sigma = model.noise_constant + model.noise_quadratic * z * z;
      const double zn = noisy ? z + sigma * Normal() : z;
      if ((shadows && shadowed[k] != 0) || !(zn > 0)) continue;
      const size_t i = static_cast<size_t>(v) * w + u;
      img.depth[i] = static_cast<float>(zn);
      if (labels != nullptr) (*labels)[i] = hits[u].object;
    }
  }
  return img;
}

}  // namespace pbd
