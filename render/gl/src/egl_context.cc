#include "egl_context.h"

#include <EGL/eglext.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>

namespace dsgx::render::gl {
namespace {

std::string eglErrorText() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(eglGetError()));
  return buf;
}

// EGL displays are process-wide and eglTerminate is not reference counted: count the
// contexts per display so that the last one terminates it.
std::mutex& displayMutex() {
  static std::mutex m;
  return m;
}
std::map<EGLDisplay, int>& displayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}

void releaseDisplay(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(displayMutex());
  auto& users = displayUsers();
  if (--users[d] <= 0) {
    users.erase(d);
    eglTerminate(d);
  }
}

bool hasExtension(const char* list, const std::string& name) {
  if (!list) return false;
  const std::string s = std::string(" ") + list + " ";
  return s.find(" " + name + " ") != std::string::npos;
}

}  // namespace

EglContext::EglContext() {
  std::string why;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    EGLDisplay d = get_platform_display
                       ? get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
                       : EGL_NO_DISPLAY;
    if (d != EGL_NO_DISPLAY && tryDisplay(d, false, why)) {
      platform_ = "EGL surfaceless";
      return;
    }
    if (d == EGL_NO_DISPLAY) why += "surfaceless: no display (" + eglErrorText() + "); ";
  } else {
    why += "surfaceless: EGL_MESA_platform_surfaceless not offered; ";
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY && tryDisplay(d, true, why)) {
    platform_ = "EGL default display + pbuffer";
    return;
  }
  if (d == EGL_NO_DISPLAY) why += "default display: none (" + eglErrorText() + ")";
  throw std::runtime_error("no offscreen OpenGL 3.3 context through EGL: " + why +
                           " (Mesa's libegl-mesa0 and libgl1-mesa-dri provide a software one)");
}

bool EglContext::tryDisplay(EGLDisplay display, bool use_pbuffer, std::string& why) {
  const std::string name = use_pbuffer ? "default display: " : "surfaceless: ";
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    why += name + "eglInitialize failed (" + eglErrorText() + "); ";
    return false;
  }
  {
    std::lock_guard<std::mutex> lock(displayMutex());
    ++displayUsers()[display];
  }
  display_ = display;
  auto fail = [&](const std::string& what) {
    why += name + what + " (" + eglErrorText() + "); ";
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    context_ = EGL_NO_CONTEXT;
    surface_ = EGL_NO_SURFACE;
    releaseDisplay(display_);
    display_ = EGL_NO_DISPLAY;
    return false;
  };
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(OpenGL) failed");
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_SURFACE_TYPE,    use_pbuffer ? EGL_PBUFFER_BIT : 0,
                                   EGL_RED_SIZE,        8,
                                   EGL_GREEN_SIZE,      8,
                                   EGL_BLUE_SIZE,       8,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display_, config_attribs, &config, 1, &count) || count < 1)
    return fail("no OpenGL-renderable config");
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
  if (context_ == EGL_NO_CONTEXT) return fail("no OpenGL 3.3 core context");
  if (use_pbuffer) {
    const EGLint pbuffer_attribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attribs);
    if (surface_ == EGL_NO_SURFACE) return fail("no pbuffer surface");
  }
  if (!eglMakeCurrent(display_, surface_, surface_, context_)) return fail("eglMakeCurrent failed");
  return true;
}

void EglContext::makeCurrent() const {
  if (!eglMakeCurrent(display_, surface_, surface_, context_))
    throw std::runtime_error("eglMakeCurrent failed (" + eglErrorText() + ")");
}

EglContext::~EglContext() {
  if (display_ == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
  releaseDisplay(display_);
  eglReleaseThread();
}

}  // namespace dsgx::render::gl
