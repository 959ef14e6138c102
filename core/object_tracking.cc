#include "core/object_tracking.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/range_simulation.h"
#include "core/ray_casting.h"
#include "core/surface_sampling.h"

namespace pbd {
namespace {

struct StationaryScene {
  RayCastScene scene;
  std::vector<MeshBounds> bounds;  // in each object's frame
};

StationaryScene MakeStationaryScene(const std::vector<StationaryObject>& stationary) {
  StationaryScene s;
  for (const StationaryObject& o : stationary) {
    s.scene.AddObject(o.mesh, o.X_WO, "stationary object '" + o.id + "'");
    s.bounds.push_back(CalcMeshBounds(o.mesh));
  }
  return s;
}

// Deepest penetration and the net repelling twist (Kang §6.5.2: points of the moved object inside a
// stationary one are pushed along the stationary object's normals; no attraction).
struct Penetration {
  double max_depth = 0;
  int count = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // about the centroid c
};

Penetration CalcPenetration(const std::vector<Eigen::Vector3d>& points_O, const Eigen::Isometry3d& X_WO,
                            const Eigen::Vector3d& c_W, const StationaryScene& st, double tolerance) {
  Penetration pen;
  for (const Eigen::Vector3d& p_O : points_O) {
    const Eigen::Vector3d p = X_WO * p_O;
    for (int s = 0; s < st.scene.num_objects(); ++s) {
      const Eigen::Vector3d q = st.scene.pose(s).inverse() * p;
      const MeshBounds& b = st.bounds[static_cast<size_t>(s)];
      if ((q.array() < b.min.array()).any() || (q.array() > b.max.array()).any()) continue;
      if (!st.scene.IsInside(s, p)) continue;
      const ClosestPoint cp = st.scene.FindClosestPoint(s, p);
      if (!cp.found()) continue;
      pen.max_depth = std::max(pen.max_depth, cp.distance);
      if (cp.distance <= tolerance) continue;
      const Eigen::Vector3d f = (cp.p_W - p);  // out to the surface: depth along the outward normal
      const Eigen::Vector3d dir = f.norm() > 1e-12 ? Eigen::Vector3d(f.normalized()) : cp.n_W;
      const Eigen::Vector3d push = cp.distance * (dir.dot(cp.n_W) > 0 ? dir : cp.n_W);
      pen.force += push;
      pen.torque += (p - c_W).cross(push);
      ++pen.count;
    }
  }
  return pen;
}

Eigen::Isometry3d Repel(const std::vector<Eigen::Vector3d>& points_O, const Eigen::Vector3d& c_O, double gyration2,
                        Eigen::Isometry3d X_WO, const StationaryScene& st, const TrackingParams& params) {
  for (int it = 0; it < params.max_repulsion_iterations; ++it) {
    const Eigen::Vector3d c_W = X_WO * c_O;
    const Penetration pen = CalcPenetration(points_O, X_WO, c_W, st, params.penetration_tolerance);
    if (pen.count == 0) break;
    // The net twist on the centroid, as the mean push and the mean torque over the radius of gyration.
    const Eigen::Vector3d dt = pen.force / pen.count * 1.2;
    const Eigen::Vector3d dr = pen.torque / (pen.count * gyration2);
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    const double a = std::min(dr.norm(), 0.05);
    if (a > 0) D.linear() = Eigen::AngleAxisd(a, dr.normalized()).toRotationMatrix();
    D.translation() = c_W - D.linear() * c_W + dt;
    X_WO = D * X_WO;
  }
  return X_WO;
}

}  // namespace

double CalcPenetrationDepth(const std::vector<Eigen::Vector3d>& points_O, const Eigen::Isometry3d& X_WO,
                            const std::vector<StationaryObject>& stationary) {
  const StationaryScene st = MakeStationaryScene(stationary);
  return CalcPenetration(points_O, X_WO, X_WO.translation(), st, 0).max_depth;
}

TrackingResult TrackObject(const TriangleMesh& moved, const std::vector<Eigen::Isometry3d>& X_WO_tracker,
                           int first_frame, const std::vector<RangeImage>& images,
                           const std::vector<StationaryObject>& stationary, const TrackingParams& params) {
  if (X_WO_tracker.empty() || X_WO_tracker.size() != images.size()) {
    throw InputError("tracking: expected one range image per frame, got " + std::to_string(images.size()) + " for " +
                     std::to_string(X_WO_tracker.size()) + " frames");
  }
  ValidateMesh(moved, "tracking: moved object");
  const StationaryScene st = MakeStationaryScene(stationary);
  SurfaceSamplingParams sp;
  sp.spacing = params.collision_spacing;
  std::vector<Eigen::Vector3d> points_O;
  for (const OrientedPoint& p : CalcOrientedSurfacePoints(moved, sp)) points_O.push_back(p.p_OP);
  Eigen::Vector3d c_O = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points_O) c_O += p;
  c_O /= static_cast<double>(points_O.size());
  double gyration2 = 0;
  for (const Eigen::Vector3d& p : points_O) gyration2 += (p - c_O).squaredNorm();
  gyration2 = std::max(gyration2 / static_cast<double>(points_O.size()), 1e-6);
  const auto constraint = [&](const Eigen::Isometry3d& X) { return Repel(points_O, c_O, gyration2, X, st, params); };

  TrackingResult out;
  for (size_t j = 0; j < images.size(); ++j) {
    const int frame = first_frame + static_cast<int>(j);
    const RangeImage& img = images[j];
    ValidateRangeImage(img, "tracking: frame " + std::to_string(frame));
    TrackedFrame tf;
    tf.frame = frame;
    tf.X_WO_tracker = X_WO_tracker[j];
    // Kang §6.5.2 step 1: mask the pixels of the stationary objects at their known poses.
    RangeCamera cam{img.width, img.height, img.intrinsics, img.X_WC};
    const RangeImage rendered = SimulateRangeImage(st.scene, cam, MakeIdealRangeModel());
    std::vector<char> mask(img.depth.size(), 0);
    for (size_t i = 0; i < mask.size(); ++i) {
      const float z = img.depth[i], zs = rendered.depth[i];
      if (!std::isnan(z) && !std::isnan(zs) && std::abs(z - zs) < params.mask_tolerance) {
        mask[i] = 1;
        ++tf.masked_pixels;
      }
    }
    // Tracker pose as the first approximation (Fig. 62), de-penetrated, then refined (3DTM) with the
    // collision avoidance inside every step (§6.5.2 step 2).
    Eigen::Isometry3d approx = X_WO_tracker[j];
    if (params.chain_increments && j > 0) approx = X_WO_tracker[j] * X_WO_tracker[j - 1].inverse() * out.frames.back().X_WO;
    const Eigen::Isometry3d start = constraint(approx);
    LocalizationParams lp = params.localization;
    lp.pose_constraint = constraint;
    tf.X_WO = start;
    try {
      const LocalizationResult r = LocalizeObjectInRangeImage(moved, img, start, lp, &mask);
      if (r.points >= params.min_points) {
        tf.X_WO = r.X_WO;
        tf.refined = true;
        tf.rms = r.rms;
        tf.points = r.points;
      } else {
        out.warnings.push_back("tracking: frame " + std::to_string(frame) + ": " + std::to_string(r.points) +
                               " range points near the object; the tracker pose is kept");
      }
    } catch (const InputError& e) {
      out.warnings.push_back("tracking: frame " + std::to_string(frame) + ": " + e.what() + "; the tracker pose is kept");
    }
    tf.penetration = CalcPenetration(points_O, tf.X_WO, tf.X_WO * c_O, st, 0).max_depth;
    out.frames.push_back(tf);
  }
  return out;
}

Version1Result AnalyzeVersion1Task(const Demonstration& demo, const MotionProfiles& profiles,
                                   const Segmentation& segmentation, const std::string& object_id,
                                   const TriangleMesh& mesh, const RangeImage& before, const RangeImage& after,
                                   const Version1Params& params, const HandAdjustmentFn& pass2) {
  if (segmentation.empty()) throw InputError("version 1 analysis: no manipulation phase");
  ValidateRangeImage(before, "version 1 analysis: before image");
  ValidateRangeImage(after, "version 1 analysis: after image");
  Version1Result r;
  const SubtaskFrames& sub = segmentation.subtasks.front();
  r.grasp_frame = sub.grasp;
  r.ungrasp_frame = sub.ungrasp;
  if (segmentation.num_subtasks > 1) {
    r.warnings.push_back("version 1 analysis: " + std::to_string(segmentation.num_subtasks) +
                         " subtasks; only the first is analysed (a 1-task)");
  }
  // Pass 1, item 1: gross position from the elevation-map difference, then 3DTM.
  r.change = CalcElevationChange(CalcElevationMap(before, params.xy_min, params.xy_max, params.cell),
                                 CalcElevationMap(after, params.xy_min, params.xy_max, params.cell),
                                 params.change_threshold);
  if (r.change.removed_cells == 0) {
    throw InputError("version 1 analysis: no object removed between the before and after images");
  }
  r.before = LocalizeObjectInRangeImage(mesh, before, MakeInitialPose(mesh, r.change.p_W_removed), params.localization);
  // Pass 2: hand adjustment at the grasp frame (supplied), as a correction in the hand frame.
  const int n = static_cast<int>(demo.frames.size());
  if (sub.grasp < 0 || sub.ungrasp >= n) throw InputError("version 1 analysis: breakpoints outside the frames");
  const Eigen::Isometry3d& X_WH_g = demo.frames[static_cast<size_t>(sub.grasp)].X_WH;
  if (pass2) {
    const Eigen::Isometry3d adjusted = pass2(demo, sub.grasp, mesh, r.before.X_WO);
    if (!IsFiniteRigid(adjusted)) throw InputError("version 1 analysis: pass 2: expected a rigid adjusted hand pose");
    r.X_HH_correction = X_WH_g.inverse() * adjusted;
  }
  // Pass 3: propagate the correction through every frame (proximal and distal), carry the object by
  // ΔT from its before pose, then refine the after pose with 3DTM.
  MotionProfiles adjusted = profiles;
  r.X_WH_adjusted.reserve(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const Eigen::Isometry3d& X = demo.frames[static_cast<size_t>(f)].X_WH;
    r.X_WH_adjusted.push_back(X * r.X_HH_correction);
    if (static_cast<int>(adjusted.X_WA.size()) == n) {
      adjusted.X_WA[static_cast<size_t>(f)] = r.X_WH_adjusted.back() * X.inverse() * profiles.X_WA[static_cast<size_t>(f)];
    }
  }
  r.motion = CalcManipulationMotion(r.X_WH_adjusted, adjusted, 1, sub.grasp, sub.ungrasp, object_id, r.before.X_WO,
                                    params.reference);
  r.warnings.insert(r.warnings.end(), r.motion.warnings.begin(), r.motion.warnings.end());
  r.X_WO_after_gross = r.motion.X_WO.back();
  r.after = LocalizeObjectInRangeImage(mesh, after, r.X_WO_after_gross, params.refinement);
  return r;
}

}  // namespace pbd
