#include "volume/byte_stream.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "core/text_file.h"

namespace sw::volume {

namespace {

constexpr size_t kInputBytes = size_t{256} << 10;
constexpr size_t kSkipBytes = size_t{4} << 20;
// inflate's windowBits: 15 (the largest window) + 32 (detect a gzip or zlib header).
constexpr int kInflateWindowBits = 15 + 32;
constexpr unsigned char kGzipMagic0 = 0x1f;

std::string systemError() { return std::strerror(errno); }

}  // namespace

ByteStream::ByteStream(const std::string& path, uint64_t offset, bool gzip)
    : mPath(path), mGzip(gzip) {
  // Opened without blocking and checked before any read, so a FIFO is refused rather than
  // waited on.
  const int fd = openRegularFile(path, "the volume file");
  mFile = ::fdopen(fd, "rb");
  if (!mFile) {
    ::close(fd);
    fail(path, "cannot open: " + systemError());
  }
  struct stat info {};
  if (::fstat(::fileno(mFile), &info) != 0 || !S_ISREG(info.st_mode)) {
    std::fclose(mFile);
    fail(path, "not a regular file");
  }
  mFileSize = static_cast<uint64_t>(info.st_size);
  if (offset > static_cast<uint64_t>(std::numeric_limits<off_t>::max()) ||
      ::fseeko(mFile, static_cast<off_t>(offset), SEEK_SET) != 0) {
    std::fclose(mFile);
    fail(path, "cannot seek to byte " + std::to_string(offset));
  }
  if (mGzip) {
    mInput.resize(kInputBytes);
    if (inflateInit2(&mZip, kInflateWindowBits) != Z_OK) {
      std::fclose(mFile);
      fail(path, "cannot start gzip decompression (out of memory?)");
    }
  }
}

ByteStream::~ByteStream() {
  if (mGzip) inflateEnd(&mZip);
  std::fclose(mFile);
}

size_t ByteStream::read(unsigned char* out, size_t size) {
  if (!mGzip) return readFile(out, size);
  size_t produced = 0;
  while (produced < size && !mEnd) {
    if (mZip.avail_in == 0 && !mInputEnded) mInputEnded = !fillInput();
    const size_t want = std::min<size_t>(size - produced, UINT_MAX);
    mZip.next_out = out + produced;
    mZip.avail_out = static_cast<uInt>(want);
    // Called even when the input has ended: inflate may still hold output (the rest of a
    // match, bits already taken in) that needs no more input. Only when it can make no
    // progress at all does the stream end, so what it yields does not depend on `size`.
    const int status = inflate(&mZip, Z_NO_FLUSH);
    produced += want - mZip.avail_out;
    if (status == Z_STREAM_END) {
      // gzip allows several members in one file (cat a.gz b.gz); their data is one stream.
      // Anything else after a complete member is ignored, as gzip -d does.
      if (mZip.avail_in == 0 && (mInputEnded || !fillInput())) {
        mEnd = true;
      } else if (mZip.next_in[0] != kGzipMagic0) {
        mEnd = true;
      } else if (inflateReset(&mZip) != Z_OK) {
        fail(mPath, "corrupt gzip data: cannot start the next gzip member");
      }
    } else if (status == Z_BUF_ERROR && mInputEnded) {
      mEnd = mCutShort = true;  // no progress possible and no input left: ends in a member
    } else if (status != Z_OK && status != Z_BUF_ERROR) {
      failCorrupt(status);
    }
  }
  return produced;
}

bool ByteStream::skip(uint64_t count) {
  std::vector<unsigned char> scratch(static_cast<size_t>(std::min<uint64_t>(count, kSkipBytes)));
  while (count > 0) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(count, scratch.size()));
    if (read(scratch.data(), want) < want) return false;
    count -= want;
  }
  return true;
}

void ByteStream::checkTrailer() {
  if (!mGzip || mEnd) return;
  unsigned char scratch[64];
  while (true) {
    if (mZip.avail_in == 0 && !mInputEnded) mInputEnded = !fillInput();
    mZip.next_out = scratch;
    mZip.avail_out = sizeof scratch;
    const int status = inflate(&mZip, Z_NO_FLUSH);
    if (status == Z_STREAM_END || mZip.avail_out != sizeof scratch) return;
    if (status == Z_BUF_ERROR && mInputEnded) return;  // missing trailer: samples are complete
    if (status != Z_OK && status != Z_BUF_ERROR) failCorrupt(status);
  }
}

size_t ByteStream::readFile(unsigned char* out, size_t size) {
  const size_t got = std::fread(out, 1, size, mFile);
  if (got < size && std::ferror(mFile)) fail(mPath, "read error: " + systemError());
  return got;
}

bool ByteStream::fillInput() {
  const size_t got = readFile(mInput.data(), mInput.size());
  mZip.next_in = mInput.data();
  mZip.avail_in = static_cast<uInt>(got);
  return got > 0;
}

void ByteStream::failCorrupt(int status) {
  fail(mPath, std::string("corrupt gzip data: ") + (mZip.msg ? mZip.msg : zError(status)));
}

}  // namespace sw::volume
