#pragma once
// Fills flat render scenes from a demonstration (docs/design.md: sessions fills scenes from
// results; render never sees analysis types). docs/rendering.md "Hand and object scenes".

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/demonstration.h"
#include "core/mesh.h"
#include "render/image.h"
#include "render/scene.h"

namespace pbd {

/// An object model as loaded for drawing: its mesh in the object frame O and its texture image
/// (null when the mesh has none).
struct LoadedObject {
  std::string id;
  TriangleMesh mesh;
  std::shared_ptr<const render::Image> texture;
};

/// Loads every object of `demo` (models resolved against `base_dir`, the recording's folder, else
/// the installed assets; io/model_reference.h) with its texture. An object without a model (a
/// position-only track) gets an empty mesh and is drawn as a marker. Throws InputError naming the
/// object when a model or texture cannot be found or read.
std::vector<LoadedObject> LoadSceneObjects(const Demonstration& demo, const std::filesystem::path& base_dir);

struct HandObjectSceneOptions {
  render::Rgba skin{0.92f, 0.74f, 0.62f, 1.0f};         // finger capsules
  render::Rgba palm{0.90f, 0.71f, 0.59f, 1.0f};         // palm pieces
  render::Rgba object_color{0.58f, 0.70f, 0.86f, 1.0f};  // untextured objects
  bool fingertips = true;                               // a small sphere at each fingertip p_HF
  double fingertip_radius = 0.0045;                     // m
  double marker_radius = 0.01;                          // m, objects without a model (position only)
};

/// The colour of a digit's markers (thesis finger number 1 thumb .. 5 little), shared by every view.
render::Rgba DigitColor(Finger finger);

/// The hand at frame `frame` of `demo` (capsule segments from HandModel::CalcForwardKinematics
/// posed by the frame's X_WH, the palm's convex pieces as meshes, fingertips as points) and each
/// object of `objects` at its pose in that frame: the frame's tracked pose, else the
/// demonstration's pose before the task, else after it; an object with none is left out.
/// Throws InputError for a frame index out of range or an invalid hand model.
render::Scene MakeHandObjectScene(const Demonstration& demo, int frame, const std::vector<LoadedObject>& objects,
                                  const HandObjectSceneOptions& options = {});

/// The convex hull of a small point set (≤ 64 points; palm pieces) as a closed mesh with
/// outward, counter-clockwise triangles; coplanar hull faces are fan-triangulated polygons.
/// Throws InputError for fewer than 4 points, more than 64, a non-finite point, or points that
/// span no volume.
render::SceneMesh MakeConvexHullMesh(const std::vector<Eigen::Vector3d>& points, const std::string& name);

/// `mesh` (frame M, m) as a scene mesh placed at X_WM: vertices and normals as floats; untextured.
render::SceneMesh MakeSceneMesh(const TriangleMesh& mesh, const std::string& name, const Eigen::Isometry3d& X_WM,
                                const render::Rgba& color);

/// The frame whose time is nearest `t` (s); ties go to the earlier frame. Throws InputError for
/// a demonstration without frames.
int FindNearestFrame(const Demonstration& demo, double t);

}  // namespace pbd
