#include "io/text_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/folder_lock.h"
#include "core/errors.h"

namespace granwave::io {

void refuse_existing(const std::string& path, bool overwrite, const std::string& flag) {
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec))
    throw InputError(path + ": exists; pass " + flag + " to replace it");
}

bool same_bytes(const std::string& a, const std::string& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  if (!fa || !fb) return false;
  return std::equal(std::istreambuf_iterator<char>(fa), std::istreambuf_iterator<char>(),
                    std::istreambuf_iterator<char>(fb), std::istreambuf_iterator<char>());
}

void commit_file(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (!ec) return;
  std::remove(tmp.c_str());
  throw IoError(tmp + ": cannot rename to " + path + ": " + ec.message());
}

TextFile::TextFile(std::string path) : path_(std::move(path)), tmp_(temporary_name(path_)) {
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw IoError(tmp_ + ": cannot create file: " + std::strerror(errno));
}

TextFile::~TextFile() {
  if (!f_) return;
  std::fclose(f_);
  std::remove(tmp_.c_str());
}

void TextFile::printf(const char* format, ...) {
  va_list ap;
  va_start(ap, format);
  ok_ = ok_ && std::vfprintf(f_, format, ap) >= 0;
  va_end(ap);
}

void TextFile::write(const std::string& text) { ok_ = ok_ && std::fwrite(text.data(), 1, text.size(), f_) == text.size(); }

void TextFile::commit() {
  const int err = !ok_ ? (errno ? errno : EIO) : std::fflush(f_) != 0 ? errno : 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (err || !closed) {
    std::remove(tmp_.c_str());
    throw IoError(tmp_ + ": write failed: " + std::strerror(err ? err : EIO));
  }
  commit_file(tmp_, path_);
}

}  // namespace granwave::io
