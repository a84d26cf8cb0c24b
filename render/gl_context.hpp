// An OSMesa (Mesa's off-screen, software) OpenGL context with one framebuffer object of the
// image size: RGBA8 color + 24-bit depth. No X server, no window.
#pragma once
#include <string>
#include <vector>

namespace rolldem::render {

class GlContext {
public:
  // Requests GL major.minor, core profile first, then compatibility. Throws RenderError when
  // neither can be created or the framebuffer is larger than the implementation allows.
  GlContext(int width, int height, int major, int minor);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  void make_current(); // binds the context to this thread and the framebuffer object
  int width() const { return width_; }
  int height() const { return height_; }
  bool core_profile() const { return core_; }
  // e.g. "GL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& description() const { return description_; }

private:
  void* context_ = nullptr;                  // OSMesaContext
  std::vector<unsigned char> osmesa_buffer_; // 1 x 1 window-system buffer (unused)
  unsigned framebuffer_ = 0, color_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  bool core_ = true;
  std::string description_;
};

} // namespace rolldem::render
