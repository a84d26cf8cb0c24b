#include "render/png_io.hpp"

#include "render/render_error.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rolldem::render {

void write_png(const std::string& path, const Image& image, bool fast) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw RenderError("write_png " + path + ": the image is empty or inconsistent");
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw RenderError("write_png: cannot open " + tmp + ": " + std::strerror(errno));
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  png.flags = fast ? PNG_IMAGE_FLAG_FAST : 0;
  const int ok = png_image_write_to_stdio(&png, f, 0, image.rgba.data(), image.width * 4, nullptr);
  const std::string message = png.message;
  png_image_free(&png);
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !flushed || !closed) {
    std::remove(tmp.c_str());
    throw RenderError("write_png " + tmp + ": " + (ok ? std::string("write failed") : message));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    throw RenderError("write_png: cannot rename " + tmp + " to " + path + ": " + err);
  }
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string message = png.message;
    png_image_free(&png);
    throw RenderError("read_png " + path + ": " + message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), image.width * 4, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw RenderError("read_png " + path + ": " + message);
  }
  return image;
}

}  // namespace rolldem::render
