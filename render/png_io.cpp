#include "render/png_io.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "io/text_file.h"
#include "core/errors.h"

namespace granwave::render {

void write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw std::runtime_error("write_png: image is empty or inconsistent: " + path);
  io::TextFile file(path);

  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  // The simplified API writes IHDR, IDAT and IEND only (plus colour-space chunks fixed by
  // the format), never tIME: the bytes depend on the pixels alone.
  const int ok = png_image_write_to_stdio(&png, file.stream(), 0, image.rgba.data(),
                                          static_cast<png_int_32>(image.width * 4), nullptr);
  if (!ok) throw IoError(path + ": write failed: " + png.message);  // ~TextFile removes its temporary
  file.commit();
}

Image read_png(const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error("read_png: " + path + ": " + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png: " + path + ": " + msg);
  }
  return image;
}

}  // namespace granwave::render
