#include "envs/render/gl_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include "common/errors.h"

#define EGL_EGL_PROTOTYPES 0  // libEGL is opened with dlopen: no link-time dependency on it
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace airpilot::render {
namespace {

// MuJoCo 2.2's GL loader runs once per process and takes eglGetProcAddress when libEGL's symbols
// are global, else OSMesaGetProcAddress; so once one backend has made a context, the other would
// get the first one's function pointers and crash. This records that process-wide fact (it
// mirrors MuJoCo's own static state; it is not state of ours) and turns the crash into an error.
// `release` gives an unused claim back (libEGL could not be loaded, so nothing changed).
class BackendClaim {
 public:
  static void Claim(const std::string& backend) { Change(backend, false); }
  static void Release(const std::string& backend) { Change(backend, true); }
  static std::string Claimed() {
    std::lock_guard<std::mutex> lock(mutex);
    return claimed;
  }

 private:
  static inline std::mutex mutex;
  static inline std::string claimed;
  static inline int holders = 0;
  static void Change(const std::string& backend, bool release) {
    std::lock_guard<std::mutex> lock(mutex);
    if (release) {
      if (--holders == 0) claimed.clear();
      return;
    }
    if (claimed.empty()) claimed = backend;
    if (claimed != backend) {
      throw std::runtime_error("render backend " + backend +
                               ": this process already rendered "
                               "with " +
                               claimed +
                               ", and MuJoCo 2.2 loads OpenGL functions once "
                               "per process; render with one backend per process");
    }
    ++holders;
  }
};

std::runtime_error BackendError(const std::string& backend, const std::string& what) {
  return std::runtime_error("render backend " + backend + ": " + what);
}

// A GL library opened at run time, so that a process that never renders never loads it (libOSMesa
// pulls in LLVM: about 20 ms of dynamic loading in every sweep child). RTLD_GLOBAL so that
// MuJoCo's loader finds the backend's GetProcAddress; never closed, since GL libraries keep
// thread state that must outlive every context.
class GlLibrary {
 public:
  GlLibrary(const std::string& backend, const char* file, const char* install_hint)
      : backend_(backend) {
    handle_ = dlopen(file, RTLD_NOW | RTLD_GLOBAL);
    if (handle_ == nullptr) {
      BackendClaim::Release(backend);
      throw BackendError(
          backend, std::string("cannot load ") + file + " (" + dlerror() + "); " + install_hint);
    }
  }
  template <class F>
  void Load(F& f, const char* name) const {
    f = reinterpret_cast<F>(dlsym(handle_, name));
    if (f == nullptr) throw BackendError(backend_, std::string(name) + " is missing");
  }

 private:
  std::string backend_;
  void* handle_ = nullptr;
};

class OsmesaContext : public GlContext {
 public:
  OsmesaContext() : GlContext("osmesa") {
    const GlLibrary library(backend(), "libOSMesa.so.8",
                            "install libosmesa6 (scripts/setup.sh does) or use render.backend=egl");
    library.Load(create_context_, "OSMesaCreateContextAttribs");
    library.Load(get_proc_address_, "OSMesaGetProcAddress");
    library.Load(destroy_context_, "OSMesaDestroyContext");
    library.Load(get_current_context_, "OSMesaGetCurrentContext");
    library.Load(make_current_, "OSMesaMakeCurrent");
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    context_ = create_context_(attribs, nullptr);
    if (context_ == nullptr) throw BackendError(backend(), "OSMesaCreateContextAttribs failed");
    MakeCurrent();
    QueryLimits(
        [this](const char* name) { return reinterpret_cast<void*>(get_proc_address_(name)); });
  }
  ~OsmesaContext() override { destroy_context_(context_); }

  void MakeCurrent() override {
    if (get_current_context_() == context_) return;
    // MuJoCo renders into its own offscreen framebuffer; OSMesa's window buffer only has to exist.
    if (!make_current_(context_, window_.data(), GL_UNSIGNED_BYTE, kWindow, kWindow)) {
      throw BackendError(backend(), "OSMesaMakeCurrent failed");
    }
  }

 private:
  static constexpr int kWindow = 16;
  // The header's declarations give the types; the functions come from dlsym.
  decltype(&OSMesaCreateContextAttribs) create_context_ = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc_address_ = nullptr;
  decltype(&OSMesaDestroyContext) destroy_context_ = nullptr;
  decltype(&OSMesaGetCurrentContext) get_current_context_ = nullptr;
  decltype(&OSMesaMakeCurrent) make_current_ = nullptr;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> window_ = std::vector<unsigned char>(kWindow * kWindow * 4);
};

// EGL on the first device that initialises (EGL_EXT_platform_device, what headless GPU servers
// offer), else the default display; a surfaceless context, or a 16x16 pbuffer without
// EGL_KHR_surfaceless_context.
class EglContext : public GlContext {
 public:
  EglContext() : GlContext("egl") {
    const GlLibrary library(backend(), "libEGL.so.1",
                            "install a GPU driver's EGL or use render.backend=osmesa");
    library.Load(get_proc_address_, "eglGetProcAddress");
    library.Load(get_display_, "eglGetDisplay");
    library.Load(initialize_, "eglInitialize");
    library.Load(bind_api_, "eglBindAPI");
    library.Load(choose_config_, "eglChooseConfig");
    library.Load(create_context_, "eglCreateContext");
    library.Load(create_pbuffer_, "eglCreatePbufferSurface");
    library.Load(make_current_, "eglMakeCurrent");
    library.Load(get_current_context_, "eglGetCurrentContext");
    library.Load(destroy_context_, "eglDestroyContext");
    library.Load(destroy_surface_, "eglDestroySurface");
    library.Load(query_string_, "eglQueryString");
    library.Load(get_error_, "eglGetError");

    display_ = OpenDisplay();
    if (!bind_api_(EGL_OPENGL_API)) throw Failure("eglBindAPI(EGL_OPENGL_API)");
    const EGLint config_attribs[] = {EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_ALPHA_SIZE,
                                     8,
                                     EGL_DEPTH_SIZE,
                                     24,
                                     EGL_STENCIL_SIZE,
                                     8,
                                     EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!choose_config_(display_, config_attribs, &config, 1, &count) || count < 1) {
      throw Failure("no RGBA8 / depth 24 / stencil 8 OpenGL config (eglChooseConfig)");
    }
    context_ = create_context_(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) throw Failure("eglCreateContext");
    const char* extensions = query_string_(display_, EGL_EXTENSIONS);
    if (extensions == nullptr ||
        std::string(extensions).find("EGL_KHR_surfaceless_context") == std::string::npos) {
      const EGLint pbuffer_attribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
      surface_ = create_pbuffer_(display_, config, pbuffer_attribs);
      if (surface_ == EGL_NO_SURFACE) throw Failure("eglCreatePbufferSurface");
    }
    MakeCurrent();
    QueryLimits(
        [this](const char* name) { return reinterpret_cast<void*>(get_proc_address_(name)); });
  }
  ~EglContext() override {
    if (display_ == EGL_NO_DISPLAY) return;
    if (get_current_context_() == context_) {
      make_current_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    if (surface_ != EGL_NO_SURFACE) destroy_surface_(display_, surface_);
    if (context_ != EGL_NO_CONTEXT) destroy_context_(display_, context_);
    // No eglTerminate: the display is shared by every context of the process.
  }

  void MakeCurrent() override {
    if (get_current_context_() == context_) return;
    if (!make_current_(display_, surface_, surface_, context_)) throw Failure("eglMakeCurrent");
  }

 private:
  std::runtime_error Failure(const std::string& what) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04x", static_cast<unsigned>(get_error_()));
    return BackendError(backend(), what + " failed (EGL error " + code + ")");
  }
  EGLDisplay OpenDisplay() {
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(get_proc_address_("eglQueryDevicesEXT"));
    auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        get_proc_address_("eglGetPlatformDisplayEXT"));
    EGLint major = 0, minor = 0;
    if (query_devices != nullptr && platform_display != nullptr) {
      EGLDeviceEXT devices[16];
      EGLint count = 0;
      if (query_devices(16, devices, &count)) {
        for (EGLint i = 0; i < count; ++i) {
          EGLDisplay d = platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (d != EGL_NO_DISPLAY && initialize_(d, &major, &minor)) return d;
        }
      }
    }
    EGLDisplay d = get_display_(EGL_DEFAULT_DISPLAY);
    if (d != EGL_NO_DISPLAY && initialize_(d, &major, &minor)) return d;
    throw Failure("no EGL device or default display could be initialised");
  }

  PFNEGLGETPROCADDRESSPROC get_proc_address_ = nullptr;
  PFNEGLGETDISPLAYPROC get_display_ = nullptr;
  PFNEGLINITIALIZEPROC initialize_ = nullptr;
  PFNEGLBINDAPIPROC bind_api_ = nullptr;
  PFNEGLCHOOSECONFIGPROC choose_config_ = nullptr;
  PFNEGLCREATECONTEXTPROC create_context_ = nullptr;
  PFNEGLCREATEPBUFFERSURFACEPROC create_pbuffer_ = nullptr;
  PFNEGLMAKECURRENTPROC make_current_ = nullptr;
  PFNEGLGETCURRENTCONTEXTPROC get_current_context_ = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_context_ = nullptr;
  PFNEGLDESTROYSURFACEPROC destroy_surface_ = nullptr;
  PFNEGLQUERYSTRINGPROC query_string_ = nullptr;
  PFNEGLGETERRORPROC get_error_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
};

}  // namespace

int GlLimits::max_size() const {
  return std::min({max_renderbuffer_size, max_texture_size, max_viewport[0], max_viewport[1]});
}

void GlContext::QueryLimits(const std::function<void*(const char*)>& get_proc) {
  using GetIntegerv = void (*)(unsigned, int*);
  using GetString = const unsigned char* (*)(unsigned);
  auto get_integer = reinterpret_cast<GetIntegerv>(get_proc("glGetIntegerv"));
  auto get_string = reinterpret_cast<GetString>(get_proc("glGetString"));
  if (get_integer == nullptr || get_string == nullptr) {
    throw BackendError(backend_, "the context has no glGetIntegerv / glGetString");
  }
  get_integer(GL_MAX_RENDERBUFFER_SIZE, &limits_.max_renderbuffer_size);
  get_integer(GL_MAX_TEXTURE_SIZE, &limits_.max_texture_size);
  get_integer(GL_MAX_VIEWPORT_DIMS, limits_.max_viewport);
  get_integer(GL_MAX_SAMPLES, &limits_.max_samples);
  const unsigned char* name = get_string(GL_RENDERER);
  renderer_ = name != nullptr ? reinterpret_cast<const char*>(name) : "";
}

std::string GlContext::ProcessBackend() { return BackendClaim::Claimed(); }

std::unique_ptr<GlContext> GlContext::Create(const std::string& backend) {
  if (backend != "osmesa" && backend != "egl") {
    throw BadInputError("unknown render backend '" + backend + "'; one of: osmesa, egl");
  }
  BackendClaim::Claim(backend);
  if (backend == "egl") return std::make_unique<EglContext>();
  return std::make_unique<OsmesaContext>();
}

}  // namespace airpilot::render
