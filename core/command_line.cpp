#include "core/command_line.h"

namespace granwave {

namespace {
std::string g_command;  // one process, one command line
}  // namespace

std::string command_line() { return g_command; }

void remember_command_line(int argc, char** argv) {
  g_command.clear();
  for (int i = 0; i < argc; ++i) {
    if (i) g_command += ' ';
    g_command += argv[i];
  }
}

}  // namespace granwave
