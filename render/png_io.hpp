// PNG files through libpng: written as 8-bit RGB (or RGBA when any pixel is not opaque); any PNG
// read back, converted to 8-bit RGBA.
#pragma once
#include "render/image.hpp"

#include <string>

namespace rolldem::render {

// Writes path + ".tmp" and renames it to path, so a reader never sees a half-written file.
// zlib_level 0 (none) .. 9 (smallest); the default 1 is several times faster than 6 for a
// rendered frame at ~10-20% more bytes. Throws RenderError.
void write_png(const std::string& path, const Image& image, int zlib_level = 1);

// Throws RenderError if the file is missing or not a PNG.
Image read_png(const std::string& path);

} // namespace rolldem::render
