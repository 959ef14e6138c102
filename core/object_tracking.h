#pragma once
// Range-based task analysis in the two modes of Kang §6.3.1 and §6.5.2.
//  - Version 2 (§6.5.2): per-frame tracking of the moved object. At each frame of a manipulation
//    phase the pose from the tracker (CyberGlove + Polhemus, via core/object_motion.h) is the first
//    approximation, refined against that frame's range image by the 3DTM-like localisation; range
//    pixels of the stationary objects (at their known poses) are masked out, and the moved object is
//    repelled from the stationary ones by the net twist of the penetrating surface points (pushed
//    along the stationary object's normals, no attraction) inside every refinement step, so the two
//    never interpenetrate.
//  - Version 1 (§6.3.1): the 3-pass 1-task analysis. Pass 1 localises the object in the before
//    image from the elevation-map difference; Pass 2 (hand adjustment and grasp recognition) is a
//    caller-supplied function; Pass 3 propagates the hand correction, carries the object through
//    the manipulation by ΔT (§6.3.2) and refines the after-task pose in the after image.
#include <functional>
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "core/demonstration.h"
#include "core/localization.h"
#include "core/mesh.h"
#include "core/motion_profiles.h"
#include "core/object_motion.h"
#include "core/range_image.h"
#include "core/segmentation.h"

namespace pbd {

/// An object that does not move during the phase, at its known pose (the table included).
struct StationaryObject {
  std::string id;
  TriangleMesh mesh;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

struct TrackingParams {
  /// Per-frame refinement: local (no orthogonal starts, no flip), coarse-to-fine.
  LocalizationParams localization = [] {
    LocalizationParams p;
    p.sigmas = {0.004, 0.002, 0.001};
    p.max_steps = {0.004, 0.002, 0.001};
    p.iterations_per_level = 6;
    p.orthogonal_starts = false;
    p.check_flip = false;
    return p;
  }();
  /// §6.5.2 step 1: a pixel is masked when its depth is within this (m) of the stationary objects'
  /// depth rendered at their known poses.
  double mask_tolerance = 0.004;
  /// §6.5.2 step 2: surface points of the moved object for the collision test (m; Kang ~2.5 mm).
  double collision_spacing = 0.0025;
  /// A surface point deeper than this (m) inside a stationary object is a collision.
  double penetration_tolerance = 0.0003;
  int max_repulsion_iterations = 30;
  /// Frames where fewer unmasked points than this fall near the object keep the tracker pose
  /// (pushed out of collisions) and get a warning.
  int min_points = 30;
  /// true: the first approximation at frame j > 0 is the tracker's frame-to-frame motion applied to
  /// the refined pose of frame j − 1 (X_WO_tracker[j] X_WO_tracker[j−1]^-1 X_WO[j−1]), so tracker
  /// drift does not accumulate; false: the tracker pose itself (Kang Fig. 62).
  bool chain_increments = true;
};

struct TrackedFrame {
  int frame = 0;
  Eigen::Isometry3d X_WO_tracker = Eigen::Isometry3d::Identity();  // first approximation
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();          // refined
  bool refined = false;        // false: too few range points, the tracker pose (de-penetrated) kept
  double rms = 0;              // m, of the refinement's inliers
  int points = 0;              // range points used
  int masked_pixels = 0;       // pixels of stationary objects left out
  double penetration = 0;      // m, deepest moved-object surface point inside a stationary object
};

struct TrackingResult {
  std::vector<TrackedFrame> frames;
  std::vector<std::string> warnings;
};

/// Depth (m) of the deepest point of `points_O` (surface points of the moved object, frame O, at
/// pose X_WO) inside any stationary object (0 when none is inside). For tests and reports.
double CalcPenetrationDepth(const std::vector<Eigen::Vector3d>& points_O, const Eigen::Isometry3d& X_WO,
                            const std::vector<StationaryObject>& stationary);

/// Kang §6.5.2 Version 2 tracking of `moved` through one manipulation phase: X_WO_tracker[j] and
/// images[j] belong to frame first_frame + j. Throws InputError when the two lists differ in size or
/// are empty ("tracking: expected one range image per frame, got 3 for 5 frames"), or an image is
/// invalid (ValidateRangeImage, naming "tracking: frame <f>"). A frame whose image has no valid
/// pixel, or too few near the object, keeps the tracker pose and gets a warning.
TrackingResult TrackObject(const TriangleMesh& moved, const std::vector<Eigen::Isometry3d>& X_WO_tracker,
                           int first_frame, const std::vector<RangeImage>& images,
                           const std::vector<StationaryObject>& stationary, const TrackingParams& params = {});

/// Kang §6.3.1 Pass 2 hook: given the demonstration, the grasp frame, the object model and its pose,
/// returns the adjusted hand pose X_WH at the grasp frame (core/hand_pose_adjustment.h supplies it;
/// an empty function keeps the recorded pose).
using HandAdjustmentFn = std::function<Eigen::Isometry3d(const Demonstration& demo, int grasp_frame,
                                                         const TriangleMesh& object, const Eigen::Isometry3d& X_WO)>;

struct Version1Params {
  LocalizationParams localization;       // Pass 1 (before image), full 3DTM with starts and flip
  LocalizationParams refinement = [] {   // Pass 3 (after image), from the carried pose
    LocalizationParams p;
    p.orthogonal_starts = false;
    return p;
  }();
  /// Elevation-map grid over the workspace (world xy, m) and the height change that counts.
  Eigen::Vector2d xy_min = Eigen::Vector2d(0.0, -0.5);
  Eigen::Vector2d xy_max = Eigen::Vector2d(1.0, 0.5);
  double cell = 0.005;
  double change_threshold = 0.01;
  HandReference reference = HandReference::kPalm;
};

struct Version1Result {
  ElevationChange change;                 // Pass 1, the before/after difference
  LocalizationResult before;              // Pass 1, object pose before the task
  int grasp_frame = 0, ungrasp_frame = 0;
  /// Pass 2: hand correction in the hand frame, X_WH_adjusted = X_WH · X_HH' (identity without a hook).
  Eigen::Isometry3d X_HH_correction = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_WH_adjusted;  // Pass 3: every frame's hand pose, corrected
  ManipulationMotion motion;              // Pass 3: object motion through the manipulation phase
  Eigen::Isometry3d X_WO_after_gross = Eigen::Isometry3d::Identity();
  LocalizationResult after;               // Pass 3: refined after-task pose
  std::vector<std::string> warnings;
};

/// Kang §6.3.1 3-pass analysis of a 1-task (its first subtask). Throws InputError when the
/// segmentation is empty ("version 1 analysis: no manipulation phase"), no elevation change is found
/// where the object was ("… no object removed between the before and after images"), or from the
/// range images / localisation / object motion.
Version1Result AnalyzeVersion1Task(const Demonstration& demo, const MotionProfiles& profiles,
                                   const Segmentation& segmentation, const std::string& object_id,
                                   const TriangleMesh& mesh, const RangeImage& before, const RangeImage& after,
                                   const Version1Params& params = {}, const HandAdjustmentFn& pass2 = {});

}  // namespace pbd
