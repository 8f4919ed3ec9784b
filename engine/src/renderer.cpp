#include "sensei/engine/renderer.hpp"

#include <dlfcn.h>

#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace sensei::engine {
namespace {

// The few OpenGL and OSMesa entry points the renderer uses, loaded at run time.
using GLenum = unsigned int;
using GLuint = unsigned int;
using GLint = int;
using GLsizei = int;
using GLfloat = float;
using GLboolean = unsigned char;
using GLbitfield = unsigned int;
using GLchar = char;
using GLsizeiptr = std::ptrdiff_t;

constexpr GLenum kGlTriangles = 0x0004, kGlDepthTest = 0x0B71, kGlBlend = 0x0BE2,
                 kGlSrcAlpha = 0x0302, kGlOneMinusSrcAlpha = 0x0303, kGlColorBufferBit = 0x4000,
                 kGlDepthBufferBit = 0x0100, kGlVertexShader = 0x8B31, kGlFragmentShader = 0x8B30,
                 kGlCompileStatus = 0x8B81, kGlLinkStatus = 0x8B82, kGlArrayBuffer = 0x8892,
                 kGlStaticDraw = 0x88E4, kGlFloat = 0x1406, kGlUnsignedByte = 0x1401,
                 kGlRgba = 0x1908, kGlRenderer = 0x1F01, kGlCullFace = 0x0B44;
constexpr int kOsmesaFormat = 0x22, kOsmesaDepthBits = 0x30, kOsmesaStencilBits = 0x31,
              kOsmesaAccumBits = 0x32, kOsmesaProfile = 0x33, kOsmesaCoreProfile = 0x34,
              kOsmesaMajor = 0x36, kOsmesaMinor = 0x37, kOsmesaYUp = 0x11;

struct GlApi {
  void* (*OSMesaCreateContextAttribs)(const int*, void*);
  unsigned char (*OSMesaMakeCurrent)(void*, void*, GLenum, GLsizei, GLsizei);
  void (*OSMesaDestroyContext)(void*);
  void* (*OSMesaGetProcAddress)(const char*);
  void (*OSMesaPixelStore)(GLint, GLint);
  void (*glViewport)(GLint, GLint, GLsizei, GLsizei);
  void (*glClearColor)(GLfloat, GLfloat, GLfloat, GLfloat);
  void (*glClear)(GLbitfield);
  void (*glEnable)(GLenum);
  void (*glDisable)(GLenum);
  void (*glBlendFunc)(GLenum, GLenum);
  void (*glDepthMask)(GLboolean);
  GLuint (*glCreateShader)(GLenum);
  void (*glShaderSource)(GLuint, GLsizei, const GLchar* const*, const GLint*);
  void (*glCompileShader)(GLuint);
  void (*glGetShaderiv)(GLuint, GLenum, GLint*);
  void (*glGetShaderInfoLog)(GLuint, GLsizei, GLsizei*, GLchar*);
  GLuint (*glCreateProgram)();
  void (*glAttachShader)(GLuint, GLuint);
  void (*glLinkProgram)(GLuint);
  void (*glGetProgramiv)(GLuint, GLenum, GLint*);
  void (*glUseProgram)(GLuint);
  GLint (*glGetUniformLocation)(GLuint, const GLchar*);
  void (*glUniformMatrix4fv)(GLint, GLsizei, GLboolean, const GLfloat*);
  void (*glUniform4f)(GLint, GLfloat, GLfloat, GLfloat, GLfloat);
  void (*glUniform3f)(GLint, GLfloat, GLfloat, GLfloat);
  void (*glGenVertexArrays)(GLsizei, GLuint*);
  void (*glBindVertexArray)(GLuint);
  void (*glDeleteVertexArrays)(GLsizei, const GLuint*);
  void (*glGenBuffers)(GLsizei, GLuint*);
  void (*glBindBuffer)(GLenum, GLuint);
  void (*glBufferData)(GLenum, GLsizeiptr, const void*, GLenum);
  void (*glDeleteBuffers)(GLsizei, const GLuint*);
  void (*glVertexAttribPointer)(GLuint, GLint, GLenum, GLboolean, GLsizei, const void*);
  void (*glEnableVertexAttribArray)(GLuint);
  void (*glDrawArrays)(GLenum, GLint, GLsizei);
  void (*glFinish)();
  const unsigned char* (*glGetString)(GLenum);
};

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 mvp;
out vec3 face_normal;
out vec3 world;
void main() {
  face_normal = normal;
  world = position;
  gl_Position = mvp * vec4(position, 1.0);
})";

const char* kFragmentShader = R"(#version 330 core
in vec3 face_normal;
in vec3 world;
uniform vec4 color;
uniform vec3 light;
uniform vec4 cut;
out vec4 fragment;
void main() {
  if (dot(cut.xyz, world) + cut.w < 0.0) discard;
  float lit = 0.35 + 0.65 * abs(dot(normalize(face_normal), light));
  fragment = vec4(color.rgb * lit, color.a);
})";

Eigen::Matrix4f view_projection(const Camera& camera, int width, int height) {
  const Eigen::Vector3d f = (camera.target - camera.eye).normalized();
  Eigen::Vector3d up = camera.up.normalized();
  if (std::abs(f.dot(up)) > 0.999) up = f.unitOrthogonal();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(camera.eye);
  view(1, 3) = -u.dot(camera.eye);
  view(2, 3) = f.dot(camera.eye);
  const double aspect = static_cast<double>(width) / height;
  const double t = 1.0 / std::tan(0.5 * camera.fov_deg * M_PI / 180.0);
  const double n = camera.near_plane, fa = camera.far_plane;
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = t / aspect;
  proj(1, 1) = t;
  proj(2, 2) = (fa + n) / (n - fa);
  proj(2, 3) = 2 * fa * n / (n - fa);
  proj(3, 2) = -1;
  return (proj * view).cast<float>();
}

}  // namespace

bool Camera::project(const Eigen::Vector3d& p, int width, int height,
                     Eigen::Vector2d* pixel) const {
  const Eigen::Vector4f clip =
      view_projection(*this, width, height) * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
  if (clip.w() <= 0) return false;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  *pixel = Eigen::Vector2d((x + 1) * 0.5 * width, (1 - y) * 0.5 * height);
  return true;
}

struct OffscreenRenderer::Impl {
  void* library = nullptr;
  GlApi gl{};
  void* context = nullptr;
  int width = 0, height = 0;
  std::vector<unsigned char> buffer;
  GLuint program = 0, vao = 0, vbo = 0;
  GLint mvp_location = -1, color_location = -1, light_location = -1, cut_location = -1;

  template <class F>
  void load(F& f, const char* name, bool osmesa) {
    void* p = osmesa ? dlsym(library, name) : gl.OSMesaGetProcAddress(name);
    if (p == nullptr) p = dlsym(library, name);
    if (p == nullptr) throw RenderError(std::string("OSMesa lacks the OpenGL function ") + name);
    f = reinterpret_cast<F>(p);
  }

  GLuint compile(GLenum type, const char* source) {
    const GLuint shader = gl.glCreateShader(type);
    gl.glShaderSource(shader, 1, &source, nullptr);
    gl.glCompileShader(shader);
    GLint ok = 0;
    gl.glGetShaderiv(shader, kGlCompileStatus, &ok);
    if (!ok) {
      char log[1024] = {0};
      gl.glGetShaderInfoLog(shader, sizeof log, nullptr, log);
      throw RenderError(std::string("shader compilation failed: ") + log);
    }
    return shader;
  }
};

OffscreenRenderer::OffscreenRenderer(int width, int height) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (width < 16 || height < 16 || width > 4096 || height > 4096) {
    throw RenderError("frame size must be 16..4096 pixels per side, got " + std::to_string(width) +
                      "x" + std::to_string(height));
  }
  m.width = width;
  m.height = height;
  const char* env = std::getenv("SENSEI_OSMESA_LIBRARY");
  const std::string library = env != nullptr && *env != '\0' ? env : "libOSMesa.so.8";
  m.library = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (m.library == nullptr) {
    throw RenderError("cannot load OSMesa (" + library + "): " + dlerror() +
                      "; install Debian's libosmesa6 package");
  }
  m.load(m.gl.OSMesaCreateContextAttribs, "OSMesaCreateContextAttribs", true);
  m.load(m.gl.OSMesaMakeCurrent, "OSMesaMakeCurrent", true);
  m.load(m.gl.OSMesaDestroyContext, "OSMesaDestroyContext", true);
  m.load(m.gl.OSMesaGetProcAddress, "OSMesaGetProcAddress", true);
  m.load(m.gl.OSMesaPixelStore, "OSMesaPixelStore", true);
  const int attributes[] = {kOsmesaFormat,
                            static_cast<int>(kGlRgba),
                            kOsmesaDepthBits,
                            24,
                            kOsmesaStencilBits,
                            0,
                            kOsmesaAccumBits,
                            0,
                            kOsmesaProfile,
                            kOsmesaCoreProfile,
                            kOsmesaMajor,
                            3,
                            kOsmesaMinor,
                            3,
                            0};
  m.context = m.gl.OSMesaCreateContextAttribs(attributes, nullptr);
  if (m.context == nullptr) throw RenderError("OSMesa gave no OpenGL 3.3 core context");
  m.buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!m.gl.OSMesaMakeCurrent(m.context, m.buffer.data(), kGlUnsignedByte, width, height)) {
    throw RenderError("OSMesaMakeCurrent failed");
  }
  m.gl.OSMesaPixelStore(kOsmesaYUp, 0);  // row 0 at the top, like cv::Mat
#define SENSEI_LOAD(name) m.load(m.gl.name, #name, false)
  SENSEI_LOAD(glViewport);
  SENSEI_LOAD(glClearColor);
  SENSEI_LOAD(glClear);
  SENSEI_LOAD(glEnable);
  SENSEI_LOAD(glDisable);
  SENSEI_LOAD(glBlendFunc);
  SENSEI_LOAD(glDepthMask);
  SENSEI_LOAD(glCreateShader);
  SENSEI_LOAD(glShaderSource);
  SENSEI_LOAD(glCompileShader);
  SENSEI_LOAD(glGetShaderiv);
  SENSEI_LOAD(glGetShaderInfoLog);
  SENSEI_LOAD(glCreateProgram);
  SENSEI_LOAD(glAttachShader);
  SENSEI_LOAD(glLinkProgram);
  SENSEI_LOAD(glGetProgramiv);
  SENSEI_LOAD(glUseProgram);
  SENSEI_LOAD(glGetUniformLocation);
  SENSEI_LOAD(glUniformMatrix4fv);
  SENSEI_LOAD(glUniform4f);
  SENSEI_LOAD(glUniform3f);
  SENSEI_LOAD(glGenVertexArrays);
  SENSEI_LOAD(glBindVertexArray);
  SENSEI_LOAD(glDeleteVertexArrays);
  SENSEI_LOAD(glGenBuffers);
  SENSEI_LOAD(glBindBuffer);
  SENSEI_LOAD(glBufferData);
  SENSEI_LOAD(glDeleteBuffers);
  SENSEI_LOAD(glVertexAttribPointer);
  SENSEI_LOAD(glEnableVertexAttribArray);
  SENSEI_LOAD(glDrawArrays);
  SENSEI_LOAD(glFinish);
  SENSEI_LOAD(glGetString);
#undef SENSEI_LOAD
  const GLuint vs = m.compile(kGlVertexShader, kVertexShader);
  const GLuint fs = m.compile(kGlFragmentShader, kFragmentShader);
  m.program = m.gl.glCreateProgram();
  m.gl.glAttachShader(m.program, vs);
  m.gl.glAttachShader(m.program, fs);
  m.gl.glLinkProgram(m.program);
  GLint linked = 0;
  m.gl.glGetProgramiv(m.program, kGlLinkStatus, &linked);
  if (!linked) throw RenderError("shader program did not link");
  m.mvp_location = m.gl.glGetUniformLocation(m.program, "mvp");
  m.color_location = m.gl.glGetUniformLocation(m.program, "color");
  m.light_location = m.gl.glGetUniformLocation(m.program, "light");
  m.cut_location = m.gl.glGetUniformLocation(m.program, "cut");
  m.gl.glGenVertexArrays(1, &m.vao);
  m.gl.glGenBuffers(1, &m.vbo);
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& m = *impl_;
  if (m.context != nullptr) {
    m.gl.glDeleteBuffers(1, &m.vbo);
    m.gl.glDeleteVertexArrays(1, &m.vao);
    m.gl.OSMesaDestroyContext(m.context);
  }
  // The library stays loaded: Mesa does not support being unloaded and reloaded.
}

int OffscreenRenderer::width() const {
  return impl_->width;
}
int OffscreenRenderer::height() const {
  return impl_->height;
}

std::string OffscreenRenderer::gl_renderer() const {
  const unsigned char* s = impl_->gl.glGetString(kGlRenderer);
  return s == nullptr ? "" : reinterpret_cast<const char*>(s);
}

cv::Mat OffscreenRenderer::render(const std::vector<RenderMesh>& meshes, const Camera& camera) {
  Impl& m = *impl_;
  auto& gl = m.gl;
  if (!gl.OSMesaMakeCurrent(m.context, m.buffer.data(), kGlUnsignedByte, m.width, m.height)) {
    throw RenderError("OSMesaMakeCurrent failed");
  }
  gl.glViewport(0, 0, m.width, m.height);
  gl.glClearColor(0.93f, 0.94f, 0.96f, 1.0f);
  gl.glClear(kGlColorBufferBit | kGlDepthBufferBit);
  gl.glEnable(kGlDepthTest);
  gl.glDisable(kGlCullFace);
  gl.glUseProgram(m.program);
  const Eigen::Matrix4f mvp = view_projection(camera, m.width, m.height);
  gl.glUniformMatrix4fv(m.mvp_location, 1, 0, mvp.data());  // Eigen is column-major, like GL
  const Eigen::Vector3f light = (camera.eye - camera.target).normalized().cast<float>();
  gl.glUniform3f(m.light_location, light.x(), light.y(), light.z());
  gl.glBindVertexArray(m.vao);
  gl.glBindBuffer(kGlArrayBuffer, m.vbo);

  std::vector<float> vertices;
  auto draw = [&](const RenderMesh& mesh) {
    vertices.clear();
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3f a = mesh.positions[t[0]], b = mesh.positions[t[1]],
                            c = mesh.positions[t[2]];
      Eigen::Vector3f n = (b - a).cross(c - a);
      if (n.norm() < 1e-20f) continue;
      n.normalize();
      for (const auto* v : {&a, &b, &c}) {
        vertices.insert(vertices.end(), {v->x(), v->y(), v->z(), n.x(), n.y(), n.z()});
      }
    }
    if (vertices.empty()) return;
    gl.glBufferData(kGlArrayBuffer, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                    vertices.data(), kGlStaticDraw);
    gl.glVertexAttribPointer(0, 3, kGlFloat, 0, 6 * sizeof(float), nullptr);
    gl.glVertexAttribPointer(1, 3, kGlFloat, 0, 6 * sizeof(float),
                             reinterpret_cast<const void*>(3 * sizeof(float)));
    gl.glEnableVertexAttribArray(0);
    gl.glEnableVertexAttribArray(1);
    gl.glUniform4f(m.color_location, mesh.color[0], mesh.color[1], mesh.color[2], mesh.color[3]);
    gl.glUniform4f(m.cut_location, mesh.cut[0], mesh.cut[1], mesh.cut[2], mesh.cut[3]);
    gl.glDrawArrays(kGlTriangles, 0, static_cast<GLsizei>(vertices.size() / 6));
  };
  for (const auto& mesh : meshes) {
    if (mesh.color[3] >= 1.0f) draw(mesh);
  }
  gl.glEnable(kGlBlend);
  gl.glBlendFunc(kGlSrcAlpha, kGlOneMinusSrcAlpha);
  gl.glDepthMask(0);
  for (const auto& mesh : meshes) {
    if (mesh.color[3] < 1.0f) draw(mesh);
  }
  gl.glDepthMask(1);
  gl.glDisable(kGlBlend);
  gl.glFinish();

  const cv::Mat rgba(m.height, m.width, CV_8UC4, m.buffer.data());
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  return bgr;
}

std::vector<Eigen::Vector3i> triangulate_polygon(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<Eigen::Vector3i> out;
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return out;
  double area = 0;
  for (int i = 0; i < n; ++i) {
    const auto& a = polygon[i];
    const auto& b = polygon[(i + 1) % n];
    area += a.x() * b.y() - a.y() * b.x();
  }
  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) ring[i] = area > 0 ? i : n - 1 - i;  // counter-clockwise
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  int guard = 0;
  while (ring.size() > 3 && guard++ < 10 * n) {
    bool clipped = false;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const int ia = ring[(i + ring.size() - 1) % ring.size()], ib = ring[i],
                ic = ring[(i + 1) % ring.size()];
      const auto &a = polygon[ia], &b = polygon[ib], &c = polygon[ic];
      if (cross(a, b, c) <= 0) continue;  // reflex corner
      bool empty = true;
      for (int j : ring) {
        if (j == ia || j == ib || j == ic) continue;
        const auto& p = polygon[j];
        if (cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.emplace_back(ia, ib, ic);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate input: give what we have
  }
  if (ring.size() == 3) out.emplace_back(ring[0], ring[1], ring[2]);
  return out;
}

}  // namespace sensei::engine
