#include "sessions/robot_scene.h"

#include "core/error.h"
#include "core/primitive_shapes.h"
#include "sessions/scene_builder.h"

namespace pbd {
namespace {

// The primitive shapes stand on z = 0 (core/primitive_shapes.h); robot geometry is centred on G.
TriangleMesh Centred(TriangleMesh mesh) {
  const MeshBounds b = CalcMeshBounds(mesh);
  const double dz = 0.5 * (b.min.z() + b.max.z());
  for (Eigen::Vector3d& v : mesh.vertices) v.z() -= dz;
  return mesh;
}

}  // namespace

RobotSceneModel::RobotSceneModel(const RobotModel& model, const render::Rgba& color, bool use_model_colors)
    : num_links_(model.links().size()) {
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const RobotLink& link = model.links()[l];
    const std::vector<RobotGeometry>& geoms = link.visuals.empty() ? link.collisions : link.visuals;
    for (const RobotGeometry& g : geoms) {
      Piece piece;
      piece.link = static_cast<int>(l);
      piece.X_LG = g.X_LG;
      render::Rgba rgba = color;
      if (use_model_colors) {
        rgba = {static_cast<float>(g.rgb.x()), static_cast<float>(g.rgb.y()), static_cast<float>(g.rgb.z()), color[3]};
      }
      const std::string name = link.name + " " + RobotShapeName(g.shape);
      const bool sized = g.shape == RobotShape::kMesh || (g.shape == RobotShape::kBox ? g.size.minCoeff() > 0 : g.size.x() > 0);
      if (!sized) continue;
      switch (g.shape) {
        case RobotShape::kBox:
          piece.mesh = MakeSceneMesh(Centred(MakeBox(g.size.x(), g.size.y(), g.size.z())), name, Eigen::Isometry3d::Identity(), rgba);
          break;
        case RobotShape::kSphere:
          piece.mesh = MakeSceneMesh(Centred(MakeSphere(g.size.x(), 24, 12)), name, Eigen::Isometry3d::Identity(), rgba);
          break;
        case RobotShape::kCylinder:
          if (!(g.size.y() > 0)) continue;
          piece.mesh = MakeSceneMesh(Centred(MakeCylinder(g.size.x(), g.size.y(), 32)), name,
                                     Eigen::Isometry3d::Identity(), rgba);
          break;
        case RobotShape::kCapsule:
          piece.capsule = true;
          piece.radius = g.size.x();
          piece.half_length = 0.5 * g.size.y();
          piece.mesh.color = rgba;
          break;
        case RobotShape::kMesh:
          if (g.mesh == nullptr) continue;
          piece.mesh = MakeSceneMesh(*g.mesh, name, Eigen::Isometry3d::Identity(), rgba);
          break;
      }
      pieces_.push_back(std::move(piece));
    }
  }
}

void RobotSceneModel::AddToScene(const std::vector<Eigen::Isometry3d>& X_WL, render::Scene* scene) const {
  PBD_DEMAND(X_WL.size() == num_links_);
  for (const Piece& piece : pieces_) {
    const Eigen::Isometry3d X_WG = X_WL[static_cast<std::size_t>(piece.link)] * piece.X_LG;
    if (piece.capsule) {
      render::SceneCapsule c;
      c.p_WA = X_WG * Eigen::Vector3d(0, 0, -piece.half_length);
      c.p_WB = X_WG * Eigen::Vector3d(0, 0, piece.half_length);
      c.radius = piece.radius;
      c.color = piece.mesh.color;
      scene->capsules.push_back(c);
      continue;
    }
    render::SceneMesh m = piece.mesh;
    m.X_WM = X_WG;
    scene->meshes.push_back(std::move(m));
  }
}

}  // namespace pbd
