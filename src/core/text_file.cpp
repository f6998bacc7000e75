#include "core/text_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace sw {

int openRegularFile(const std::string& path, const std::string& what) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open " + what + ": " + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    fail(path, "not a regular file (a folder, FIFO or device?); " + what + " must be a file");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    ::close(fd);
    fail(path, "cannot open " + what + ": " + std::strerror(errno));
  }
  return fd;
}

std::string byteLimitText(uint64_t bytes) {
  if (bytes >= (uint64_t{1} << 20) && bytes % (uint64_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (uint64_t{1} << 10) && bytes % (uint64_t{1} << 10) == 0)
    return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::string readTextFile(const std::string& path, uint64_t maxBytes, const std::string& what) {
  const int fd = openRegularFile(path, what);
  const auto tooLarge = [&] {
    ::close(fd);
    fail(path, what + " is larger than " + byteLimitText(maxBytes) + " (is it the right file?)");
  };
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    ::close(fd);
    fail(path, "cannot read " + what + ": " + std::strerror(errno));
  }
  if (static_cast<uint64_t>(info.st_size) > maxBytes) tooLarge();
  std::string text;
  text.reserve(static_cast<size_t>(info.st_size));
  std::vector<char> buffer(size_t{64} << 10);
  while (true) {
    const ssize_t got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      fail(path, "cannot read " + what + ": " + reason);
    }
    if (got == 0) break;
    // The file may have grown since fstat: never hold more than the limit.
    if (text.size() + static_cast<size_t>(got) > maxBytes) tooLarge();
    text.append(buffer.data(), static_cast<size_t>(got));
  }
  ::close(fd);
  return text;
}

std::string printableExcerpt(std::string_view bytes, size_t maxChars) {
  std::string text;
  size_t i = 0;
  for (; i < bytes.size() && text.size() < maxChars; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7f) {
      text += static_cast<char>(c);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      text += escaped;
    }
  }
  if (i < bytes.size()) text += "...";
  return text;
}

}  // namespace sw
