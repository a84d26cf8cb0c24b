#include "render/gl_context.hpp"

#include "render/render_error.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <string>

namespace rolldem::render {

namespace {
OSMesaContext create(int profile, int major, int minor) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            profile,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            major,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            minor,
                            0};
  return OSMesaCreateContextAttribs(attributes, nullptr);
}
} // namespace

GlContext::GlContext(int width, int height, int major, int minor)
    : osmesa_buffer_(4, 0), width_(width), height_(height) {
  const std::string version = std::to_string(major) + "." + std::to_string(minor);
  if (width <= 0 || height <= 0)
    throw RenderError("render: cannot create a " + std::to_string(width) + " x " +
                      std::to_string(height) + " framebuffer");
  OSMesaContext ctx = create(OSMESA_CORE_PROFILE, major, minor);
  core_ = ctx != nullptr;
  if (!ctx)
    ctx = create(OSMESA_COMPAT_PROFILE, major, minor);
  if (!ctx)
    throw RenderError("render: OSMesa could not create an OpenGL " + version +
                      " context (core or compatibility profile); Mesa's llvmpipe offers up to "
                      "4.5 — is libosmesa6 installed and LIBGL_ALWAYS_SOFTWARE unset?");
  context_ = ctx;
  if (!OSMesaMakeCurrent(ctx, osmesa_buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw RenderError("render: OSMesaMakeCurrent failed for the OpenGL " + version + " context");
  }
  auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  description_ = "GL " + str(GL_VERSION) + ", " + str(GL_RENDERER);

  GLint max_rb = 0, max_vp[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_vp);
  const int limit_w = std::min<int>(max_rb, max_vp[0]), limit_h = std::min<int>(max_rb, max_vp[1]);
  if (width > limit_w || height > limit_h) {
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw RenderError("render: a " + std::to_string(width) + " x " + std::to_string(height) +
                      " image exceeds the OpenGL limit of " + std::to_string(limit_w) + " x " +
                      std::to_string(limit_h) + " (" + description_ + ")");
  }
  glGenFramebuffers(1, &framebuffer_);
  glGenRenderbuffers(1, &color_);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, color_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE || glGetError() != GL_NO_ERROR) {
    OSMesaDestroyContext(ctx);
    context_ = nullptr;
    throw RenderError("render: cannot create a " + std::to_string(width) + " x " +
                      std::to_string(height) + " framebuffer (" + description_ + ")");
  }
  glViewport(0, 0, width, height);
}

GlContext::~GlContext() {
  if (!context_)
    return;
  OSMesaContext ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaMakeCurrent(ctx, osmesa_buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteRenderbuffers(1, &color_);
    glDeleteRenderbuffers(1, &depth_);
  }
  OSMesaDestroyContext(ctx);
}

void GlContext::make_current() {
  OSMesaContext ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() != ctx &&
      !OSMesaMakeCurrent(ctx, osmesa_buffer_.data(), GL_UNSIGNED_BYTE, 1, 1))
    throw RenderError("render: OSMesaMakeCurrent failed");
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
}

} // namespace rolldem::render
