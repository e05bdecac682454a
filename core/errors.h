#pragma once
/// Error kinds shared by every module, and the warning; the CLI maps each to its exit code (DESIGN §6).
#include <stdexcept>
#include <string>

namespace granwave {

/// Bad input from the user (scene, file, flag): exit code 2. The message names what and where.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The numerics failed (NaN, overlap beyond bounds, solver divergence): exit code 3.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writing an output failed (full disk, file size limit, permissions lost mid-run): exit code 4.
/// The message names the file and the cause; nothing is left under the file's final name.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The user interrupted a long loop (SIGINT or SIGTERM): exit code 130, files closed cleanly.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

namespace exit_code {
constexpr int ok = 0;
constexpr int bad_input = 2;
constexpr int numerical_failure = 3;
constexpr int io_error = 4;
constexpr int interrupted = 130;
}  // namespace exit_code

/// A warning on stderr (also with --quiet): the command goes on.
void warn(const std::string& message);

}  // namespace granwave
