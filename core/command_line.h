#pragma once
/// The command line of this process, for the provenance of every file it writes.
#include <string>

namespace granwave {

/// The command line remembered by remember_command_line ("" before).
std::string command_line();
/// Remembers `argv` joined by spaces (main does, first thing).
void remember_command_line(int argc, char** argv);

}  // namespace granwave
