#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace sw {

void writeFileAtomically(const std::string& path, const std::function<void(std::FILE*)>& write) {
  const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) fail(path, std::string("cannot create output file: ") + std::strerror(errno));
  try {
    write(file);
    if (std::fflush(file) != 0 || std::ferror(file))
      fail(path, std::string("write failed: ") + std::strerror(errno));
  } catch (...) {
    std::fclose(file);
    std::remove(temporary.c_str());
    throw;
  }
  if (std::fclose(file) != 0) {
    std::remove(temporary.c_str());
    fail(path, std::string("write failed: ") + std::strerror(errno));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    std::remove(temporary.c_str());
    fail(path, std::string("cannot move the finished file into place: ") + std::strerror(saved));
  }
}

}  // namespace sw
