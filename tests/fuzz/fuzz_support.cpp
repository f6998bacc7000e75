#include "fuzz_support.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace sw::fuzz {

namespace {

// The folder lives as long as the process; libFuzzer ends with exit(), which runs this
// destructor, and a crash leaves the folder behind in the temporary area.
class PrivateFolder {
 public:
  PrivateFolder() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/sw-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    mPath = pattern;
  }
  ~PrivateFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(mPath, ignored);
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  const std::string& path() const { return mPath; }

 private:
  std::string mPath;
};

void writeAll(int fd, const uint8_t* data, size_t size, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) throw std::runtime_error("write failed for " + path);
    data += n;
    size -= static_cast<size_t>(n);
  }
}

}  // namespace

std::string writeInputFile(const std::string& name, const uint8_t* data, size_t size) {
  static PrivateFolder folder;
  const std::string path = folder.path() + "/" + name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot create " + path);
  writeAll(fd, data, size, path);
  ::close(fd);
  return path;
}

}  // namespace sw::fuzz
