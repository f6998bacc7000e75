#pragma once
// A byte stream that is either a file from an offset on, or the decoded gzip/zlib data
// starting there (inflate detects the wrapper itself; concatenated gzip members are one
// stream, as gzip -d treats them). Reads return fewer bytes than asked only at the end of
// the stream. Memory: a 256 KiB input buffer and zlib's state (about 40 KiB) when decoding,
// nothing else, whatever the stream's length. Every failure is a sw::Error naming the path.
// Internal to src/volume (it needs zlib.h).

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace sw::volume {

class ByteStream {
 public:
  ByteStream(const std::string& path, uint64_t offset, bool gzip);
  ~ByteStream();
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  uint64_t fileSize() const { return mFileSize; }
  // True when the file ended inside a gzip member (as opposed to after a complete one).
  bool cutShort() const { return mCutShort; }

  size_t read(unsigned char* out, size_t size);
  // Steps over `count` bytes by reading them (in chunks of at most 4 MiB); false when the
  // stream ends first.
  bool skip(uint64_t count);
  // Decodes to the end of the current gzip member so that its CRC is checked. Extra
  // decoded data after the samples is not an error here (and stops the check).
  void checkTrailer();

 private:
  size_t readFile(unsigned char* out, size_t size);
  bool fillInput();
  [[noreturn]] void failCorrupt(int status);

  std::string mPath;
  bool mGzip;
  std::FILE* mFile = nullptr;
  uint64_t mFileSize = 0;
  z_stream mZip{};
  std::vector<unsigned char> mInput;
  bool mInputEnded = false;  // the file has no more bytes for inflate
  bool mEnd = false;
  bool mCutShort = false;
};

}  // namespace sw::volume
