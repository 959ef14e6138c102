#include "sessions/scene_drawer.h"

#include <algorithm>
#include <cstring>

namespace pbd {

render::Image SceneDrawer::Draw(const render::Scene& scene, const render::Camera& camera, int width, int height) {
  render::RenderOptions o;
  o.width = width * scale_;
  o.height = height * scale_;
  if (renderer_ == nullptr) {
    try {
      renderer_ = render::Renderer::Make(kind_);
    } catch (const render::RendererUnavailable& e) {
      if (kind_ != render::RendererKind::kEgl) throw;
      fallback_reason_ = e.what();
      renderer_ = render::Renderer::Make(render::RendererKind::kEmbree);
    }
  }
  return renderer_->Render(scene, camera, o);
}

render::Image SceneDrawer::DrawAnnotated(const render::Scene& scene, const render::Camera& camera, int width, int height,
                                         const render::ViewLegend& legend) {
  render::Image view = Draw(scene, camera, width, height);
  if (scene.labels.empty() && legend.title.empty() && legend.entries.empty()) return view;
  if (!panels_tried_) {
    panels_tried_ = true;
    try {
      panels_ = render::PanelRenderer::Make();
    } catch (const render::RendererUnavailable& e) {
      annotation_note_ = std::string("legends and labels not drawn: ") + e.what();
    }
  }
  if (panels_ == nullptr) return view;
  render::ViewAnnotationData data;
  data.legend = legend;
  data.labels = scene.labels;
  data.camera = camera;
  if (data.legend.corner == render::LegendCorner::kAuto) {
    // What the legend should not hide: each mesh sampled (up to ~4,000 vertices and as many
    // triangle centroids), the capsules, points and lines.
    for (const render::SceneMesh& m : scene.meshes) {
      const std::size_t step = std::max<std::size_t>(1, m.vertices.size() / 4000);
      for (std::size_t i = 0; i < m.vertices.size(); i += step) data.keep_clear.push_back(m.X_WM * m.vertices[i].cast<double>());
      const std::size_t tstep = std::max<std::size_t>(1, m.triangles.size() / 4000);
      for (std::size_t i = 0; i < m.triangles.size(); i += tstep) {
        const Eigen::Vector3i& t = m.triangles[i];
        const Eigen::Vector3f centroid = (m.vertices[t.x()] + m.vertices[t.y()] + m.vertices[t.z()]) / 3.0f;
        data.keep_clear.push_back(m.X_WM * centroid.cast<double>());
      }
    }
    for (const render::SceneCapsule& c : scene.capsules) {
      for (int k = 0; k <= 4; ++k) data.keep_clear.push_back(c.p_WA + (k / 4.0) * (c.p_WB - c.p_WA));
    }
    for (const render::ScenePoint& p : scene.points) data.keep_clear.push_back(p.p_W);
    for (const render::SceneLine& l : scene.lines) {
      for (int k = 0; k <= 4; ++k) data.keep_clear.push_back(l.p_WA + (k / 4.0) * (l.p_WB - l.p_WA));
    }
  }
  return panels_->AnnotateView(view, data, scale_);
}

render::Camera FrameOn(const render::Scene& scene, render::CameraPreset preset, double aspect, double margin) {
  return render::MakeFramingCamera(render::CalcSceneBounds(scene), preset, aspect, margin);
}

render::Image JoinSideBySide(const render::Image& left, const render::Image& right) {
  const int h = std::max(left.height, right.height);
  const std::uint8_t* bg = left.empty() ? nullptr : left.at(0, 0);
  render::Image out = render::Image::Make(left.width + right.width, h, bg ? bg[0] : 255, bg ? bg[1] : 255, bg ? bg[2] : 255);
  for (int y = 0; y < left.height; ++y) std::memcpy(out.at(0, y), left.at(0, y), 3 * static_cast<std::size_t>(left.width));
  for (int y = 0; y < right.height; ++y) {
    std::memcpy(out.at(left.width, y), right.at(0, y), 3 * static_cast<std::size_t>(right.width));
  }
  return out;
}

render::Image JoinAbove(const render::Image& top, const render::Image& bottom) {
  if (top.empty()) return bottom;
  if (bottom.empty()) return top;
  const int w = std::max(top.width, bottom.width);
  const std::uint8_t* bg = top.at(0, 0);
  render::Image out = render::Image::Make(w, top.height + bottom.height, bg[0], bg[1], bg[2]);
  for (int y = 0; y < top.height; ++y) std::memcpy(out.at(0, y), top.at(0, y), 3 * static_cast<std::size_t>(top.width));
  for (int y = 0; y < bottom.height; ++y) {
    std::memcpy(out.at(0, top.height + y), bottom.at(0, y), 3 * static_cast<std::size_t>(bottom.width));
  }
  return out;
}

}  // namespace pbd
