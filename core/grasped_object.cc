#include "core/grasped_object.h"

#include <limits>

#include "core/error.h"
#include "core/object_motion.h"
#include "core/ray_casting.h"

namespace pbd {

GraspedObject FindNearestObject(const Eigen::Vector3d& p_WC, const std::vector<TriangleMesh>& meshes,
                                const std::vector<Eigen::Isometry3d>& poses, const std::vector<std::string>& ids) {
  if (meshes.empty()) throw InputError("task analysis: no objects in the scene");
  if (poses.size() != meshes.size() || ids.size() != meshes.size()) {
    throw InputError("task analysis: expected one pose and id per mesh, got " + std::to_string(meshes.size()) +
                     " meshes, " + std::to_string(poses.size()) + " poses, " + std::to_string(ids.size()) + " ids");
  }
  if (!p_WC.allFinite()) throw InputError("task analysis: fingertip polygon centroid: expected finite coordinates");
  RayCastScene scene;
  for (size_t i = 0; i < meshes.size(); ++i) scene.AddObject(meshes[i], poses[i], "object '" + ids[i] + "'");
  GraspedObject g;
  double second = std::numeric_limits<double>::infinity();
  g.distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < scene.num_objects(); ++i) {
    // Kang §6.5.1: the smallest distance of each object to the fingertip polygon centroid.
    const double d = scene.FindClosestPoint(i, p_WC).distance;
    g.distances.push_back(d);
    if (d < g.distance) {
      second = g.distance;
      g.distance = d;
      g.object = i;
    } else if (d < second) {
      second = d;
    }
  }
  g.object_id = ids[static_cast<size_t>(g.object)];
  g.margin = second - g.distance;
  return g;
}

std::vector<GraspedObject> FindGraspedObjects(const Demonstration& demo, const MotionProfiles& profiles,
                                              const Segmentation& segmentation,
                                              const std::vector<TriangleMesh>& meshes,
                                              const std::vector<std::vector<Eigen::Isometry3d>>* moved_poses) {
  if (demo.objects.empty()) throw InputError("task analysis: no objects in the scene");
  if (meshes.size() != demo.objects.size()) {
    throw InputError("task analysis: expected " + std::to_string(demo.objects.size()) +
                     " meshes (one per object), got " + std::to_string(meshes.size()));
  }
  std::vector<std::string> ids;
  for (const DemoObject& o : demo.objects) ids.push_back(o.id);
  std::vector<GraspedObject> out;
  for (size_t s = 0; s < segmentation.subtasks.size(); ++s) {
    const int g = segmentation.subtasks[s].grasp;
    if (g < 0 || g >= static_cast<int>(profiles.p_WC.size())) {
      throw InputError("task analysis: subtask " + std::to_string(s + 1) + ": grasp frame " + std::to_string(g) +
                       ": expected inside the " + std::to_string(profiles.p_WC.size()) + " profile frames");
    }
    std::vector<Eigen::Isometry3d> poses;
    for (size_t i = 0; i < demo.objects.size(); ++i) {
      if (moved_poses != nullptr && i < moved_poses->size() && g < static_cast<int>((*moved_poses)[i].size())) {
        poses.push_back((*moved_poses)[i][static_cast<size_t>(g)]);
      } else {
        poses.push_back(FindObjectPose(demo, demo.objects[i].id, g));
      }
    }
    GraspedObject r = FindNearestObject(profiles.p_WC[static_cast<size_t>(g)], meshes, poses, ids);
    r.subtask = static_cast<int>(s) + 1;
    r.grasp_frame = g;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace pbd
