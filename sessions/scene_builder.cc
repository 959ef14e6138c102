#include "sessions/scene_builder.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/hand_model.h"
#include "io/mesh_io.h"
#include "io/model_reference.h"

namespace pbd {
namespace {

struct Plane {
  Eigen::Vector3d n;  // outward unit normal
  double d = 0;       // n · p = d on the plane
};

}  // namespace

std::vector<LoadedObject> LoadSceneObjects(const Demonstration& demo, const std::filesystem::path& base_dir) {
  std::vector<LoadedObject> out;
  for (const DemoObject& object : demo.objects) {
    LoadedObject loaded;
    loaded.id = object.id;
    if (object.model.empty()) {  // position-only (e.g. a tracked handle): drawn as a marker
      out.push_back(std::move(loaded));
      continue;
    }
    loaded.mesh = LoadMesh(ResolveModelReference(base_dir, object.model));
    if (!loaded.mesh.texture_path.empty()) {
      try {
        loaded.texture = std::make_shared<const render::Image>(render::LoadImageFile(loaded.mesh.texture_path));
      } catch (const InputError& e) {
        throw InputError("object '" + object.id + "': texture: " + e.what());
      }
    }
    out.push_back(std::move(loaded));
  }
  return out;
}

render::Rgba DigitColor(Finger finger) {
  switch (finger) {
    case Finger::kPalm: return {0.35f, 0.35f, 0.38f, 1.0f};
    case Finger::kThumb: return {0.84f, 0.19f, 0.16f, 1.0f};
    case Finger::kIndex: return {0.96f, 0.55f, 0.10f, 1.0f};
    case Finger::kMiddle: return {0.20f, 0.63f, 0.24f, 1.0f};
    case Finger::kRing: return {0.16f, 0.45f, 0.78f, 1.0f};
    case Finger::kLittle: return {0.58f, 0.38f, 0.75f, 1.0f};
  }
  return {0.5f, 0.5f, 0.5f, 1.0f};
}

render::SceneMesh MakeConvexHullMesh(const std::vector<Eigen::Vector3d>& input, const std::string& name) {
  if (input.size() < 4 || input.size() > 64) {
    throw InputError("convex hull '" + name + "': expected 4 to 64 points, got " + std::to_string(input.size()));
  }
  std::vector<Eigen::Vector3d> p;
  for (const Eigen::Vector3d& q : input) {
    if (!q.allFinite()) throw InputError("convex hull '" + name + "': expected finite points");
    if (std::find(p.begin(), p.end(), q) == p.end()) p.push_back(q);
  }
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& q : p) box.extend(q);
  const double eps = 1e-9 * std::max(box.diagonal().norm(), 1e-12);
  // Every plane through three points with all points on one side is a hull face plane.
  std::vector<Plane> planes;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (p[j] - p[i]).cross(p[k] - p[i]);
        if (normal.norm() <= eps * eps) continue;
        normal.normalize();
        double d = normal.dot(p[i]);
        int above = 0, below = 0;
        for (const Eigen::Vector3d& q : p) {
          const double s = normal.dot(q) - d;
          above += s > eps;
          below += s < -eps;
        }
        if (above > 0 && below > 0) continue;
        if (above > 0) normal = -normal, d = -d;
        const bool known = std::any_of(planes.begin(), planes.end(), [&](const Plane& pl) {
          return (pl.n - normal).norm() < 1e-7 && std::abs(pl.d - d) < 1e3 * eps;
        });
        if (!known) planes.push_back({normal, d});
      }
    }
  }
  if (planes.size() < 4) throw InputError("convex hull '" + name + "': expected points spanning a volume, got a flat set");
  render::SceneMesh mesh;
  mesh.name = name;
  for (const Eigen::Vector3d& q : p) mesh.vertices.push_back(q.cast<float>());
  for (const Plane& pl : planes) {
    std::vector<int> on;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(pl.n.dot(p[i]) - pl.d) <= 1e3 * eps) on.push_back(static_cast<int>(i));
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int i : on) c += p[i];
    c /= static_cast<double>(on.size());
    const Eigen::Vector3d u = pl.n.unitOrthogonal();
    const Eigen::Vector3d v = pl.n.cross(u);
    std::sort(on.begin(), on.end(), [&](int a, int b) {
      return std::atan2(v.dot(p[a] - c), u.dot(p[a] - c)) < std::atan2(v.dot(p[b] - c), u.dot(p[b] - c));
    });
    for (std::size_t t = 1; t + 1 < on.size(); ++t) mesh.triangles.emplace_back(on[0], on[t], on[t + 1]);
  }
  return mesh;
}

int FindNearestFrame(const Demonstration& demo, double t) {
  if (demo.frames.empty()) throw InputError("demonstration '" + demo.name + "': expected at least one frame, got none");
  int best = 0;
  for (int i = 1; i < static_cast<int>(demo.frames.size()); ++i) {
    if (std::abs(demo.frames[i].t - t) < std::abs(demo.frames[best].t - t)) best = i;
  }
  return best;
}

render::Scene MakeHandObjectScene(const Demonstration& demo, int frame, const std::vector<LoadedObject>& objects,
                                  const HandObjectSceneOptions& options) {
  const int count = static_cast<int>(demo.frames.size());
  if (frame < 0 || frame >= count) {
    throw InputError("demonstration '" + demo.name + "': frame " + std::to_string(frame) + ": expected 0.." +
                     std::to_string(count - 1));
  }
  const Frame& f = demo.frames[frame];
  const HandModel model = HandModel::Make(demo.hand);
  const HandPose pose = model.CalcForwardKinematics(f.q);
  const Eigen::Isometry3d& X_WH = f.X_WH;
  render::Scene scene;
  for (const PosedSegment& s : pose.segments) {
    render::SceneCapsule c;
    c.p_WA = X_WH * s.p_HA;
    c.p_WB = X_WH * s.p_HB;
    c.radius = s.radius;
    c.color = options.skin;
    scene.capsules.push_back(c);
  }
  for (std::size_t i = 0; i < pose.palm.size(); ++i) {
    render::SceneMesh piece = MakeConvexHullMesh(pose.palm[i].p_HV, "palm piece " + std::to_string(i));
    piece.X_WM = X_WH;
    piece.color = options.palm;
    scene.meshes.push_back(std::move(piece));
  }
  if (options.fingertips) {
    for (int d = 0; d < kNumDigits; ++d) {
      scene.points.push_back({X_WH * pose.p_HF[d], options.fingertip_radius, DigitColor(static_cast<Finger>(d + 1))});
    }
  }
  for (const LoadedObject& object : objects) {
    std::optional<Eigen::Isometry3d> X_WO;
    for (const ObjectPose& op : f.objects) {
      if (op.object_id == object.id) X_WO = op.X_WO;
    }
    if (!X_WO) {
      for (const DemoObject& d : demo.objects) {
        if (d.id == object.id) X_WO = d.X_WO_before ? d.X_WO_before : d.X_WO_after;
      }
    }
    if (!X_WO) continue;
    if (object.mesh.triangles.empty()) {
      scene.points.push_back({X_WO->translation(), options.marker_radius, options.object_color});
      continue;
    }
    render::SceneMesh m = MakeSceneMesh(object.mesh, object.id, *X_WO, options.object_color);
    if (object.texture != nullptr && !object.mesh.uvs.empty()) {
      m.texture = object.texture;
      for (const Eigen::Vector2d& uv : object.mesh.uvs) m.uvs.push_back(uv.cast<float>());
    }
    scene.meshes.push_back(std::move(m));
  }
  return scene;
}

render::SceneMesh MakeSceneMesh(const TriangleMesh& mesh, const std::string& name, const Eigen::Isometry3d& X_WM,
                                const render::Rgba& color) {
  render::SceneMesh m;
  m.name = name;
  m.X_WM = X_WM;
  m.color = color;
  m.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) m.vertices.push_back(v.cast<float>());
  m.triangles = mesh.triangles;
  m.normals.reserve(mesh.normals.size());
  for (const Eigen::Vector3d& nv : mesh.normals) m.normals.push_back(nv.cast<float>());
  return m;
}

}  // namespace pbd
