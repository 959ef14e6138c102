#pragma once
// Draws a posed robot (arm, hand or gripper) into a render scene: each link's visual geometry —
// boxes, spheres and cylinders tessellated once, capsules as scene capsules, meshes as loaded — at
// the link poses of RobotModel::CalcLinkPoses (docs/rendering.md "Robots").

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/robot_model.h"
#include "render/scene.h"

namespace pbd {

/// The scene pieces of one model, built once and re-posed per frame.
class RobotSceneModel {
 public:
  /// Tessellates every visual of `model` (the collision geometry for links without visuals).
  /// `color` tints every piece (alpha included); when `use_model_colors`, each piece takes its
  /// geometry's rgb with the tint's alpha.
  RobotSceneModel(const RobotModel& model, const render::Rgba& color, bool use_model_colors = true);

  /// Appends the robot at link poses X_WL (indexed like model.links()) to `scene`. PBD_DEMAND:
  /// one pose per link.
  void AddToScene(const std::vector<Eigen::Isometry3d>& X_WL, render::Scene* scene) const;

 private:
  struct Piece {
    int link = 0;
    Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
    render::SceneMesh mesh;       // for meshes and tessellated primitives (X_WM set per frame)
    bool capsule = false;
    double radius = 0, half_length = 0;
  };
  std::vector<Piece> pieces_;
  std::size_t num_links_ = 0;
};

}  // namespace pbd
