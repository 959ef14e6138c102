#pragma once
// The process's one surfaceless EGL display, shared by the 3-D renderer (egl_renderer.cc) and the
// Dear ImGui panels (panels.cc). Internal to the render layer.

#include <EGL/egl.h>

#include <string>

namespace pbd::render {

/// The surfaceless Mesa display, initialised on first use and never terminated (eglTerminate
/// unloads Mesa's driver, whose remaining allocations LeakSanitizer then reports from an unmapped
/// module; re-initialising costs ~80 ms). Thread-safe. Throws RendererUnavailable.
EGLDisplay GetSurfacelessDisplay();

/// Throws RendererUnavailable "EGL: <what> (<eglGetError()'s name>) on the surfaceless platform".
[[noreturn]] void ThrowEglError(const std::string& what);

}  // namespace pbd::render
