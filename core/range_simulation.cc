#include "core/range_simulation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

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
  std::vector<float> x_C(w);
  for (size_t u = 0; u < w; ++u) x_C[u] = static_cast<float>((static_cast<double>(u) - K.cx) / K.fx);
  // The geometry of a row (independent per pixel, so rows are cast on several threads): per pixel
  // its depth when it is a candidate — hit, in range, not too oblique — and whether the second
  // viewpoint sees it. The random draws then go over the rows in one fixed row-major order (below),
  // so the image does not depend on the thread count or on which thread cast a row.
  std::vector<double> z_cand(n, std::nan(""));  // NaN: not a candidate
  std::vector<char> shadow(n, 0);
  std::vector<int> object(labels != nullptr ? n : 0, -1);
  struct RowBuffers {
    std::vector<RayQuery> rays, back;
    std::vector<float> dir_z;
    std::vector<RayBatchHit> hits;
    std::vector<char> shadowed;
    std::vector<size_t> valid;
  };
  const auto cast_row = [&](RowBuffers& b, int v) {
    std::vector<RayQuery>& rays = b.rays;
    std::vector<float>& dir_z = b.dir_z;
    std::vector<size_t>& valid = b.valid;
    rays.resize(w);
    dir_z.resize(w);
    const float y = static_cast<float>((v - K.cy) / K.fy);
    for (size_t u = 0; u < w; ++u) {
      const float inv = 1.0f / std::sqrt(x_C[u] * x_C[u] + y * y + 1.0f);
      rays[u].origin_W = p_WC;
      rays[u].direction_W = R_WC * Eigen::Vector3f(x_C[u] * inv, y * inv, inv);
      rays[u].t_max = static_cast<float>(model.max_range) / inv;
      dir_z[u] = inv;
    }
    scene.CastRays(rays, &b.hits);
    valid.clear();
    const size_t row = static_cast<size_t>(v) * w;
    for (size_t u = 0; u < w; ++u) {
      const RayBatchHit& h = b.hits[u];
      const float z = h.distance * dir_z[u];
      if (h.object < 0 || !(z >= model.min_range) || -h.cos_incidence < cos_max) continue;
      valid.push_back(u);
      z_cand[row + u] = static_cast<double>(h.distance) * dir_z[u];
      if (labels != nullptr) object[row + u] = h.object;
    }
    if (!shadows) return;
    // Kang §3.1–3.2 occlusion: the surface point must also be seen from the second viewpoint.
    b.back.resize(valid.size());
    for (size_t k = 0; k < valid.size(); ++k) {
      const size_t u = valid[k];
      const Eigen::Vector3f p = rays[u].origin_W + b.hits[u].distance * rays[u].direction_W;
      const Eigen::Vector3f d = p - p_WS;
      const float len = d.norm();
      b.back[k].origin_W = p_WS;
      b.back[k].direction_W = d / len;
      b.back[k].t_max = len * (1.0f - 1e-4f) - 1e-4f;
    }
    scene.CastOcclusionRays(b.back, &b.shadowed);
    for (size_t k = 0; k < valid.size(); ++k) shadow[row + valid[k]] = b.shadowed[k];
  };
  // Rows are handed out by a counter; the calling thread draws row v as soon as it is cast and
  // casts rows itself while it waits.
  const int height = img.height;
  std::atomic<int> next_row{0};
  std::vector<std::atomic<char>> ready(static_cast<size_t>(height));
  const auto take_and_cast = [&](RowBuffers& b) {
    const int v = next_row.fetch_add(1);
    if (v >= height) return false;
    cast_row(b, v);
    ready[static_cast<size_t>(v)].store(1, std::memory_order_release);
    return true;
  };
  const int helpers = n < 4096 ? 0 : std::clamp(static_cast<int>(std::thread::hardware_concurrency()) - 1, 0, 3);
  std::vector<std::thread> pool;
  for (int t = 0; t < helpers; ++t) {
    pool.emplace_back([&] {
      RowBuffers b;
      while (take_and_cast(b)) {
      }
    });
  }
  struct Join {
    std::vector<std::thread>& pool;
    ~Join() {
      for (std::thread& th : pool) th.join();
    }
  } join{pool};
  RowBuffers mine;
  // The random draws in a fixed order over the candidate pixels (row-major): dropout gaps (one
  // uniform per dropped pixel: `keep` pixels survive before the next one drops), then the noise
  // (Box–Muller, both branches used in turn).
  SeededRandom rng(model.seed);
  bool have_spare = false;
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
  const double p_drop = model.dropout_probability;
  const double log_keep = p_drop > 0 && p_drop < 1 ? std::log1p(-p_drop) : 0.0;
  const auto DrawGap = [&]() -> double {
    if (p_drop <= 0) return std::numeric_limits<double>::infinity();
    if (p_drop >= 1) return 0;
    return std::floor(std::log(1.0 - rng.Uniform01()) / log_keep);
  };
  double keep = DrawGap();
  for (int v = 0; v < height; ++v) {
    while (ready[static_cast<size_t>(v)].load(std::memory_order_acquire) == 0) {
      if (!take_and_cast(mine)) std::this_thread::yield();
    }
    for (size_t i = static_cast<size_t>(v) * w, end = i + w; i < end; ++i) {
      const double z = z_cand[i];
      if (std::isnan(z)) continue;
      if (keep <= 0) {
        keep = DrawGap();
        continue;
      }
      keep -= 1;
      const double sigma = model.noise_constant + model.noise_quadratic * z * z;
      const double zn = noisy ? z + sigma * Normal() : z;
      if (shadow[i] != 0 || !(zn > 0)) continue;
      img.depth[i] = static_cast<float>(zn);
      if (labels != nullptr) (*labels)[i] = object[i];
    }
  }
  return img;
}

}  // namespace pbd
