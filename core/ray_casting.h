#pragma once
// Ray casting and closest-point queries over a scene of object meshes at poses (Embree 3, kept
// private: no Embree type appears here). Used for simulated range images (Kang §3.1–3.2), for the
// distance from a point to an object (§6.5.1, the grasped object) and for the inside tests of the
// collision avoidance of §6.5.2. Frames: W world, O each object's own frame (the mesh's).
//
// Thread safety: const queries may run concurrently; mutators (AddObject, SetPose, SetEnabled)
// rebuild the top-level scene at once and must not overlap any query.
#include <limits>
#include <memory>
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "core/mesh.h"

namespace pbd {

/// The first surface a ray meets.
struct RayHit {
  double distance = std::numeric_limits<double>::infinity();  // m along the unit direction; inf: miss
  int object = -1;                                  // index from AddObject; -1: miss
  int triangle = -1;                                // triangle of that object's mesh
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();    // unit face normal (winding), in W
  bool hit() const { return object >= 0; }
};

/// One ray of a batch: origin and unit direction in W (single precision, as Embree casts).
struct RayQuery {
  Eigen::Vector3f origin_W = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction_W = Eigen::Vector3f::UnitZ();
  float t_max = std::numeric_limits<float>::infinity();
};

/// Result of one batch ray: distance (inf when missed), object (-1 when missed), triangle and the
/// cosine between the ray and the surface's face normal (−1 head-on, 0 grazing).
struct RayBatchHit {
  float distance = std::numeric_limits<float>::infinity();
  int object = -1;
  int triangle = -1;
  float cos_incidence = 0;
};

/// Nearest point of one object's surface to a query point.
struct ClosestPoint {
  double distance = std::numeric_limits<double>::infinity();  // m; inf when none within the limit
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();    // the nearest surface point, W
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();    // unit face normal of its triangle, W
  int triangle = -1;
  bool found() const { return triangle >= 0; }
};

class RayCastScene {
 public:
  RayCastScene();
  ~RayCastScene();
  RayCastScene(RayCastScene&&) noexcept;
  RayCastScene& operator=(RayCastScene&&) noexcept;
  RayCastScene(const RayCastScene&) = delete;
  RayCastScene& operator=(const RayCastScene&) = delete;

  /// Adds `mesh` (frame O, m) at pose X_WO, enabled; returns its index (0, 1, ...). `name` is used in
  /// messages. Throws InputError from ValidateMesh(mesh, name) for a bad mesh and InputError
  /// "<name>: pose: expected a finite rigid transform" for a bad pose.
  int AddObject(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO, const std::string& name);
  int num_objects() const;
  const std::string& name(int object) const;
  const TriangleMesh& mesh(int object) const;
  /// Moves an object. Throws InputError for an index out of range or a pose that is not rigid.
  void SetPose(int object, const Eigen::Isometry3d& X_WO);
  const Eigen::Isometry3d& pose(int object) const;
  /// A disabled object is invisible to rays (closest-point and inside queries still answer).
  void SetEnabled(int object, bool enabled);
  bool enabled(int object) const;

  /// The first enabled surface along p_W + t d_W, 0 < t ≤ t_max (d_W need not be unit: it is
  /// normalised; a zero direction misses).
  RayHit CastRay(const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W,
                 double t_max = std::numeric_limits<double>::infinity()) const;
  /// Casts a batch (Embree stream mode); `hits` is resized to rays.size().
  void CastRays(const std::vector<RayQuery>& rays, std::vector<RayBatchHit>* hits) const;
  /// Occlusion only (faster): occluded[i] is 1 when any enabled surface lies on ray i within
  /// 0 < t ≤ t_max; resized to rays.size().
  void CastOcclusionRays(const std::vector<RayQuery>& rays, std::vector<char>* occluded) const;
  /// Kang §6.5.1 distance from a point to an object's mesh: the nearest surface point of `object`
  /// (enabled or not) to p_W within max_distance (m). Throws InputError for a bad index.
  ClosestPoint FindClosestPoint(int object, const Eigen::Vector3d& p_W,
                                double max_distance = std::numeric_limits<double>::infinity()) const;
  /// Whether p_W is inside the object's closed mesh (crossing parity along a fixed skewed ray).
  /// Meaningless for an open mesh. Throws InputError for a bad index.
  bool IsInside(int object, const Eigen::Vector3d& p_W) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pbd
