// The EGL/OpenGL backend (docs/rendering.md): Mesa's surfaceless platform, an OpenGL 3.3 core
// context, an off-screen framebuffer with 4× MSAA resolved into a plain one, glReadPixels.
#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "core/error.h"
#include "render/draw_list.h"
#include "render/egl_display.h"

namespace pbd::render {
namespace {

std::string EglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    default: return "EGL error " + std::to_string(e);
  }
}

constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_view_proj;
out vec3 v_pos;
out vec3 v_normal;
out vec2 v_uv;
void main() {
  v_pos = a_pos;
  v_normal = a_normal;
  v_uv = a_uv;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

// The GLSL twin of Shade() in renderer.cc: same constants (substituted below), same formula.
std::string MeshFs() {
  auto v3 = [](const float* c) {
    return "vec3(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
  };
  return std::string(R"(#version 330 core
in vec3 v_pos;
in vec3 v_normal;
in vec2 v_uv;
uniform vec3 u_eye;
uniform mat3 u_R_WC;
uniform vec3 u_color;
uniform int u_lit;
uniform int u_textured;
uniform sampler2D u_tex;
out vec4 frag;
void main() {
  vec3 albedo = u_color;
  if (u_textured == 1) albedo = texture(u_tex, vec2(v_uv.x, 1.0 - v_uv.y)).rgb;
  if (u_lit == 0) { frag = vec4(albedo, 1.0); return; }
  vec3 v = normalize(u_eye - v_pos);
  vec3 ng = cross(dFdx(v_pos), dFdy(v_pos));
  if (dot(ng, v) < 0.0) ng = -ng;
  vec3 n = normalize(v_normal);
  if (dot(n, ng) < 0.0) n = -n;
  vec3 key = normalize(u_R_WC * )") + v3(kKeyLightC) + R"();
  vec3 fill = normalize(u_R_WC * )" + v3(kFillLightC) + R"();
  float up = 0.5 + 0.5 * n.z;
  vec3 ground = )" + v3(kGroundAmbient) + R"(;
  vec3 sky = )" + v3(kSkyAmbient) + R"(;
  vec3 ambient = ground + up * (sky - ground);
  float diffuse = )" + std::to_string(kKeyIntensity) + R"( * max(0.0, dot(n, key)) + )" + std::to_string(kFillIntensity) +
         R"( * max(0.0, dot(n, fill));
  vec3 h = normalize(key + v);
  float spec = )" + std::to_string(kSpecular) + R"( * pow(max(0.0, dot(n, h)), )" + std::to_string(kShininess) + R"();
  frag = vec4(albedo * (ambient + vec3(diffuse)) + vec3(spec), 1.0);
}
)";
}

constexpr const char* kBackgroundVs = R"(#version 330 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
)";

constexpr const char* kBackgroundFs = R"(#version 330 core
uniform vec3 u_top;
uniform vec3 u_bottom;
uniform float u_height;
out vec4 frag;
void main() {
  float t = (u_height - gl_FragCoord.y) / u_height;
  frag = vec4(u_top + t * (u_bottom - u_top), 1.0);
}
)";

constexpr const char* kGroundVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
out vec3 v_pos;
void main() {
  v_pos = a_pos;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

// The GLSL twin of ShadeGrid() in renderer.cc.
std::string GroundFs() {
  auto v3 = [](const float* c) {
    return "vec3(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + ")";
  };
  return std::string(R"(#version 330 core
in vec3 v_pos;
uniform vec3 u_eye;
uniform float u_pixel_angle;
uniform float u_spacing;
uniform vec2 u_centre;
uniform float u_half_extent;
uniform sampler2D u_shadow;
uniform vec2 u_shadow_origin;
uniform float u_shadow_span;
out vec4 frag;
void main() {
  float s = u_spacing;
  float w = length(v_pos - u_eye) * u_pixel_angle;
  float e = u_half_extent;
  float x = v_pos.x;
  float y = v_pos.y;
  float edge = max(abs(x - u_centre.x), abs(y - u_centre.y));
  float fade = (1.0 - smoothstep(0.7 * e, e, edge)) * (1.0 - smoothstep(s / 10.0, s / 3.0, w));
  float dx = abs(x / s - round(x / s)) * s;
  float dy = abs(y / s - round(y / s)) * s;
  float cov = clamp(1.0 - min(dx, dy) / w, 0.0, 1.0);
  float alpha = )") + std::to_string(kGridAlpha) + R"( * cov;
  vec3 color = )" + v3(kGridColor) + R"(;
  float ax = )" + std::to_string(kGridAxisAlpha) + R"( * clamp(1.5 - abs(y) / w, 0.0, 1.0);
  float ay = )" + std::to_string(kGridAxisAlpha) + R"( * clamp(1.5 - abs(x) / w, 0.0, 1.0);
  if (ax > alpha && ax >= ay) { alpha = ax; color = )" + v3(kGridXAxisColor) + R"(; }
  else if (ay > alpha) { alpha = ay; color = )" + v3(kGridYAxisColor) + R"(; }
  alpha *= fade;
  float shadow = )" + std::to_string(kShadowStrength) + R"( * texture(u_shadow, (v_pos.xy - u_shadow_origin) / u_shadow_span).r;
  float a = 1.0 - (1.0 - shadow) * (1.0 - alpha);
  frag = a > 0.0 ? vec4(color * (alpha / a), a) : vec4(0.0);
}
)";
}

GLuint CompileShader(GLenum type, const std::string& source) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    glDeleteShader(shader);
    throw InternalError(std::string("OpenGL: shader compilation failed: ") + log);
  }
  return shader;
}

GLuint LinkProgram(const char* vs, const std::string& fs) {
  const GLuint v = CompileShader(GL_VERTEX_SHADER, vs);
  const GLuint f = CompileShader(GL_FRAGMENT_SHADER, fs);
  const GLuint program = glCreateProgram();
  glAttachShader(program, v);
  glAttachShader(program, f);
  glLinkProgram(program);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    glDeleteProgram(program);
    throw InternalError(std::string("OpenGL: program link failed: ") + log);
  }
  return program;
}

void SetMat4(GLuint program, const char* name, const Eigen::Matrix4d& m) {
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL expects
  glUniformMatrix4fv(glGetUniformLocation(program, name), 1, GL_FALSE, f.data());
}

void SetVec3(GLuint program, const char* name, const Eigen::Vector3f& v) {
  glUniform3f(glGetUniformLocation(program, name), v.x(), v.y(), v.z());
}

class EglRenderer final : public Renderer {
 public:
  EglRenderer() : Renderer(RendererKind::kEgl) {
    display_ = GetSurfacelessDisplay();
    try {
      if (!eglBindAPI(EGL_OPENGL_API)) ThrowEglError("eglBindAPI(EGL_OPENGL_API) failed");
      EGLConfig config = nullptr;
      const char* extensions = eglQueryString(display_, EGL_EXTENSIONS);
      if (extensions == nullptr || std::strstr(extensions, "EGL_KHR_no_config_context") == nullptr) {
        const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
        EGLint count = 0;
        if (!eglChooseConfig(display_, attribs, &config, 1, &count) || count < 1) ThrowEglError("eglChooseConfig found no OpenGL config");
      }
      const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
      context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, ctx_attribs);
      if (context_ == EGL_NO_CONTEXT) ThrowEglError("eglCreateContext failed for an OpenGL 3.3 core context");
      MakeCurrent();
      mesh_program_ = LinkProgram(kMeshVs, MeshFs());
      background_program_ = LinkProgram(kBackgroundVs, kBackgroundFs);
      ground_program_ = LinkProgram(kGroundVs, GroundFs());
      glGenVertexArrays(1, &vao_);
      ReleaseCurrent();
    } catch (...) {
      Shutdown();
      throw;
    }
  }

  ~EglRenderer() override { Shutdown(); }

 protected:
  Image DoRender(const DrawList& list, const Camera& camera, const RenderOptions& options) override {
    MakeCurrent();
    struct Release {
      EglRenderer* r;
      ~Release() { r->ReleaseCurrent(); }
    } release{this};
    const int w = options.width, h = options.height;
    EnsureFramebuffers(w, h, options.samples == 4 ? 4 : 0);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glViewport(0, 0, w, h);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glClearColor(0, 0, 0, 1);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glBindVertexArray(vao_);

    // Background gradient (no depth).
    glUseProgram(background_program_);
    SetVec3(background_program_, "u_top", list.background_top);
    SetVec3(background_program_, "u_bottom", list.background_bottom);
    glUniform1f(glGetUniformLocation(background_program_, "u_height"), static_cast<float>(h));
    glDrawArrays(GL_TRIANGLES, 0, 3);

    const double aspect = static_cast<double>(w) / h;
    const Eigen::Matrix4d view_proj = CalcViewProjection(camera, aspect);
    const Eigen::Matrix3f R_WC = CalcCameraRotation(camera).cast<float>();
    const Eigen::Vector3f eye = camera.p_WE.cast<float>();

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glUseProgram(mesh_program_);
    SetMat4(mesh_program_, "u_view_proj", view_proj);
    SetVec3(mesh_program_, "u_eye", eye);
    glUniformMatrix3fv(glGetUniformLocation(mesh_program_, "u_R_WC"), 1, GL_FALSE, R_WC.data());
    glUniform1i(glGetUniformLocation(mesh_program_, "u_tex"), 0);
    std::vector<float> data;
    for (const DrawBatch& b : list.batches) {
      const std::size_t n = b.positions.size();
      data.assign(8 * n, 0.0f);
      for (std::size_t i = 0; i < n; ++i) {
        float* d = &data[8 * i];
        d[0] = b.positions[i].x(), d[1] = b.positions[i].y(), d[2] = b.positions[i].z();
        d[3] = b.normals[i].x(), d[4] = b.normals[i].y(), d[5] = b.normals[i].z();
        if (!b.uvs.empty()) d[6] = b.uvs[i].x(), d[7] = b.uvs[i].y();
      }
      GLuint vbo = 0, tex = 0;
      glGenBuffers(1, &vbo);
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
      glEnableVertexAttribArray(0);
      glEnableVertexAttribArray(1);
      glEnableVertexAttribArray(2);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 8 * sizeof(float), reinterpret_cast<void*>(0));
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 8 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
      glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 8 * sizeof(float), reinterpret_cast<void*>(6 * sizeof(float)));
      const bool textured = b.texture != nullptr && !b.uvs.empty();
      if (textured) {
        glActiveTexture(GL_TEXTURE0);
        glGenTextures(1, &tex);
        glBindTexture(GL_TEXTURE_2D, tex);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, b.texture->width, b.texture->height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                     b.texture->rgb.data());
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
      }
      glUniform1i(glGetUniformLocation(mesh_program_, "u_textured"), textured ? 1 : 0);
      glUniform1i(glGetUniformLocation(mesh_program_, "u_lit"), b.lit ? 1 : 0);
      SetVec3(mesh_program_, "u_color", b.color);
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(n));
      if (tex != 0) glDeleteTextures(1, &tex);
      glDeleteBuffers(1, &vbo);
    }

    if (list.grid.enabled) {
      const GridSpec& g = list.grid;
      const float x0 = static_cast<float>(g.centre.x() - g.half_extent), x1 = static_cast<float>(g.centre.x() + g.half_extent);
      const float y0 = static_cast<float>(g.centre.y() - g.half_extent), y1 = static_cast<float>(g.centre.y() + g.half_extent);
      const float quad[] = {x0, y0, 0, x1, y0, 0, x1, y1, 0, x0, y0, 0, x1, y1, 0, x0, y1, 0};
      GLuint vbo = 0;
      glGenBuffers(1, &vbo);
      glBindBuffer(GL_ARRAY_BUFFER, vbo);
      glBufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_STREAM_DRAW);
      glEnableVertexAttribArray(0);
      glDisableVertexAttribArray(1);
      glDisableVertexAttribArray(2);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), reinterpret_cast<void*>(0));
      glUseProgram(ground_program_);
      SetMat4(ground_program_, "u_view_proj", view_proj);
      SetVec3(ground_program_, "u_eye", eye);
      glUniform1f(glGetUniformLocation(ground_program_, "u_pixel_angle"),
                  static_cast<float>(2 * std::tan(0.5 * camera.vertical_fov) / h));
      glUniform1f(glGetUniformLocation(ground_program_, "u_spacing"), static_cast<float>(g.spacing));
      glUniform2f(glGetUniformLocation(ground_program_, "u_centre"), static_cast<float>(g.centre.x()), static_cast<float>(g.centre.y()));
      glUniform1f(glGetUniformLocation(ground_program_, "u_half_extent"), static_cast<float>(g.half_extent));
      const GroundShadow& sh = list.shadow;
      GLuint shadow_tex = 0;
      glActiveTexture(GL_TEXTURE0);
      glGenTextures(1, &shadow_tex);
      glBindTexture(GL_TEXTURE_2D, shadow_tex);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, sh.size, sh.size, 0, GL_RED, GL_FLOAT, sh.occlusion.data());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glUniform1i(glGetUniformLocation(ground_program_, "u_shadow"), 0);
      glUniform2f(glGetUniformLocation(ground_program_, "u_shadow_origin"), static_cast<float>(sh.origin.x()),
                  static_cast<float>(sh.origin.y()));
      glUniform1f(glGetUniformLocation(ground_program_, "u_shadow_span"), static_cast<float>(sh.texel * sh.size));
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
      glDrawArrays(GL_TRIANGLES, 0, 6);
      glDepthMask(GL_TRUE);
      glDisable(GL_BLEND);
      glDeleteTextures(1, &shadow_tex);
      glDeleteBuffers(1, &vbo);
    }

    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    std::vector<std::uint8_t> rgba(4 * static_cast<std::size_t>(w) * h);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    const GLenum err = glGetError();
    if (err != GL_NO_ERROR) throw RendererUnavailable("OpenGL: error " + std::to_string(err) + " while rendering");
    Image image = Image::Make(w, h);
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* src = &rgba[4 * static_cast<std::size_t>(h - 1 - y) * w];  // GL rows are bottom-up
      std::uint8_t* dst = image.at(0, y);
      for (int x = 0; x < w; ++x) {
        dst[3 * x] = src[4 * x], dst[3 * x + 1] = src[4 * x + 1], dst[3 * x + 2] = src[4 * x + 2];
      }
    }
    return image;
  }

 private:
  void MakeCurrent() {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) ThrowEglError("eglMakeCurrent failed");
  }
  void ReleaseCurrent() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

  void EnsureFramebuffers(int w, int h, int samples) {
    if (w == fb_width_ && h == fb_height_ && samples == fb_samples_) return;
    DeleteFramebuffers();
    glGenFramebuffers(1, &msaa_fbo_);
    glGenRenderbuffers(1, &msaa_color_);
    glGenRenderbuffers(1, &msaa_depth_);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth_);
    const GLenum msaa_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glGenFramebuffers(1, &resolve_fbo_);
    glGenRenderbuffers(1, &resolve_color_);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color_);
    const GLenum resolve_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (msaa_status != GL_FRAMEBUFFER_COMPLETE || resolve_status != GL_FRAMEBUFFER_COMPLETE) {
      DeleteFramebuffers();
      throw RendererUnavailable("OpenGL: cannot create a " + std::to_string(w) + "x" + std::to_string(h) +
                                " framebuffer (status " + std::to_string(msaa_status) + ")");
    }
    fb_width_ = w, fb_height_ = h, fb_samples_ = samples;
  }

  void DeleteFramebuffers() {
    if (msaa_fbo_ != 0) glDeleteFramebuffers(1, &msaa_fbo_);
    if (resolve_fbo_ != 0) glDeleteFramebuffers(1, &resolve_fbo_);
    const GLuint rbs[] = {msaa_color_, msaa_depth_, resolve_color_};
    for (GLuint rb : rbs) {
      if (rb != 0) glDeleteRenderbuffers(1, &rb);
    }
    msaa_fbo_ = resolve_fbo_ = msaa_color_ = msaa_depth_ = resolve_color_ = 0;
    fb_width_ = fb_height_ = fb_samples_ = -1;
  }

  void Shutdown() {
    if (context_ != EGL_NO_CONTEXT) {
      if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
        DeleteFramebuffers();
        if (vao_ != 0) glDeleteVertexArrays(1, &vao_);
        for (GLuint p : {mesh_program_, background_program_, ground_program_}) {
          if (p != 0) glDeleteProgram(p);
        }
        ReleaseCurrent();
      }
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
    }
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  GLuint mesh_program_ = 0, background_program_ = 0, ground_program_ = 0, vao_ = 0;
  GLuint msaa_fbo_ = 0, msaa_color_ = 0, msaa_depth_ = 0, resolve_fbo_ = 0, resolve_color_ = 0;
  int fb_width_ = -1, fb_height_ = -1, fb_samples_ = -1;
};

}  // namespace

std::unique_ptr<Renderer> MakeEglRenderer() { return std::make_unique<EglRenderer>(); }

EGLDisplay GetSurfacelessDisplay() {
  static std::mutex mutex;
  static EGLDisplay display = EGL_NO_DISPLAY;
  std::lock_guard<std::mutex> lock(mutex);
  if (display != EGL_NO_DISPLAY) return display;
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr) ThrowEglError("eglGetPlatformDisplayEXT is not available");
  EGLDisplay d = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) ThrowEglError("eglGetPlatformDisplayEXT found no display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor)) ThrowEglError("eglInitialize failed");
  display = d;
  return display;
}

void ThrowEglError(const std::string& what) {
  throw RendererUnavailable("EGL: " + what + " (" + EglErrorName(eglGetError()) + ") on the surfaceless platform");
}

}  // namespace pbd::render
