#include "core/check.h"

#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace sw::detail {

void checkFailed(const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "%s:%d: internal check failed: %s\n", file, line, message.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace sw::detail

namespace sw {

void fail(const std::string& where, const std::string& what) {
  throw Error(where.empty() ? what : where + ": " + what);
}

}  // namespace sw
