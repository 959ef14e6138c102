#pragma once
// Draws scenes with the requested renderer, falling back to the Embree ray tracer when EGL cannot
// start (docs/rendering.md "Fallback"); shared by the review report and the translator's views.

#include <memory>
#include <string>

#include "render/camera.h"
#include "render/image.h"
#include "render/panels.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace pbd {

class SceneDrawer {
 public:
  /// `scale` multiplies every requested image size (≥ 1).
  SceneDrawer(render::RendererKind kind, int scale) : kind_(kind), scale_(scale) {}

  /// The scene through `camera` at width × height (× scale) pixels. The renderer starts on first
  /// use; EGL failing to start switches to Embree (fallback_reason() says why).
  render::Image Draw(const render::Scene& scene, const render::Camera& camera, int width, int height);
  const std::string& fallback_reason() const { return fallback_reason_; }

  /// Draw(), then the scene's labels and `legend` over it (render::PanelRenderer::AnnotateView, at
  /// this drawer's scale). The panel renderer starts on first use; when it cannot start (no EGL)
  /// the view is returned as drawn and annotation_note() says why.
  render::Image DrawAnnotated(const render::Scene& scene, const render::Camera& camera, int width, int height,
                              const render::ViewLegend& legend);
  const std::string& annotation_note() const { return annotation_note_; }

 private:
  render::RendererKind kind_;
  int scale_;
  std::unique_ptr<render::Renderer> renderer_;
  std::string fallback_reason_;
  std::unique_ptr<render::PanelRenderer> panels_;
  bool panels_tried_ = false;
  std::string annotation_note_;
};

/// A camera framing every piece of `scene` from `preset`.
render::Camera FrameOn(const render::Scene& scene, render::CameraPreset preset, double aspect, double margin);

/// `left` and `right` side by side (heights equalised by padding with the background colour of
/// the left image's corner).
render::Image JoinSideBySide(const render::Image& left, const render::Image& right);

/// `top` above `bottom` (widths equalised by padding with the background colour of the top
/// image's corner; an empty image gives the other).
render::Image JoinAbove(const render::Image& top, const render::Image& bottom);

}  // namespace pbd
