#include "render/png_io.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "sim/errors.h"

namespace granwave::render {

void write_png(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw std::runtime_error("write_png: image is empty or inconsistent: " + path);
  const std::string tmp = path + ".tmp";
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file) throw IoError(tmp + ": cannot create file: " + std::strerror(errno));

  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  // The simplified API writes IHDR, IDAT and IEND only (plus colour-space chunks fixed by
  // the format), never tIME: the bytes depend on the pixels alone.
  const int ok = png_image_write_to_stdio(&png, file, 0, image.rgba.data(),
                                          static_cast<png_int_32>(image.width * 4), nullptr);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw IoError(tmp + ": write failed: " + (ok ? std::string(std::strerror(err)) : std::string(png.message)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw IoError(tmp + ": cannot rename to " + path + ": " + std::strerror(err));
  }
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
