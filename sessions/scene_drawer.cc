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
