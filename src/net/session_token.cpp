#include "net/session_token.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/parse.h"

namespace sw::net {

SessionToken SessionToken::generate() {
  unsigned char bytes[32];
  size_t got = 0;
  while (got < sizeof bytes) {
    const ssize_t n = ::getrandom(bytes + got, sizeof bytes - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("session token", std::string("getrandom: ") + std::strerror(errno));
    got += static_cast<size_t>(n);
  }
  static const char* kHex = "0123456789abcdef";
  SessionToken token;
  for (unsigned char b : bytes) {
    token.mText.push_back(kHex[b >> 4]);
    token.mText.push_back(kHex[b & 15]);
  }
  return token;
}

SessionToken SessionToken::fromText(const std::string& text, const std::string& where) {
  const std::string t(trim(text));
  if (t.size() < 16 || t.size() > kMaxLength)
    fail(where, "session token must be 16 to 128 hex digits (got " + std::to_string(t.size()) +
                    " characters)");
  for (char c : t)
    if (!std::isxdigit(static_cast<unsigned char>(c)))
      fail(where, "session token must be hex digits only");
  SessionToken token;
  token.mText = t;
  return token;
}

SessionToken SessionToken::fromEnvironment() {
  if (const char* value = std::getenv(kEnvironment)) return fromText(value, kEnvironment);
  if (const char* path = std::getenv(kFileEnvironment)) {
    std::ifstream in(path);
    if (!in)
      fail(path, std::string("cannot read the session token file (") + kFileEnvironment + ")");
    std::string text;
    std::getline(in, text, '\0');
    if (text.size() > kMaxLength + 2) fail(path, "session token file is too long");
    return fromText(text, path);
  }
  fail("session token", std::string("set ") + kEnvironment + " or " + kFileEnvironment +
                            " (the display side prints how; never pass the token as an argument)");
}

bool SessionToken::matches(const std::string& candidate) const {
  unsigned difference = candidate.size() == mText.size() ? 0u : 1u;
  for (size_t i = 0; i < mText.size(); ++i) {
    const unsigned char c = i < candidate.size() ? static_cast<unsigned char>(candidate[i]) : 0;
    difference |= static_cast<unsigned>(c ^ static_cast<unsigned char>(mText[i]));
  }
  return difference == 0;
}

void SessionToken::writeFile(const std::string& path) const {
  // Created 0600 from the start (never briefly readable by others), then renamed into place.
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) fail(path, std::string("cannot write the session token: ") + std::strerror(errno));
  const std::string line = mText + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  const bool closed = ::close(fd) == 0;
  if (!written || !closed || ::rename(temporary.c_str(), path.c_str()) != 0) {
    ::unlink(temporary.c_str());
    fail(path, std::string("cannot write the session token: ") + std::strerror(errno));
  }
}

}  // namespace sw::net
