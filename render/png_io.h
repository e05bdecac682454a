#pragma once
/// PNG files via libpng: RGBA8, no time or text chunks, so equal images give equal files.
#include <string>

#include "render/image.h"

namespace granwave::render {

/// Writes `image` as an 8-bit RGBA PNG. The file is written to a temporary name and renamed
/// over `path` when complete, so a crash never leaves a truncated PNG under the real name.
/// Throws std::runtime_error on any failure (the temporary file is removed).
void write_png(const std::string& path, const Image& image);

/// Reads any PNG libpng understands, converted to 8-bit RGBA. Throws std::runtime_error.
Image read_png(const std::string& path);

}  // namespace granwave::render
