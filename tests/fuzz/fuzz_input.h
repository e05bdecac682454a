#pragma once
/// Shared by the libFuzzer harnesses: the readers take file paths, so each input is written to
/// one scratch file per process (in $TMPDIR, else /tmp) and read back from there. Only InputError
/// is an acceptable outcome for a malformed input; any other exception escapes the harness and
/// libFuzzer reports it as a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace granwave::fuzz {

/// Writes `data` to a per-process scratch file ending in `ext` and returns its path.
inline const std::string& write_input(const std::uint8_t* data, std::size_t size, const char* ext) {
  struct Scratch {  // removed when the fuzzer exits normally (max_total_time, -runs)
    std::string path;
    ~Scratch() { std::remove(path.c_str()); }
  };
  static const Scratch scratch{[ext] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/granwave-fuzz-" + std::to_string(getpid()) + ext;
  }()};
  const std::string& path = scratch.path;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) std::abort();
  return path;
}

}  // namespace granwave::fuzz
