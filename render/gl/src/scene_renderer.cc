#include "dsgx/render/gl/scene_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "dsgx/core/error.h"
#include "egl_context.h"
#include "gl_shaders.h"
#include "label_painter.h"

namespace dsgx::render::gl {
namespace {

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("GLSL compile error: ") + log);
  }
  return s;
}

GLuint link(std::initializer_list<std::pair<GLenum, const char*>> stages) {
  const GLuint p = glCreateProgram();
  std::vector<GLuint> shaders;
  for (const auto& [type, src] : stages) {
    shaders.push_back(compile(type, src));
    glAttachShader(p, shaders.back());
  }
  glLinkProgram(p);
  for (GLuint s : shaders) glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw std::runtime_error(std::string("GLSL link error: ") + log);
  }
  return p;
}

// Unit icosphere: 12 vertices subdivided `levels` times (level 2: 162 vertices, 320 faces).
void icosphere(int levels, std::vector<Eigen::Vector3f>& v, std::vector<std::uint32_t>& idx) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
       {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  idx = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
         3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::uint32_t> next;
    for (std::size_t i = 0; i < idx.size(); i += 3) {
      const std::uint32_t a = idx[i], b = idx[i + 1], c = idx[i + 2];
      const std::uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    idx = std::move(next);
  }
}

template <typename T>
void upload(GLuint buffer, GLenum target, const std::vector<T>& data) {
  glBindBuffer(target, buffer);
  glBufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.empty() ? nullptr : data.data(),
               GL_STATIC_DRAW);
}

void floatAttrib(GLuint location, int size, std::size_t stride, std::size_t offset) {
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, static_cast<GLsizei>(stride),
                        reinterpret_cast<const void*>(offset));
}

}  // namespace

struct SceneRenderer::Impl {
  ViewConfig config;
  EglContext egl;
  LabelPainter labels;
  GLuint lit = 0, line = 0;
  GLuint mesh_vao = 0, sphere_vao = 0, line_vao = 0;
  GLuint buffers[6] = {};  // mesh vertices, mesh indices, sphere vertices, sphere indices, instances, lines
  GLsizei mesh_count = 0, sphere_index_count = 0, sphere_count = 0, line_vertex_count = 0;
  std::vector<ViewLabel> scene_labels;
  GLuint msaa_fbo = 0, resolve_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_color = 0;
  int fbo_width = 0, fbo_height = 0, samples = 1;

  explicit Impl(const ViewConfig& c) : config(c), labels(c.label_font) {
    lit = link({{GL_VERTEX_SHADER, shaders::kLitVertex}, {GL_FRAGMENT_SHADER, shaders::kLitFragment}});
    line = link({{GL_VERTEX_SHADER, shaders::kLineVertex},
                 {GL_GEOMETRY_SHADER, shaders::kLineGeometry},
                 {GL_FRAGMENT_SHADER, shaders::kLineFragment}});
    glGenVertexArrays(1, &mesh_vao);
    glGenVertexArrays(1, &sphere_vao);
    glGenVertexArrays(1, &line_vao);
    glGenBuffers(6, buffers);
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = std::clamp(config.msaa_samples, 1, std::max(1, static_cast<int>(max_samples)));
    setupSphere();
  }

  ~Impl() {
    releaseFramebuffers();
    glDeleteBuffers(6, buffers);
    GLuint vaos[3] = {mesh_vao, sphere_vao, line_vao};
    glDeleteVertexArrays(3, vaos);
    glDeleteProgram(lit);
    glDeleteProgram(line);
  }

  void setupSphere() {
    std::vector<Eigen::Vector3f> v;
    std::vector<std::uint32_t> idx;
    icosphere(2, v, idx);
    glBindVertexArray(sphere_vao);
    upload(buffers[2], GL_ARRAY_BUFFER, v);
    floatAttrib(0, 3, sizeof(Eigen::Vector3f), 0);
    floatAttrib(1, 3, sizeof(Eigen::Vector3f), 0);  // the unit sphere's normal is its position
    glVertexAttrib3f(2, 0, 0, 0);
    upload(buffers[3], GL_ELEMENT_ARRAY_BUFFER, idx);
    sphere_index_count = static_cast<GLsizei>(idx.size());
    glBindBuffer(GL_ARRAY_BUFFER, buffers[4]);
    floatAttrib(3, 4, 7 * sizeof(float), 0);
    floatAttrib(4, 3, 7 * sizeof(float), 4 * sizeof(float));
    glVertexAttribDivisor(3, 1);
    glVertexAttribDivisor(4, 1);
    glBindVertexArray(0);
  }

  void setScene(const ViewScene& s) {
    // Mesh: interleaved position, normal, colour (as floats in [0, 1]).
    std::vector<float> mv;
    mv.reserve(s.mesh.positions.size() * 9);
    for (std::size_t i = 0; i < s.mesh.positions.size(); ++i) {
      const auto& p = s.mesh.positions[i];
      const auto& n = s.mesh.normals[i];
      const auto& c = s.mesh.colors[i];
      mv.insert(mv.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), c[0] / 255.f, c[1] / 255.f, c[2] / 255.f});
    }
    glBindVertexArray(mesh_vao);
    upload(buffers[0], GL_ARRAY_BUFFER, mv);
    floatAttrib(0, 3, 9 * sizeof(float), 0);
    floatAttrib(1, 3, 9 * sizeof(float), 3 * sizeof(float));
    floatAttrib(2, 3, 9 * sizeof(float), 6 * sizeof(float));
    upload(buffers[1], GL_ELEMENT_ARRAY_BUFFER, s.mesh.indices);
    mesh_count = static_cast<GLsizei>(s.mesh.indices.size());
    // Spheres: one instance each.
    std::vector<float> inst;
    for (const auto& sp : s.spheres)
      inst.insert(inst.end(), {sp.center.x(), sp.center.y(), sp.center.z(), sp.radius_m,
                               sp.color[0] / 255.f, sp.color[1] / 255.f, sp.color[2] / 255.f});
    upload(buffers[4], GL_ARRAY_BUFFER, inst);
    sphere_count = static_cast<GLsizei>(s.spheres.size());
    // Lines: two vertices each (position, colour, width).
    std::vector<float> lv;
    for (const auto& l : s.lines)
      for (const auto& p : {l.a, l.b})
        lv.insert(lv.end(), {p.x(), p.y(), p.z(), l.color[0] / 255.f, l.color[1] / 255.f,
                             l.color[2] / 255.f, l.width_px});
    glBindVertexArray(line_vao);
    upload(buffers[5], GL_ARRAY_BUFFER, lv);
    floatAttrib(0, 3, 7 * sizeof(float), 0);
    floatAttrib(1, 3, 7 * sizeof(float), 3 * sizeof(float));
    floatAttrib(2, 1, 7 * sizeof(float), 6 * sizeof(float));
    line_vertex_count = static_cast<GLsizei>(2 * s.lines.size());
    glBindVertexArray(0);
    scene_labels = s.labels;
  }

  void releaseFramebuffers() {
    if (!msaa_fbo) return;
    GLuint fbos[2] = {msaa_fbo, resolve_fbo};
    GLuint rbs[3] = {msaa_color, msaa_depth, resolve_color};
    glDeleteFramebuffers(2, fbos);
    glDeleteRenderbuffers(3, rbs);
    msaa_fbo = resolve_fbo = 0;
  }

  void ensureFramebuffers(int w, int h) {
    if (msaa_fbo && w == fbo_width && h == fbo_height) return;
    releaseFramebuffers();
    glGenFramebuffers(1, &msaa_fbo);
    glGenFramebuffers(1, &resolve_fbo);
    GLuint rbs[3];
    glGenRenderbuffers(3, rbs);
    msaa_color = rbs[0], msaa_depth = rbs[1], resolve_color = rbs[2];
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: multisampled framebuffer incomplete");
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: resolve framebuffer incomplete");
    fbo_width = w;
    fbo_height = h;
  }

  void drawGeometry(const Eigen::Matrix4f& view_proj, int w, int h) {
    const Eigen::Vector3f light = Eigen::Vector3f(0.35f, 0.25f, 1.0f).normalized();
    glUseProgram(lit);
    glUniformMatrix4fv(glGetUniformLocation(lit, "u_view_proj"), 1, GL_FALSE, view_proj.data());
    glUniform3f(glGetUniformLocation(lit, "u_light_dir"), light.x(), light.y(), light.z());
    glUniform1f(glGetUniformLocation(lit, "u_ambient"), static_cast<float>(config.ambient));
    if (mesh_count > 0) {
      // Push the mesh back in depth so lines lying on it (box edges on the floor) stay visible.
      glEnable(GL_POLYGON_OFFSET_FILL);
      glPolygonOffset(1.0f, 1.0f);
      glUniform1i(glGetUniformLocation(lit, "u_instanced"), 0);
      glUniform1i(glGetUniformLocation(lit, "u_two_sided"), 1);
      glBindVertexArray(mesh_vao);
      glDrawElements(GL_TRIANGLES, mesh_count, GL_UNSIGNED_INT, nullptr);
      glDisable(GL_POLYGON_OFFSET_FILL);
    }
    if (sphere_count > 0) {
      glUniform1i(glGetUniformLocation(lit, "u_instanced"), 1);
      glUniform1i(glGetUniformLocation(lit, "u_two_sided"), 0);
      glBindVertexArray(sphere_vao);
      glDrawElementsInstanced(GL_TRIANGLES, sphere_index_count, GL_UNSIGNED_INT, nullptr, sphere_count);
    }
    if (line_vertex_count > 0) {
      glUseProgram(line);
      glUniformMatrix4fv(glGetUniformLocation(line, "u_view_proj"), 1, GL_FALSE, view_proj.data());
      glUniform2f(glGetUniformLocation(line, "u_viewport"), static_cast<float>(w), static_cast<float>(h));
      glUniform1f(glGetUniformLocation(line, "u_width_scale"), static_cast<float>(h / 1080.0));
      glBindVertexArray(line_vao);
      glDrawArrays(GL_LINES, 0, line_vertex_count);
    }
    glBindVertexArray(0);
  }

  RgbaImage render(const ViewCamera& camera, int w, int h) {
    if (w < 1 || h < 1 || w > 16384 || h > 16384)
      throw InputError("image size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1..16384");
    egl.makeCurrent();
    ensureFramebuffers(w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glViewport(0, 0, w, h);
    glClearColor(kBackground[0] / 255.f, kBackground[1] / 255.f, kBackground[2] / 255.f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);
    if (samples > 1) glEnable(GL_MULTISAMPLE);
    const Eigen::Matrix4f vp =
        (camera.projectionMatrix(static_cast<double>(w) / h) * camera.viewMatrix()).cast<float>();
    drawGeometry(vp, w, h);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
    RgbaImage img;
    img.width = w;
    img.height = h;
    img.rgba.resize(static_cast<std::size_t>(w) * h * 4);
    std::vector<std::uint8_t> bottom_up(img.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    const GLenum err = glGetError();
    if (err != GL_NO_ERROR) throw std::runtime_error("OpenGL error " + std::to_string(err) + " while rendering");
    const std::size_t row = static_cast<std::size_t>(w) * 4;
    for (int y = 0; y < h; ++y)
      std::memcpy(img.rgba.data() + y * row, bottom_up.data() + (h - 1 - y) * row, row);
    drawLabels(camera, img);
    return img;
  }

  void drawLabels(const ViewCamera& camera, RgbaImage& img) const {
    const double scale = img.height / 1080.0;
    const int size = std::max(6, static_cast<int>(std::lround(config.label_px * scale)));
    for (const auto& l : scene_labels)
      if (const auto px = camera.project(l.anchor.cast<double>(), img.width, img.height))
        labels.draw(img, *px, l.text, l.color, size, l.lift_px * scale);
  }
};

SceneRenderer::SceneRenderer(const ViewConfig& config) {
  config::validateConfig(config, "view");
  impl_ = std::make_unique<Impl>(config);
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::setScene(const ViewScene& scene) {
  impl_->egl.makeCurrent();
  impl_->setScene(scene);
}

RgbaImage SceneRenderer::render(const ViewCamera& camera, int width, int height) {
  return impl_->render(camera, width, height);
}

std::string SceneRenderer::description() const {
  impl_->egl.makeCurrent();
  const auto str = [](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s ? s : "?");
  };
  return impl_->egl.platform() + ": " + str(GL_RENDERER) + " (OpenGL " + str(GL_VERSION) + "), " +
         std::to_string(impl_->samples) + "x MSAA";
}

}  // namespace dsgx::render::gl
