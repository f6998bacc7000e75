#pragma once
// TempDirectory: a private folder under $TMPDIR (or /tmp) for files handed to a helper
// process (the volume for the VTK peer, its logs and captured frame), removed with
// everything in it when the owner goes, so a benchmark run leaves nothing behind.

#include <stdlib.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.h"

namespace sw::bench {

class TempDirectory {
 public:
  // Throws sw::Error when the folder cannot be made.
  explicit TempDirectory(const std::string& prefix) {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern =
        std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/" + prefix + "-XXXXXX";
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    if (::mkdtemp(buffer.data()) == nullptr) {
      fail(pattern, std::string("cannot create a temporary folder: ") + std::strerror(errno));
    }
    mPath = buffer.data();
  }
  ~TempDirectory() {
    std::error_code ignored;  // a destructor never throws; a leftover folder is harmless
    std::filesystem::remove_all(mPath, ignored);
  }
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;

  const std::string& path() const { return mPath; }
  std::string file(const std::string& name) const { return mPath + "/" + name; }

 private:
  std::string mPath;
};

}  // namespace sw::bench
