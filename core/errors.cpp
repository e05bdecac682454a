#include "core/errors.h"

#include <cstdio>

namespace granwave {

void warn(const std::string& message) { std::fprintf(stderr, "granwave: warning: %s\n", message.c_str()); }

}  // namespace granwave
