// GlContext: backend name ("osmesa" | "egl") -> a current OpenGL context of that backend on the
// calling thread, plus the limits MuJoCo's offscreen buffer must respect. mjr_ contexts live in it.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/errors.h"

namespace airpilot::render {

struct GlLimits {
  int max_renderbuffer_size = 0;  // px; MuJoCo's offscreen buffer is a renderbuffer
  int max_texture_size = 0;       // px
  int max_viewport[2] = {0, 0};   // px
  int max_samples = 0;            // multisamples of a renderbuffer
  int max_size() const;           // the largest width or height a frame may have
};

class GlContext {
 public:
  // Makes a context of `backend` and makes it current on this thread. Throws
  // BadInputError for an unknown backend and std::runtime_error naming the backend when
  // it cannot make a context (no libEGL, no device, ...). MuJoCo 2.2 loads OpenGL's functions
  // once per process from the first context it sees, so a process renders with one backend;
  // asking for the other one afterwards is a std::runtime_error too.
  static std::unique_ptr<GlContext> Create(const std::string& backend);
  // The backend this process has made a context with ("" before the first): the only one it
  // can use from then on.
  static std::string ProcessBackend();
  virtual ~GlContext() = default;

  // Makes this context current on the calling thread (cheap when it already is).
  virtual void MakeCurrent() = 0;
  const std::string& backend() const { return backend_; }
  const GlLimits& limits() const { return limits_; }
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER, e.g. "llvmpipe ..."

 protected:
  explicit GlContext(std::string backend) : backend_(std::move(backend)) {}
  // Reads limits_ and renderer_ through the backend's GetProcAddress; the context is current.
  void QueryLimits(const std::function<void*(const char*)>& get_proc);

 private:
  std::string backend_;
  GlLimits limits_;
  std::string renderer_;
};

}  // namespace airpilot::render
