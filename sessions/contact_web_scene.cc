#include "sessions/contact_web_scene.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/units.h"
#include "sessions/view_legends.h"

namespace pbd {

render::Rgba VirtualFingerColor(int vf) {
  switch (vf) {
    case 0: return {0.85f, 0.18f, 0.15f, 1.0f};
    case 1: return {0.13f, 0.42f, 0.85f, 1.0f};
    case 2: return {0.16f, 0.62f, 0.27f, 1.0f};
    default: return {0.45f, 0.45f, 0.48f, 1.0f};
  }
}

int FindVirtualFinger(const VirtualFingerConfiguration& best, int finger) {
  for (size_t k = 0; k < best.vfs.size(); ++k) {
    const std::vector<int>& f = best.vfs[k].fingers;
    if (std::find(f.begin(), f.end(), finger) != f.end()) return static_cast<int>(k);
  }
  return -1;
}

render::Camera MakeContactWebCamera(const render::Scene& scene, const GraspRecognition& grasp, double aspect,
                                    double margin) {
  const Eigen::AlignedBox3d bounds = render::CalcSceneBounds(scene);
  const Eigen::Vector3d iso = render::CalcPresetDirection(render::CameraPreset::kIso);
  const double min_cos = std::cos(DegToRad(85.0));
  render::Camera best;
  int best_vfs = -1, best_seen = -1;
  // Turns 0, +30°, −30°, +60°, ... 180°: the first of equals is the smallest turn.
  for (int i = 0; i < 12; ++i) {
    const int k = (i + 1) / 2 * (i % 2 == 1 ? 1 : -1);
    const Eigen::Vector3d direction = Eigen::AngleAxisd(DegToRad(30.0 * k), Eigen::Vector3d::UnitZ()) * iso;
    const render::Camera camera = render::MakeFramingCameraFrom(bounds, direction, aspect, margin);
    std::set<int> vfs;
    int seen = 0;
    for (const ContactPoint& c : grasp.contacts) {
      const Eigen::Vector3d to_eye = camera.p_WE - c.p_WQ;
      if (!(to_eye.norm() > 0) || c.n_W.dot(to_eye.normalized()) < min_cos * c.n_W.norm()) continue;
      ++seen;
      vfs.insert(FindVirtualFinger(grasp.best, c.finger));
    }
    const int n_vfs = static_cast<int>(vfs.size());
    if (n_vfs > best_vfs || (n_vfs == best_vfs && seen > best_seen)) {
      best = camera;
      best_vfs = n_vfs;
      best_seen = seen;
    }
  }
  return best;
}

void AddContactWeb(const GraspRecognition& grasp, const ContactWebSceneOptions& options, render::Scene* scene) {
  const render::Rgba& edge_color = kWebEdgeColor;
  const render::Rgba& normal_color = kWebNormalColor;
  // One representative point per finger (its most distal contact) for the web's rim.
  std::vector<const ContactPoint*> rim;
  const ContactPoint* palm = nullptr;
  for (int finger = 0; finger < kNumContactFingers; ++finger) {
    const ContactPoint* distal = nullptr;
    for (const ContactPoint& c : grasp.contacts) {
      if (c.finger != finger) continue;
      if (distal == nullptr || c.segment > distal->segment) distal = &c;
    }
    if (distal == nullptr) continue;
    if (finger == 0) {
      palm = distal;
    } else {
      rim.push_back(distal);
    }
  }
  // Successive fingers joined; with three or more the rim closes back to the first.
  const size_t rim_edges = rim.size() >= 3 ? rim.size() : (rim.size() == 2 ? 1 : 0);
  for (size_t i = 0; i < rim_edges; ++i) {
    scene->lines.push_back({rim[i]->p_WQ, rim[(i + 1) % rim.size()]->p_WQ, options.edge_width_px, edge_color});
  }
  if (palm != nullptr) {
    for (const ContactPoint* r : rim) scene->lines.push_back({palm->p_WQ, r->p_WQ, options.edge_width_px * 0.6f, edge_color});
  }
  for (const ContactPoint& c : grasp.contacts) {
    // The contacts of one finger, proximal to distal, joined too (the intradigital web).
    for (const ContactPoint& d : grasp.contacts) {
      if (d.finger == c.finger && d.segment == c.segment + 1) {
        scene->lines.push_back({c.p_WQ, d.p_WQ, options.edge_width_px * 0.6f, edge_color});
      }
    }
    const int vf = FindVirtualFinger(grasp.best, c.finger);
    scene->points.push_back({c.p_WQ, c.finger == 0 ? options.palm_radius : options.point_radius, VirtualFingerColor(vf)});
    scene->lines.push_back({c.p_WQ, c.p_WQ + options.normal_length * c.n_W.normalized(), 1.5f, normal_color});
  }
}

}  // namespace pbd
