#pragma once
// The one error type for user-fixable problems: a bad flag, file, config line or peer.
// The message says what failed and where (a file name, file:line for configs, a flag) and,
// where one is known, the likely fix. main() catches it, prints the message as one line
// and exits non-zero. The per-frame path never throws it.

#include <stdexcept>
#include <string>

namespace sw {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "where: what", the form every message takes.
[[noreturn]] void fail(const std::string& where, const std::string& what);

}  // namespace sw
