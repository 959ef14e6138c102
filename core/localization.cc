#include "core/localization.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "core/demonstration.h"
#include "core/error.h"
#include "core/ray_casting.h"
#include "core/units.h"

namespace pbd {
namespace {

Eigen::Isometry3d TurnAboutModelPoint(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& c_O, const Eigen::Matrix3d& R_O) {
  // X_WO' = X_WO · [R_O about c_O]: turn the model about its own centre.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_O;
  T.translation() = c_O - R_O * c_O;
  return X_WO * T;
}

struct Problem {
  RayCastScene* scene;
  const std::vector<Eigen::Vector3d>* points;
  Eigen::Vector3d c_O;  // bounding-box centre
  double radius;
  const LocalizationParams* params;
};

// Mean Lorentzian ρ at σ, RMS of the inliers, inlier fraction.
void Score(const Problem& pb, const Eigen::Isometry3d& X_WO, double sigma, LocalizationResult* r) {
  RayCastScene& scene = *pb.scene;
  scene.SetPose(0, X_WO);
  double rho = 0, ss = 0;
  int inl = 0;
  const double cap = 20 * sigma;
  for (const Eigen::Vector3d& p : *pb.points) {
    const ClosestPoint cp = pb.scene->FindClosestPoint(0, p, cap);
    const double d = cp.found() ? cp.distance : cap;
    rho += std::log1p(d * d / (2 * sigma * sigma));
    if (d < 3 * sigma) {
      ss += d * d;
      ++inl;
    }
  }
  const double n = static_cast<double>(pb.points->size());
  r->score = rho / n;
  r->rms = inl > 0 ? std::sqrt(ss / inl) : std::numeric_limits<double>::infinity();
  r->inlier_fraction = inl / n;
}

// Kang Appendix A: 3DTM-like coarse-to-fine Lorentzian refinement from one start.
LocalizationResult Refine(const Problem& pb, Eigen::Isometry3d X_WO, int* iterations) {
  const LocalizationParams& P = *pb.params;
  RayCastScene& scene = *pb.scene;
  for (size_t level = 0; level < P.sigmas.size(); ++level) {
    const double sigma = P.sigmas[level];
    const double cap = std::max(10 * sigma, 2 * P.max_steps[level]);
    for (int it = 0; it < P.iterations_per_level; ++it) {
      ++*iterations;
      scene.SetPose(0, X_WO);
      const Eigen::Vector3d o_W = X_WO * pb.c_O;
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      for (const Eigen::Vector3d& p : *pb.points) {
        const ClosestPoint cp = pb.scene->FindClosestPoint(0, p, cap);
        if (!cp.found()) continue;
        const Eigen::Vector3d diff = p - cp.p_W;
        const double d = diff.norm();
        const Eigen::Vector3d n = d > 1e-9 ? Eigen::Vector3d(diff / d) : cp.n_W;
        const double r = n.dot(diff);
        // Lorentzian IRLS weight: ψ(r)/r for ρ = log(1 + r²/2σ²).
        const double w = 1.0 / (1.0 + r * r / (2 * sigma * sigma));
        Eigen::Matrix<double, 6, 1> J;
        J.head<3>() = -n;
        J.tail<3>() = -(cp.p_W - o_W).cross(n);
        H += w * J * J.transpose();
        g += w * J * r;
      }
      H.diagonal().array() += 1e-9 + 1e-6 * H.diagonal().maxCoeff();
      Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
      if (!delta.allFinite()) break;
      const double max_t = P.max_steps[level], max_r = P.max_steps[level] / pb.radius;
      const double st = delta.head<3>().norm(), sr = delta.tail<3>().norm();
      const double scale = std::min({1.0, st > max_t ? max_t / st : 1.0, sr > max_r ? max_r / sr : 1.0});
      delta *= scale;
      Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
      const double angle = delta.tail<3>().norm();
      if (angle > 0) D.linear() = Eigen::AngleAxisd(angle, delta.tail<3>() / angle).toRotationMatrix();
      D.translation() = o_W - D.linear() * o_W + delta.head<3>();
      X_WO = D * X_WO;
      X_WO.linear() = Eigen::Quaterniond(X_WO.linear()).normalized().toRotationMatrix();
      if (P.pose_constraint) X_WO = P.pose_constraint(X_WO);
      if (delta.head<3>().norm() + angle * pb.radius < P.converged_step) break;
    }
  }
  LocalizationResult r;
  r.X_WO = X_WO;
  Score(pb, X_WO, P.sigmas.back(), &r);
  return r;
}

void CheckParams(const LocalizationParams& p) {
  if (p.sigmas.empty() || p.sigmas.size() != p.max_steps.size()) {
    throw InputError("localization: sigmas and max_steps: expected equal non-empty lists");
  }
  for (size_t i = 0; i < p.sigmas.size(); ++i) {
    if (!(p.sigmas[i] > 0) || !(p.max_steps[i] > 0) || !std::isfinite(p.sigmas[i]) || !std::isfinite(p.max_steps[i])) {
      throw InputError("localization: level " + std::to_string(i) + ": expected positive finite sigma and max_step");
    }
  }
  if (p.iterations_per_level < 1) throw InputError("localization: iterations_per_level: expected ≥ 1");
  if (p.max_points < 10) throw InputError("localization: max_points: expected ≥ 10");
  if (!(p.tie_margin >= 0 && p.tie_margin < 1)) throw InputError("localization: tie_margin: expected [0, 1)");
  if (!(p.roi_margin >= 0)) throw InputError("localization: roi_margin: expected ≥ 0");
  if (!(p.flip_axis_O.norm() > 0)) throw InputError("localization: flip_axis_O: expected a non-zero axis");
}

}  // namespace

LocalizationResult LocalizeObject(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& points_W,
                                  const Eigen::Isometry3d& X_WO_init, const LocalizationParams& params) {
  CheckParams(params);
  if (!IsFiniteRigid(X_WO_init)) throw InputError("localization: initial pose: expected a finite rigid transform");
  RayCastScene scene;
  scene.AddObject(mesh, X_WO_init, "localization model");
  const MeshBounds b = CalcMeshBounds(mesh);
  Problem pb;
  pb.scene = &scene;
  pb.c_O = 0.5 * (b.min + b.max);
  pb.radius = std::max(0.5 * b.size().norm(), 1e-3);
  pb.params = &params;
  // Region of interest around the initial position, support surface removed.
  const Eigen::Vector3d centre = X_WO_init * pb.c_O;
  const double roi = pb.radius + params.roi_margin;
  std::vector<Eigen::Vector3d> roi_points;
  for (const Eigen::Vector3d& p : points_W) {
    if (p.allFinite() && p.z() > params.min_height && (p - centre).norm() <= roi) roi_points.push_back(p);
  }
  if (roi_points.size() < 10) {
    throw InputError("localization: " + std::to_string(roi_points.size()) +
                     " range points near the initial position; expected at least 10");
  }
  std::vector<Eigen::Vector3d> used;
  const double step = static_cast<double>(roi_points.size()) / params.max_points;
  if (step <= 1) {
    used = roi_points;
  } else {
    for (int i = 0; i < params.max_points; ++i) used.push_back(roi_points[static_cast<size_t>(i * step)]);
  }
  pb.points = &used;
  std::vector<Eigen::Isometry3d> starts{X_WO_init};
  if (params.orthogonal_starts) {
    // Kang §6.3.1 (a): three orthogonal initial poses.
    starts.push_back(TurnAboutModelPoint(X_WO_init, pb.c_O, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix()));
    starts.push_back(TurnAboutModelPoint(X_WO_init, pb.c_O, Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix()));
  }
  int iterations = 0;
  LocalizationResult best;
  best.score = std::numeric_limits<double>::infinity();
  std::vector<double> scores;
  for (size_t s = 0; s < starts.size(); ++s) {
    LocalizationResult r = Refine(pb, starts[s], &iterations);
    scores.push_back(r.score);
    if (r.score < best.score * (1 - params.tie_margin)) {
      best = r;
      best.start = static_cast<int>(s);
    }
  }
  if (params.check_flip) {
    // Kang Appendix A.2: second pass from the refined pose turned by 180°.
    const Eigen::Isometry3d flipped = TurnAboutModelPoint(
        best.X_WO, pb.c_O, Eigen::AngleAxisd(kPi, params.flip_axis_O.normalized()).toRotationMatrix());
    LocalizationResult r = Refine(pb, flipped, &iterations);
    scores.push_back(r.score);
    if (r.score < best.score * (1 - params.tie_margin)) {
      const int start = best.start;
      best = r;
      best.start = start;
      best.flipped = true;
    }
  }
  best.points = static_cast<int>(used.size());
  best.iterations = iterations;
  best.start_scores = scores;
  return best;
}

LocalizationResult LocalizeObjectInRangeImage(const TriangleMesh& mesh, const RangeImage& image,
                                              const Eigen::Isometry3d& X_WO_init, const LocalizationParams& params,
                                              const std::vector<char>* mask) {
  ValidateRangeImage(image, "localization: range image");
  if (mask != nullptr && mask->size() != image.depth.size()) {
    throw InputError("localization: mask: expected " + std::to_string(image.depth.size()) + " entries, got " +
                     std::to_string(mask->size()));
  }
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(image.depth.size() / 4);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const size_t i = static_cast<size_t>(v) * static_cast<size_t>(image.width) + static_cast<size_t>(u);
      const float z = image.depth[i];
      if (std::isnan(z) || (mask != nullptr && (*mask)[i] != 0)) continue;
      pts.push_back(image.X_WC * BackProject(image.intrinsics, u, v, z));
    }
  }
  if (pts.empty()) throw InputError("localization: range image: all pixels invalid (or masked)");
  return LocalizeObject(mesh, pts, X_WO_init, params);
}

Eigen::Isometry3d MakeInitialPose(const TriangleMesh& mesh, const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_WO_guess,
                                  double support_z) {
  if (!p_W.head<2>().allFinite()) throw InputError("localization: initial position: expected finite x and y");
  const MeshBounds b = CalcMeshBounds(mesh);
  const Eigen::Vector3d c_O = 0.5 * (b.min + b.max);
  double half_z = 0;
  for (int i = 0; i < 3; ++i) half_z += std::abs(R_WO_guess(2, i)) * 0.5 * b.size()[i];
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_WO_guess;
  X.translation() = Eigen::Vector3d(p_W.x(), p_W.y(), support_z + half_z) - R_WO_guess * c_O;
  return X;
}

}  // namespace pbd
