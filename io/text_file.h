#pragma once
/// Outputs written under a temporary name unique to the process (io/folder_lock.h's
/// temporary_name) and renamed when complete (DESIGN §5): an existing file of
/// the final name is refused unless overwriting was asked for, and survives any failure. Every
/// writer of granwave (text, PNG, HDF5) ends through commit_file.
#include <cstdio>
#include <string>

namespace granwave::io {

/// Refuses (InputError naming `path` and `flag`) an existing output unless `overwrite`.
void refuse_existing(const std::string& path, bool overwrite, const std::string& flag = "--force");

/// Renames the complete temporary file `tmp` to `path`: only now is an earlier file of that name
/// replaced. On failure removes `tmp` and throws IoError naming both and the cause.
void commit_file(const std::string& tmp, const std::string& path);

/// Whether the files `a` and `b` both exist and hold the same bytes.
bool same_bytes(const std::string& a, const std::string& b);

class TextFile {
 public:
  /// Creates its temporary file; IoError naming it if that fails.
  explicit TextFile(std::string path);
  /// Removes the temporary file unless commit() was called.
  ~TextFile();
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;

  /// The open temporary file, for writers that take a stdio stream (libpng); their failures
  /// they report themselves, commit() those of flushing and closing.
  std::FILE* stream() { return f_; }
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
