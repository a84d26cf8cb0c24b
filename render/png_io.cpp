#include "render/png_io.hpp"

#include "render/render_error.hpp"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

namespace rolldem::render {

namespace {
struct ErrorSink {
  char message[256];
};

void on_error(png_structp png, png_const_charp text) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", text);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}

// libpng reports errors by longjmp: this function holds only trivially destructible locals.
bool write_rows(std::FILE* f, png_bytepp rows, int width, int height, bool alpha, int level,
                ErrorSink* sink) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, on_error, on_warning);
  if (!png) {
    std::snprintf(sink->message, sizeof sink->message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_compression_level(png, level);
  // Rendered frames are flat regions and smooth shading. At fast levels one filter, "sub": with
  // "sub" and "up" libpng filters every row twice to choose, which doubled the write time
  // (bench_render) for files 1 % larger than "sub" alone on a pack's frame.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, level <= 3 ? PNG_FILTER_SUB : PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (!alpha)
    png_set_filler(png, 0, PNG_FILLER_AFTER); // drop the 4th byte of each pixel
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}
} // namespace

void write_png(const std::string& path, const Image& image, int zlib_level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw RenderError("write_png " + path + ": the image is empty or inconsistent");
  bool alpha = false;
  for (std::size_t i = 3; i < image.rgba.size() && !alpha; i += 4)
    alpha = image.rgba[i] != 255;
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[y] =
        const_cast<png_bytep>(image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4);

  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f)
    throw RenderError("write_png: cannot open " + tmp + ": " + std::strerror(errno));
  ErrorSink sink{};
  const bool ok = write_rows(f, rows.data(), image.width, image.height, alpha,
                             std::clamp(zlib_level, 0, 9), &sink);
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !flushed || !closed) {
    std::remove(tmp.c_str());
    throw RenderError("write_png " + tmp + ": " +
                      (ok ? std::string("write failed") : sink.message));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    throw RenderError("write_png: cannot rename " + tmp + " to " + path + ": " + err);
  }
}

Image read_png(const std::string& path) {
  // The simplified API converts any bit depth, palette or grey image to 8-bit RGBA.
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

} // namespace rolldem::render
