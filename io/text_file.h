#pragma once
/// A text output written under `<path>.tmp` and renamed when complete (DESIGN §5): an existing
/// file of the final name is refused unless overwriting was asked for, and survives any failure.
#include <cstdio>
#include <string>

namespace granwave::io {

/// Refuses (InputError naming `path` and `flag`) an existing output unless `overwrite`.
void refuse_existing(const std::string& path, bool overwrite, const std::string& flag = "--force");

class TextFile {
 public:
  /// Creates `<path>.tmp`; IoError naming it if that fails.
  explicit TextFile(std::string path);
  /// Removes the temporary file unless commit() was called.
  ~TextFile();
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;

  /// printf into the file; a failed write is reported by commit().
  void printf(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void write(const std::string& text);
  /// Flushes, closes and renames to the final path; IoError naming the file and the cause.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool ok_ = true;
};

}  // namespace granwave::io
