#include "vision/calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include "core/error.h"
#include "core/seeded_random.h"

namespace pbd {
namespace {

void CheckGrid(const DotGrid& g) {
  if (g.rows < 3 || g.cols < 3 || !(g.spacing > 0) || !(g.dot_radius > 0) || !(g.dot_radius < g.spacing / 2) ||
      !(g.margin >= g.dot_radius) || !std::isfinite(g.spacing) || !std::isfinite(g.margin)) {
    throw InputError("dot grid: expected ≥ 3 × 3 dots, 0 < dot radius < spacing / 2 and a margin ≥ the radius");
  }
}

Eigen::Isometry3d PoseFromVectors(const Eigen::Vector3d& rotation, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double angle = rotation.norm();
  if (angle > 0) X.linear() = Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
  X.translation() = translation;
  return X;
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// The joint refinement's unknowns: per camera fx, fy, cx, cy; per camera after the reference its
// pose X_CcC0 (rotation vector, translation); per view the board pose X_C0B.
struct Layout {
  int cameras = 0, views = 0;
  int Intrinsics(int c) const { return 4 * c; }
  int CameraPose(int c) const { return 4 * cameras + 6 * (c - 1); }
  int BoardPose(int v) const { return 4 * cameras + 6 * (cameras - 1) + 6 * v; }
  int size() const { return 4 * cameras + 6 * (cameras - 1) + 6 * views; }
};

struct Observation {
  int view, camera;
  std::vector<Eigen::Vector2d> dots;
};

struct ReprojectionFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const Layout* layout;
  const std::vector<Observation>* observations;
  const std::vector<Eigen::Vector3d>* points_B;
  int m;

  int inputs() const { return layout->size(); }
  int values() const { return m; }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& f) const {
    int k = 0;
    for (const Observation& o : *observations) {
      const int c = o.camera;
      const Eigen::Isometry3d X_C0B = PoseFromVectors(x.segment<3>(layout->BoardPose(o.view)), x.segment<3>(layout->BoardPose(o.view) + 3));
      const Eigen::Isometry3d X_CcC0 =
          c == 0 ? Eigen::Isometry3d::Identity()
                 : PoseFromVectors(x.segment<3>(layout->CameraPose(c)), x.segment<3>(layout->CameraPose(c) + 3));
      const Eigen::Isometry3d X_CcB = X_CcC0 * X_C0B;
      const double fx = x[layout->Intrinsics(c)], fy = x[layout->Intrinsics(c) + 1];
      const double cx = x[layout->Intrinsics(c) + 2], cy = x[layout->Intrinsics(c) + 3];
      for (std::size_t i = 0; i < points_B->size(); ++i) {
        const Eigen::Vector3d p = X_CcB * (*points_B)[i];
        f[k++] = fx * p.x() / p.z() + cx - o.dots[i].x();
        f[k++] = fy * p.y() / p.z() + cy - o.dots[i].y();
      }
    }
    return 0;
  }
};

}  // namespace

std::vector<Eigen::Vector3d> DotGridPoints(const DotGrid& grid) {
  CheckGrid(grid);
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c) points.emplace_back(c * grid.spacing, r * grid.spacing, 0.0);
  }
  return points;
}

std::vector<GrayImage> RenderCalibrationImages(const CameraRig& rig, const DotGrid& grid, const Eigen::Isometry3d& X_WB,
                                               const CalibrationImageParams& params) {
  ValidateCameraRig(rig, "calibration images: rig");
  CheckGrid(grid);
  if (params.supersampling < 1 || params.supersampling > 8) {
    throw InputError("calibration images: supersampling: expected 1..8, got " + std::to_string(params.supersampling));
  }
  SeededRandom random(params.seed);
  const Eigen::Isometry3d X_BW = X_WB.inverse();
  const double x_max = (grid.cols - 1) * grid.spacing + grid.margin, y_max = (grid.rows - 1) * grid.spacing + grid.margin;
  const int ss = params.supersampling;
  std::vector<GrayImage> images;
  for (const RigCamera& cam : rig.cameras) {
    GrayImage image;
    image.width = cam.width;
    image.height = cam.height;
    image.pixels.resize(static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height));
    const Eigen::Vector3d o_B = X_BW * cam.X_WC.translation();
    const Eigen::Matrix3d R_BC = X_BW.linear() * cam.X_WC.linear();
    const CameraIntrinsics& K = cam.intrinsics;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        double sum = 0;
        for (int j = 0; j < ss; ++j) {
          for (int i = 0; i < ss; ++i) {
            const double uu = u - 0.5 + (i + 0.5) / ss, vv = v - 0.5 + (j + 0.5) / ss;
            const Eigen::Vector3d d_B = R_BC * Eigen::Vector3d((uu - K.cx) / K.fx, (vv - K.cy) / K.fy, 1.0);
            double value = params.background;
            const double t = -o_B.z() / d_B.z();
            if (d_B.z() != 0 && t > 0) {
              const Eigen::Vector3d p = o_B + t * d_B;
              if (p.x() >= -grid.margin && p.y() >= -grid.margin && p.x() <= x_max && p.y() <= y_max) {
                const double c = std::clamp(std::round(p.x() / grid.spacing), 0.0, grid.cols - 1.0);
                const double r = std::clamp(std::round(p.y() / grid.spacing), 0.0, grid.rows - 1.0);
                const bool in_dot = std::hypot(p.x() - c * grid.spacing, p.y() - r * grid.spacing) < grid.dot_radius;
                value = in_dot ? params.dot : params.board;
              }
            }
            sum += value;
          }
        }
        image.pixels[static_cast<std::size_t>(v) * static_cast<std::size_t>(cam.width) + static_cast<std::size_t>(u)] =
            static_cast<float>(sum / (ss * ss) + params.noise_sigma * random.Normal());
      }
    }
    images.push_back(std::move(image));
  }
  return images;
}

std::optional<std::vector<Eigen::Vector2d>> DetectDotGrid(const GrayImage& image, const DotGrid& grid) {
  CheckGrid(grid);
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw InputError("dot grid: expected an image of width × height pixels");
  }
  cv::Mat gray8(image.height, image.width, CV_8U);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const float x = image.at(u, v);
      gray8.at<unsigned char>(v, u) = static_cast<unsigned char>(std::clamp(std::isfinite(x) ? x * 255.0f : 0.0f, 0.0f, 255.0f));
    }
  }
  // Dark dots on a light board, seen obliquely (ellipses): area and convexity, no circularity test.
  cv::SimpleBlobDetector::Params bp;
  bp.filterByArea = true;
  bp.minArea = 8;
  bp.maxArea = 0.05f * static_cast<float>(image.width * image.height);
  bp.filterByCircularity = false;
  bp.filterByInertia = true;
  bp.minInertiaRatio = 0.2f;
  bp.filterByConvexity = true;
  bp.minConvexity = 0.85f;
  const cv::Ptr<cv::FeatureDetector> detector = cv::SimpleBlobDetector::create(bp);
  std::vector<cv::Point2f> centres;
  if (!cv::findCirclesGrid(gray8, cv::Size(grid.cols, grid.rows), centres, cv::CALIB_CB_SYMMETRIC_GRID, detector) ||
      centres.size() != static_cast<std::size_t>(grid.rows * grid.cols)) {
    return std::nullopt;
  }
  // The board's order: of the grid's symmetries that keep its shape, the one whose first dot is
  // nearest the image's top-left and whose first row runs most to the right.
  const auto at = [&](int r, int c) { return centres[static_cast<std::size_t>(r * grid.cols + c)]; };
  std::vector<Eigen::Vector2d> best;
  double best_score = std::numeric_limits<double>::infinity();
  for (int transpose = 0; transpose < 2; ++transpose) {
    if (transpose && grid.rows != grid.cols) continue;
    for (int flip_r = 0; flip_r < 2; ++flip_r) {
      for (int flip_c = 0; flip_c < 2; ++flip_c) {
        std::vector<Eigen::Vector2d> order;
        for (int r = 0; r < grid.rows; ++r) {
          for (int c = 0; c < grid.cols; ++c) {
            int rr = flip_r ? grid.rows - 1 - r : r, cc = flip_c ? grid.cols - 1 - c : c;
            if (transpose) std::swap(rr, cc);
            const cv::Point2f p = at(rr, cc);
            order.emplace_back(p.x, p.y);
          }
        }
        const Eigen::Vector2d row = order[1] - order[0];
        const double score = order[0].x() + order[0].y() - 1e-3 * row.x() / (row.norm() + 1e-12);
        if (row.x() > std::abs(row.y()) && score < best_score) {
          best_score = score;
          best = order;
        }
      }
    }
  }
  if (best.empty()) return std::nullopt;
  return best;
}

RigCalibration CalibrateRig(const std::vector<std::vector<GrayImage>>& views, const std::vector<std::string>& names,
                            const DotGrid& grid) {
  const std::vector<Eigen::Vector3d> points_B = DotGridPoints(grid);
  const int C = static_cast<int>(names.size());
  if (C < 1) throw InputError("calibration: expected at least one camera name");
  if (views.size() < 3) {
    throw InputError("calibration: expected the dot grid in at least 3 positions (the thesis used five), got " +
                     std::to_string(views.size()));
  }
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (static_cast<int>(views[v].size()) != C) {
      throw InputError("calibration: view " + std::to_string(v + 1) + ": expected one image per camera (" +
                       std::to_string(C) + "), got " + std::to_string(views[v].size()));
    }
    for (int c = 0; c < C; ++c) {
      if (views[v][static_cast<std::size_t>(c)].width != views[0][static_cast<std::size_t>(c)].width ||
          views[v][static_cast<std::size_t>(c)].height != views[0][static_cast<std::size_t>(c)].height) {
        throw InputError("calibration: camera '" + names[static_cast<std::size_t>(c)] + "': view " + std::to_string(v + 1) +
                         ": expected the image size of its first view");
      }
    }
  }
  // Detect the grid everywhere (the same board order in every camera: tracked from one to the next).
  const int V = static_cast<int>(views.size());
  std::vector<std::vector<std::optional<std::vector<Eigen::Vector2d>>>> found(static_cast<std::size_t>(V));
  for (int v = 0; v < V; ++v) {
    for (int c = 0; c < C; ++c) found[static_cast<std::size_t>(v)].push_back(DetectDotGrid(views[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)], grid));
  }
  std::vector<cv::Point3f> object;
  for (const Eigen::Vector3d& p : points_B) object.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
  // Each camera alone (Zhang's method through OpenCV): intrinsics and board poses as the start.
  std::vector<CameraIntrinsics> K(static_cast<std::size_t>(C));
  std::vector<std::vector<std::optional<Eigen::Isometry3d>>> X_CB(static_cast<std::size_t>(C),
                                                                   std::vector<std::optional<Eigen::Isometry3d>>(static_cast<std::size_t>(V)));
  for (int c = 0; c < C; ++c) {
    std::vector<std::vector<cv::Point3f>> obj;
    std::vector<std::vector<cv::Point2f>> img;
    std::vector<int> which;
    for (int v = 0; v < V; ++v) {
      const auto& f = found[static_cast<std::size_t>(v)][static_cast<std::size_t>(c)];
      if (!f) continue;
      obj.push_back(object);
      std::vector<cv::Point2f> pts;
      for (const Eigen::Vector2d& p : *f) pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
      img.push_back(pts);
      which.push_back(v);
    }
    if (which.size() < 3) {
      throw InputError("calibration: camera '" + names[static_cast<std::size_t>(c)] + "': the dot grid found in " +
                       std::to_string(which.size()) + " of " + std::to_string(V) + " views, need ≥ 3");
    }
    const GrayImage& first = views[0][static_cast<std::size_t>(c)];
    cv::Mat camera_matrix, distortion;
    std::vector<cv::Mat> rvecs, tvecs;
    const int flags = cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
    cv::calibrateCamera(obj, img, cv::Size(first.width, first.height), camera_matrix, distortion, rvecs, tvecs, flags);
    K[static_cast<std::size_t>(c)] = {camera_matrix.at<double>(0, 0), camera_matrix.at<double>(1, 1), camera_matrix.at<double>(0, 2),
                                      camera_matrix.at<double>(1, 2)};
    for (std::size_t i = 0; i < which.size(); ++i) {
      X_CB[static_cast<std::size_t>(c)][static_cast<std::size_t>(which[i])] =
          PoseFromVectors({rvecs[i].at<double>(0), rvecs[i].at<double>(1), rvecs[i].at<double>(2)},
                          {tvecs[i].at<double>(0), tvecs[i].at<double>(1), tvecs[i].at<double>(2)});
    }
  }
  // The views the reference sees anchor the board poses; each other camera's pose from the first
  // view it shares with the reference.
  std::vector<int> used;
  for (int v = 0; v < V; ++v) {
    if (X_CB[0][static_cast<std::size_t>(v)]) used.push_back(v);
  }
  Layout layout{C, static_cast<int>(used.size())};
  Eigen::VectorXd x(layout.size());
  for (int c = 0; c < C; ++c) {
    const CameraIntrinsics& k = K[static_cast<std::size_t>(c)];
    x.segment<4>(layout.Intrinsics(c)) << k.fx, k.fy, k.cx, k.cy;
  }
  for (int c = 1; c < C; ++c) {
    std::optional<Eigen::Isometry3d> X_CcC0;
    for (int v : used) {
      if (!X_CcC0 && X_CB[static_cast<std::size_t>(c)][static_cast<std::size_t>(v)]) {
        X_CcC0 = *X_CB[static_cast<std::size_t>(c)][static_cast<std::size_t>(v)] * X_CB[0][static_cast<std::size_t>(v)]->inverse();
      }
    }
    if (!X_CcC0) {
      throw InputError("calibration: camera '" + names[static_cast<std::size_t>(c)] +
                       "': no view in which both it and the reference camera '" + names[0] + "' find the dot grid");
    }
    x.segment<3>(layout.CameraPose(c)) = RotationVector(X_CcC0->linear());
    x.segment<3>(layout.CameraPose(c) + 3) = X_CcC0->translation();
  }
  std::vector<Observation> observations;
  for (std::size_t i = 0; i < used.size(); ++i) {
    const Eigen::Isometry3d& X_C0B = *X_CB[0][static_cast<std::size_t>(used[i])];
    x.segment<3>(layout.BoardPose(static_cast<int>(i))) = RotationVector(X_C0B.linear());
    x.segment<3>(layout.BoardPose(static_cast<int>(i)) + 3) = X_C0B.translation();
    for (int c = 0; c < C; ++c) {
      const auto& f = found[static_cast<std::size_t>(used[i])][static_cast<std::size_t>(c)];
      if (f) observations.push_back({static_cast<int>(i), c, *f});
    }
  }
  // Szeliski & Kang [143]: every camera's parameters and every board pose at once.
  ReprojectionFunctor functor{&layout, &observations, &points_B, static_cast<int>(observations.size() * points_B.size() * 2)};
  Eigen::NumericalDiff<ReprojectionFunctor> numeric(functor);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<ReprojectionFunctor>> lm(numeric);
  lm.parameters.maxfev = 20000;
  lm.parameters.xtol = 1e-12;
  lm.parameters.ftol = 1e-12;
  lm.minimize(x);

  RigCalibration out;
  out.views = static_cast<int>(used.size());
  out.iterations = static_cast<int>(lm.iter);
  Eigen::VectorXd residuals(functor.values());
  functor(x, residuals);
  std::vector<double> sum(static_cast<std::size_t>(C), 0.0);
  std::vector<int> count(static_cast<std::size_t>(C), 0);
  int k = 0;
  double total = 0;
  for (const Observation& o : observations) {
    for (std::size_t i = 0; i < points_B.size(); ++i, k += 2) {
      const double e2 = residuals[k] * residuals[k] + residuals[k + 1] * residuals[k + 1];
      sum[static_cast<std::size_t>(o.camera)] += e2;
      count[static_cast<std::size_t>(o.camera)] += 1;
      total += e2;
      out.max_error = std::max(out.max_error, std::sqrt(e2));
    }
  }
  out.rms_error = std::sqrt(total / (k / 2));
  for (int c = 0; c < C; ++c) {
    out.camera_rms_error.push_back(std::sqrt(sum[static_cast<std::size_t>(c)] / std::max(1, count[static_cast<std::size_t>(c)])));
    RigCamera cam;
    cam.name = names[static_cast<std::size_t>(c)];
    cam.width = views[0][static_cast<std::size_t>(c)].width;
    cam.height = views[0][static_cast<std::size_t>(c)].height;
    cam.intrinsics = {x[layout.Intrinsics(c)], x[layout.Intrinsics(c) + 1], x[layout.Intrinsics(c) + 2], x[layout.Intrinsics(c) + 3]};
    cam.X_WC = c == 0 ? Eigen::Isometry3d::Identity()
                      : PoseFromVectors(x.segment<3>(layout.CameraPose(c)), x.segment<3>(layout.CameraPose(c) + 3)).inverse();
    out.rig.cameras.push_back(cam);
  }
  ValidateCameraRig(out.rig, "calibration");
  return out;
}

}  // namespace pbd
