// PNG files through libpng's simplified API: 8-bit RGBA out; any PNG in, converted to RGBA.
#pragma once
#include "render/image.hpp"

#include <string>

namespace rolldem::render {

// Writes path + ".tmp" and renames it to path, so a reader never sees a half-written file.
// fast = zlib's fast setting (a few times faster, ~20% larger). Throws RenderError.
void write_png(const std::string& path, const Image& image, bool fast = true);

// Throws RenderError if the file is missing or not a PNG.
Image read_png(const std::string& path);

}  // namespace rolldem::render
