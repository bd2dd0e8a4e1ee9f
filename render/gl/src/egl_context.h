#pragma once
// An OpenGL 3.3 core-profile context made current on the calling thread through EGL, with no
// window system: first Mesa's surfaceless platform (EGL_MESA_platform_surfaceless, no surface
// at all), then the default display with a 1x1 pbuffer. Rendering goes to framebuffer
// objects, so the surface (if any) is never drawn to.
#include <string>

#include <EGL/egl.h>

namespace dsgx::render::gl {

class EglContext {
 public:
  // Throws std::runtime_error listing why each way failed.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on this thread again (after another context was).
  void makeCurrent() const;
  // "surfaceless" or "default display + pbuffer".
  const std::string& platform() const { return platform_; }

 private:
  bool tryDisplay(EGLDisplay display, bool use_pbuffer, std::string& why);

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  std::string platform_;
};

}  // namespace dsgx::render::gl
