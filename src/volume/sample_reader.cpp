#include "volume/sample_reader.h"

#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "volume/byte_order.h"
#include "volume/memory_budget.h"

namespace sw::volume {

namespace {

// Samples move in chunks this large: big enough that per-call costs vanish, small enough
// that converting types needs only this much extra memory. A multiple of every sample width.
constexpr size_t kChunkBytes = size_t{4} << 20;
constexpr size_t kInputBytes = size_t{256} << 10;
// inflate's windowBits: 15 (the largest window) + 32 (detect a gzip or zlib header).
constexpr int kInflateWindowBits = 15 + 32;
constexpr unsigned char kGzipMagic0 = 0x1f;
constexpr unsigned char kGzipMagic1 = 0x8b;

std::string systemError() { return std::strerror(errno); }

// A byte stream that is either a file from an offset on, or the decoded gzip/zlib data
// starting there. Reads return fewer bytes than asked only at the end of the stream.
class ByteStream {
 public:
  ByteStream(const std::string& path, uint64_t offset, bool gzip) : mPath(path), mGzip(gzip) {
    mFile = std::fopen(path.c_str(), "rb");
    if (!mFile) fail(path, "cannot open: " + systemError());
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
  ~ByteStream() {
    if (mGzip) inflateEnd(&mZip);
    std::fclose(mFile);
  }
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;

  uint64_t fileSize() const { return mFileSize; }
  // True when the file ended inside a gzip member (as opposed to after a complete one).
  bool cutShort() const { return mCutShort; }

  size_t read(unsigned char* out, size_t size) {
    if (!mGzip) return readFile(out, size);
    size_t produced = 0;
    while (produced < size && !mEnd) {
      if (mZip.avail_in == 0 && !fillInput()) {
        mEnd = mCutShort = true;
        break;
      }
      const size_t want = std::min<size_t>(size - produced, UINT_MAX);
      mZip.next_out = out + produced;
      mZip.avail_out = static_cast<uInt>(want);
      const int status = inflate(&mZip, Z_NO_FLUSH);
      produced += want - mZip.avail_out;
      if (status == Z_STREAM_END) {
        // gzip allows several members in one file (cat a.gz b.gz); their data is one stream.
        // Anything else after a complete member is ignored, as gzip -d does.
        if (mZip.avail_in == 0 && !fillInput()) {
          mEnd = true;
        } else if (mZip.next_in[0] != kGzipMagic0) {
          mEnd = true;
        } else if (inflateReset(&mZip) != Z_OK) {
          fail(mPath, "corrupt gzip data: cannot start the next gzip member");
        }
      } else if (status != Z_OK && status != Z_BUF_ERROR) {
        failCorrupt(status);
      }
    }
    return produced;
  }

  // Decodes to the end of the current gzip member so that its CRC is checked. Extra
  // decoded data after the samples is not an error here (and stops the check).
  void checkTrailer() {
    if (!mGzip || mEnd) return;
    unsigned char scratch[64];
    while (true) {
      if (mZip.avail_in == 0 && !fillInput()) return;  // missing trailer: samples are complete
      mZip.next_out = scratch;
      mZip.avail_out = sizeof scratch;
      const int status = inflate(&mZip, Z_NO_FLUSH);
      if (status == Z_STREAM_END || mZip.avail_out != sizeof scratch) return;
      if (status != Z_OK && status != Z_BUF_ERROR) failCorrupt(status);
    }
  }

 private:
  size_t readFile(unsigned char* out, size_t size) {
    const size_t got = std::fread(out, 1, size, mFile);
    if (got < size && std::ferror(mFile)) fail(mPath, "read error: " + systemError());
    return got;
  }

  bool fillInput() {
    const size_t got = readFile(mInput.data(), mInput.size());
    mZip.next_in = mInput.data();
    mZip.avail_in = static_cast<uInt>(got);
    return got > 0;
  }

  [[noreturn]] void failCorrupt(int status) {
    fail(mPath, std::string("corrupt gzip data: ") + (mZip.msg ? mZip.msg : zError(status)));
  }

  std::string mPath;
  bool mGzip;
  std::FILE* mFile = nullptr;
  uint64_t mFileSize = 0;
  z_stream mZip{};
  std::vector<unsigned char> mInput;
  bool mEnd = false;
  bool mCutShort = false;
};

[[noreturn]] void failTruncated(const std::string& path, uint64_t expected, uint64_t found,
                                bool cutShort) {
  fail(path, "truncated data: expected " + std::to_string(expected) + " bytes of samples, found " +
                 std::to_string(found) + (cutShort ? " (the gzip data ends early)" : ""));
}

// Skips `count` decoded bytes; false when the stream ends first.
bool skipBytes(ByteStream& stream, uint64_t count) {
  std::vector<unsigned char> scratch(static_cast<size_t>(std::min<uint64_t>(count, kChunkBytes)));
  while (count > 0) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(count, scratch.size()));
    if (stream.read(scratch.data(), want) < want) return false;
    count -= want;
  }
  return true;
}

template <class T>
void convertValues(const unsigned char* in, size_t count, ByteOrder order, float* out) {
  for (size_t i = 0; i < count; ++i)
    out[i] = static_cast<float>(loadValue<T>(in + i * sizeof(T), order));
}

// float64 to float32 with values beyond the float range going to +-Inf explicitly (a plain
// cast of such a value is undefined behaviour). Returns how many did.
size_t convertDoubles(const unsigned char* in, size_t count, ByteOrder order, float* out) {
  constexpr double kMax = std::numeric_limits<float>::max();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  size_t overflowed = 0;
  for (size_t i = 0; i < count; ++i) {
    const double x = loadValue<double>(in + i * sizeof(double), order);
    if (std::isfinite(x) && std::fabs(x) > kMax) {
      out[i] = x > 0.0 ? kInf : -kInf;
      ++overflowed;
    } else {
      out[i] = static_cast<float>(x);
    }
  }
  return overflowed;
}

size_t convertChunk(StoredType type, const unsigned char* in, size_t count, ByteOrder order,
                    float* out) {
  SW_CHECK(convertsToFloat(type));
  switch (type) {
    case StoredType::kInt8:
      convertValues<int8_t>(in, count, order, out);
      return 0;
    case StoredType::kInt16:
      convertValues<int16_t>(in, count, order, out);
      return 0;
    case StoredType::kInt32:
      convertValues<int32_t>(in, count, order, out);
      return 0;
    case StoredType::kUint32:
      convertValues<uint32_t>(in, count, order, out);
      return 0;
    case StoredType::kFloat64:
      return convertDoubles(in, count, order, out);
    case StoredType::kUint8:
    case StoredType::kUint16:
    case StoredType::kFloat32:
      break;
  }
  return 0;
}

}  // namespace

size_t storedBytes(StoredType type) {
  switch (type) {
    case StoredType::kUint8:
    case StoredType::kInt8:
      return 1;
    case StoredType::kUint16:
    case StoredType::kInt16:
      return 2;
    case StoredType::kFloat32:
    case StoredType::kInt32:
    case StoredType::kUint32:
      return 4;
    case StoredType::kFloat64:
      return 8;
  }
  return 0;
}

const char* storedTypeName(StoredType type) {
  switch (type) {
    case StoredType::kUint8:
      return "uint8";
    case StoredType::kUint16:
      return "uint16";
    case StoredType::kFloat32:
      return "float32";
    case StoredType::kInt8:
      return "int8";
    case StoredType::kInt16:
      return "int16";
    case StoredType::kInt32:
      return "int32";
    case StoredType::kUint32:
      return "uint32";
    case StoredType::kFloat64:
      return "float64";
  }
  return "unknown";
}

SampleType loadedType(StoredType type) {
  switch (type) {
    case StoredType::kUint8:
      return SampleType::kUint8;
    case StoredType::kUint16:
      return SampleType::kUint16;
    default:
      return SampleType::kFloat32;
  }
}

StoredType storedTypeOf(SampleType type) {
  switch (type) {
    case SampleType::kUint8:
      return StoredType::kUint8;
    case SampleType::kUint16:
      return StoredType::kUint16;
    case SampleType::kFloat32:
      return StoredType::kFloat32;
  }
  return StoredType::kUint8;
}

uint64_t checkVolumeBudget(const Dims& dims, SampleType type, uint64_t budgetBytes,
                           const std::string& where) {
  if (dims.x > 0 && dims.y > 0 && dims.z > 0) {
    uint64_t bytes = 0;
    if (__builtin_mul_overflow(static_cast<uint64_t>(dims.x), static_cast<uint64_t>(dims.y),
                               &bytes) ||
        __builtin_mul_overflow(bytes, static_cast<uint64_t>(dims.z), &bytes) ||
        __builtin_mul_overflow(bytes, static_cast<uint64_t>(bytesPerSample(type)), &bytes))
      fail(where, "a " + dimsText(dims) + " " + sampleTypeName(type) +
                      " volume needs more than 16 EiB, more than the memory budget of " +
                      bytesText(budgetBytes) + " (a corrupt header or a wrong size?)");
  }
  return checkMemoryBudget(dims, type, budgetBytes, where);
}

Volume readSamples(const SampleSource& source, const SampleLayout& layout,
                   const LoadOptions& options, const std::string& where) {
  const SampleType type = loadedType(layout.type);
  const uint64_t loadedBytes =
      checkVolumeBudget(layout.dims, type, options.memoryBudgetBytes, where);
  const size_t width = storedBytes(layout.type);
  const uint64_t count = loadedBytes / bytesPerSample(type);
  uint64_t total = 0;
  if (__builtin_mul_overflow(count, static_cast<uint64_t>(width), &total))
    fail(where, "the samples of a " + dimsText(layout.dims) + " volume need more than 16 EiB");

  uint64_t offset = source.offset;
  if (!source.gzip && __builtin_add_overflow(offset, source.skip, &offset))
    fail(source.path, "byte offset of the samples is beyond any file size");
  ByteStream stream(source.path, offset, source.gzip);
  if (!source.gzip) {
    // Size problems of a plain file are known before allocating anything.
    const uint64_t available = stream.fileSize() > offset ? stream.fileSize() - offset : 0;
    if (available < total) failTruncated(source.path, total, available, false);
    if (source.exactSize && available > total)
      fail(source.path, "header/size mismatch: the file is " + std::to_string(stream.fileSize()) +
                            " bytes, but " + std::to_string(offset) +
                            " bytes before the samples and " + std::to_string(total) +
                            " bytes of " + dimsText(layout.dims) + " " +
                            storedTypeName(layout.type) + " samples add up to " +
                            std::to_string(offset + total) + " bytes");
  } else if (!skipBytes(stream, source.skip)) {
    failTruncated(source.path, total, 0, stream.cutShort());
  }

  Volume volume(type, layout.dims, layout.spacing);
  std::optional<Progress> progress;
  if (options.progress) progress.emplace("loading " + baseName(where), total);

  uint64_t done = 0;
  if (!convertsToFloat(layout.type)) {
    auto* out = static_cast<unsigned char*>(volume.data());
    while (done < total) {
      const size_t want = static_cast<size_t>(std::min<uint64_t>(total - done, kChunkBytes));
      const size_t got = stream.read(out + done, want);
      if (got < want) failTruncated(source.path, total, done + got, stream.cutShort());
      toHostOrder(out + done, got / width, width, layout.order);
      done += got;
      if (progress) progress->update(done);
    }
  } else {
    std::vector<unsigned char> chunk(static_cast<size_t>(std::min<uint64_t>(total, kChunkBytes)));
    float* out = volume.samples<float>();
    uint64_t overflowed = 0;
    while (done < total) {
      const size_t want = static_cast<size_t>(std::min<uint64_t>(total - done, chunk.size()));
      const size_t got = stream.read(chunk.data(), want);
      if (got < want) failTruncated(source.path, total, done + got, stream.cutShort());
      overflowed +=
          convertChunk(layout.type, chunk.data(), got / width, layout.order, out + done / width);
      done += got;
      if (progress) progress->update(done);
    }
    appendClause(volume.info.note,
                 std::string(storedTypeName(layout.type)) + " samples converted to float32");
    if (overflowed > 0)
      appendClause(volume.info.note, std::to_string(overflowed) +
                                         " float64 samples beyond the float32 range became +-Inf");
  }
  stream.checkTrailer();
  if (progress) progress->finish();
  return volume;
}

void finishVolume(Volume& volume, const std::string& source, const std::string& format) {
  volume.info.source = source;
  volume.info.format = format;
  volume.finalize();
  if (volume.nanCount() > 0 || volume.infCount() > 0)
    appendClause(volume.info.note, std::to_string(volume.nanCount()) + " NaN and " +
                                       std::to_string(volume.infCount()) +
                                       " infinite samples (NaN is transparent, +-Inf clamps)");
}

std::vector<unsigned char> readPrefix(const std::string& path, bool gzip, size_t maxBytes) {
  ByteStream stream(path, 0, gzip);
  std::vector<unsigned char> bytes(
      gzip ? maxBytes : static_cast<size_t>(std::min<uint64_t>(maxBytes, stream.fileSize())));
  bytes.resize(stream.read(bytes.data(), bytes.size()));
  return bytes;
}

bool hasGzipMagic(const std::string& path) {
  const auto bytes = readPrefix(path, false, 2);
  return bytes.size() == 2 && bytes[0] == kGzipMagic0 && bytes[1] == kGzipMagic1;
}

uint64_t regularFileSize(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) fail(path, "cannot open: " + systemError());
  if (!S_ISREG(info.st_mode)) fail(path, "not a regular file");
  return static_cast<uint64_t>(info.st_size);
}

void appendClause(std::string& text, const std::string& clause) {
  if (!text.empty()) text += "; ";
  text += clause;
}

std::string baseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string printableExcerpt(const void* bytes, size_t size, size_t maxChars) {
  const auto* p = static_cast<const unsigned char*>(bytes);
  std::string text;
  size_t i = 0;
  for (; i < size && text.size() < maxChars; ++i) {
    if (p[i] >= 0x20 && p[i] < 0x7f) {
      text += static_cast<char>(p[i]);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", p[i]);
      text += escaped;
    }
  }
  if (i < size) text += "...";
  return text;
}

}  // namespace sw::volume
