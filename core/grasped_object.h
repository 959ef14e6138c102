#pragma once
// Which object is grasped (Kang §6.5.1): at each grasp frame the smallest distance from the
// fingertip polygon centroid to each object's surface (closest point on its mesh) is computed; the
// object whose distance is least is the grasped one, and only it moves in the manipulation that
// follows.
#include <string>
#include <vector>
#include <Eigen/Geometry>
#include "core/demonstration.h"
#include "core/mesh.h"
#include "core/motion_profiles.h"
#include "core/segmentation.h"

namespace pbd {

struct GraspedObject {
  int subtask = 1;
  int grasp_frame = 0;
  int object = -1;                 // index into demo.objects
  std::string object_id;
  double distance = 0;             // m, centroid to the nearest surface point of that object
  double margin = 0;               // m, next-nearest object's distance − this (inf when alone)
  std::vector<double> distances;   // m, per demo.objects entry
};

/// Kang §6.5.1 at one grasp frame: p_WC the fingertip polygon centroid, poses[i] the pose of
/// meshes[i] at that frame. Throws InputError when there is no object, the sizes differ, or a mesh
/// or pose is bad (from RayCastScene::AddObject).
GraspedObject FindNearestObject(const Eigen::Vector3d& p_WC, const std::vector<TriangleMesh>& meshes,
                                const std::vector<Eigen::Isometry3d>& poses, const std::vector<std::string>& ids);

/// For every subtask of `segmentation`: the grasped object at its grasp frame, with the objects'
/// poses from the demonstration at that frame (FindObjectPose; an object moved by an earlier
/// subtask is taken where that subtask's `moved_poses` left it, when given: moved_poses[i] is the
/// pose of demo.objects[i] at each frame, e.g. CalcObjectTrajectories). meshes[i] is the model of
/// demo.objects[i]. Throws InputError "task analysis: no objects in the scene", "… expected N
/// meshes (one per object), got M", or a grasp frame outside profiles.p_WC.
std::vector<GraspedObject> FindGraspedObjects(const Demonstration& demo, const MotionProfiles& profiles,
                                              const Segmentation& segmentation,
                                              const std::vector<TriangleMesh>& meshes,
                                              const std::vector<std::vector<Eigen::Isometry3d>>* moved_poses = nullptr);

}  // namespace pbd
