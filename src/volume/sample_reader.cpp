#include "volume/sample_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "core/text_file.h"
#include "volume/byte_order.h"
#include "volume/byte_stream.h"
#include "volume/memory_budget.h"
#include "volume/text_samples.h"

namespace sw::volume {

namespace {

// Samples move in chunks this large: big enough that per-call costs vanish, small enough
// that converting types needs only this much extra memory. A multiple of every sample width.
constexpr size_t kChunkBytes = size_t{4} << 20;
constexpr uint64_t kMaxInflateRatio = 1040;
constexpr unsigned char kGzipMagic0 = 0x1f;
constexpr unsigned char kGzipMagic1 = 0x8b;

std::string systemError() { return std::strerror(errno); }

[[noreturn]] void failTruncated(const std::string& path, uint64_t expected, uint64_t found,
                                bool cutShort) {
  fail(path, "truncated data: expected " + std::to_string(expected) + " bytes of samples, found " +
                 std::to_string(found) + (cutShort ? " (the gzip data ends early)" : ""));
}

// Converted samples are stored through memcpy: a streamed chunk may start at any byte.
void storeFloat(float value, unsigned char* out) { std::memcpy(out, &value, sizeof value); }

template <class T>
void convertValues(const unsigned char* in, size_t count, ByteOrder order, unsigned char* out) {
  for (size_t i = 0; i < count; ++i)
    storeFloat(static_cast<float>(loadValue<T>(in + i * sizeof(T), order)),
               out + i * sizeof(float));
}

// float64 to float32 with values beyond the float range going to +-Inf explicitly (a plain
// cast of such a value is undefined behaviour). Returns how many did.
size_t convertDoubles(const unsigned char* in, size_t count, ByteOrder order, unsigned char* out) {
  constexpr double kMax = std::numeric_limits<float>::max();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  size_t overflowed = 0;
  for (size_t i = 0; i < count; ++i) {
    const double x = loadValue<double>(in + i * sizeof(double), order);
    if (std::isfinite(x) && std::fabs(x) > kMax) {
      storeFloat(x > 0.0 ? kInf : -kInf, out + i * sizeof(float));
      ++overflowed;
    } else {
      storeFloat(static_cast<float>(x), out + i * sizeof(float));
    }
  }
  return overflowed;
}

size_t convertChunk(StoredType type, const unsigned char* in, size_t count, ByteOrder order,
                    unsigned char* out) {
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

std::string overflowClause(uint64_t count) {
  return std::to_string(count) + " float64 samples beyond the float32 range became +-Inf";
}

// The samples' file, open at the start of the stored stream, and their size.
struct OpenedSamples {
  std::unique_ptr<ByteStream> stream;
  uint64_t loadedBytes = 0;
  uint64_t storedBytes = 0;
};

// Every value written as text takes a character and all but the last a separator: a file
// too short for that is refused before anything is allocated.
void checkTextSize(const SampleSource& source, uint64_t fileSize, size_t width, uint64_t total) {
  const uint64_t values = (source.skip + total + source.trailingBytes) / width;
  const uint64_t available = fileSize > source.offset ? fileSize - source.offset : 0;
  uint64_t needed = 0;
  if (__builtin_mul_overflow(values, uint64_t{2}, &needed) || available + 1 < needed)
    fail(source.path, "truncated data: " + std::to_string(values) +
                          " values written as text need at least " +
                          std::to_string(values * 2 - 1) + " bytes, the file holds " +
                          std::to_string(available) + " after the header");
}

// Every check that comes before reading a sample, in the order loading has always made
// them, so that the first problem found is the one reported.
OpenedSamples openSamples(const SampleSource& source, const SampleLayout& layout,
                          const LoadOptions& options, const std::string& where) {
  OpenedSamples opened;
  const SampleType type = loadedType(layout.type);
  opened.loadedBytes = checkVolumeBudget(layout.dims, type, options.memoryBudgetBytes, where);
  const size_t width = storedBytes(layout.type);
  const uint64_t count = opened.loadedBytes / bytesPerSample(type);
  uint64_t total = 0;
  if (__builtin_mul_overflow(count, static_cast<uint64_t>(width), &total))
    fail(where, "the samples of a " + dimsText(layout.dims) + " volume need more than 16 EiB");
  opened.storedBytes = total;

  uint64_t offset = source.offset;
  if (!source.gzip && !source.text && __builtin_add_overflow(offset, source.skip, &offset))
    fail(source.path, "byte offset of the samples is beyond any file size");
  opened.stream = std::make_unique<ByteStream>(source.path, offset, source.gzip);
  if (source.text) {
    checkTextSize(source, opened.stream->fileSize(), width, total);
  } else if (source.gzip) {
    // deflate expands at most 1032:1 (zlib's documented limit); 1040 leaves room for
    // rounding. A stream too short for what the header claims is refused before anything
    // is allocated for it.
    const uint64_t fileSize = opened.stream->fileSize();
    const uint64_t compressed = fileSize > offset ? fileSize - offset : 0;
    uint64_t most = 0;
    uint64_t needed = 0;
    if (!__builtin_mul_overflow(compressed, kMaxInflateRatio, &most) &&
        !__builtin_add_overflow(total, source.skip, &needed) && needed > most)
      fail(source.path,
           "truncated data: expected " + std::to_string(total) + " bytes of samples" +
               (source.skip ? " after " + std::to_string(source.skip) + " bytes" : "") + ", but " +
               std::to_string(compressed) + " bytes of gzip data decode to at most " +
               std::to_string(most) + " (deflate expands at most 1032:1)");
  } else {
    // Size problems of a plain file are known before allocating anything.
    const uint64_t fileSize = opened.stream->fileSize();
    const uint64_t available = fileSize > offset ? fileSize - offset : 0;
    if (available < total) failTruncated(source.path, total, available, false);
    const uint64_t trailing = source.exactSize ? source.trailingBytes : 0;
    if (available - total < trailing)
      failTruncated(source.path, total + trailing, available, false);
    if (source.exactSize && available - total > trailing)
      fail(source.path,
           "header/size mismatch: the file is " + std::to_string(fileSize) + " bytes, but " +
               std::to_string(offset) + " bytes before the samples and " + std::to_string(total) +
               " bytes of " + dimsText(layout.dims) + " " + storedTypeName(layout.type) +
               " samples" +
               (trailing ? " and " + std::to_string(trailing) + " bytes of later timepoints" : "") +
               " add up to " + std::to_string(offset + total + trailing) + " bytes");
  }
  return opened;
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

uint64_t storedSampleBytes(const SampleLayout& layout, const LoadOptions& options,
                           const std::string& where) {
  const SampleType type = loadedType(layout.type);
  const uint64_t loaded = checkVolumeBudget(layout.dims, type, options.memoryBudgetBytes, where);
  uint64_t stored = 0;
  if (__builtin_mul_overflow(loaded / bytesPerSample(type),
                             static_cast<uint64_t>(storedBytes(layout.type)), &stored))
    fail(where, "the samples of a " + dimsText(layout.dims) + " volume need more than 16 EiB");
  return stored;
}

uint64_t checkSamples(const SampleSource& source, const SampleLayout& layout,
                      const LoadOptions& options, const std::string& where) {
  return openSamples(source, layout, options, where).loadedBytes;
}

SampleReader::SampleReader(const SampleSource& source, const SampleLayout& layout,
                           const LoadOptions& options, const std::string& where,
                           const std::string& progressLabel)
    : mSource(source), mLayout(layout) {
  OpenedSamples opened = openSamples(source, layout, options, where);
  mStream = std::move(opened.stream);
  mLoadedBytes = opened.loadedBytes;
  mStoredBytes = opened.storedBytes;
  const size_t width = storedBytes(layout.type);
  if (source.text) {
    mText =
        std::make_unique<TextSamples>(*mStream, layout.type, source.path,
                                      (source.skip + mStoredBytes + source.trailingBytes) / width);
    mText->skip(source.skip / width);
  } else if (source.gzip && !mStream->skip(source.skip)) {
    failTruncated(source.path, mStoredBytes, 0, mStream->cutShort());
  }
  if (options.progress) mProgress.emplace(progressLabel, mStoredBytes);
}

SampleReader::~SampleReader() = default;

void SampleReader::read(void* out, size_t bytes) {
  const size_t width = storedBytes(mLayout.type);
  SW_CHECK_EQ(bytes % sampleBytes(), size_t{0});
  uint64_t samples = bytes / sampleBytes();
  SW_CHECK_LE(samples, (mStoredBytes - mDone) / width);
  const bool convert = convertsToFloat(mLayout.type);
  if (convert && mScratch.empty())
    mScratch.resize(static_cast<size_t>(std::min<uint64_t>(mStoredBytes, kChunkBytes)));
  auto* next = static_cast<unsigned char*>(out);
  while (samples > 0) {
    // Whole samples, at most kChunkBytes of them stored: the pieces loading has always read.
    const size_t piece = static_cast<size_t>(std::min<uint64_t>(samples, kChunkBytes / width));
    const size_t want = piece * width;
    unsigned char* in = convert ? mScratch.data() : next;
    if (mText) {
      mText->read(in, piece);
    } else if (const size_t got = mStream->read(in, want); got < want) {
      failTruncated(mSource.path, mStoredBytes, mDone + got, mStream->cutShort());
    }
    if (convert) {
      mReport.overflowed += convertChunk(mLayout.type, in, piece, mLayout.order, next);
    } else {
      toHostOrder(next, piece, width, mLayout.order);
    }
    next += piece * sampleBytes();
    samples -= piece;
    mDone += want;
    if (mProgress) mProgress->update(mDone);
  }
}

SampleReport SampleReader::finish() {
  SW_CHECK_EQ(mDone, mStoredBytes);
  if (mText) {
    mText->finish();
  } else {
    mStream->checkTrailer();
  }
  if (mProgress) mProgress->finish();
  return mReport;
}

std::string selectTimepoint(SampleSource& source, uint64_t volumeBytes, int64_t timepoints,
                            int64_t timepoint, const std::string& where) {
  SW_CHECK_GE(timepoints, int64_t{1});
  if (timepoint < 0 || timepoint >= timepoints)
    fail(where,
         "--timepoint " + std::to_string(timepoint) + " is out of range: the volume has " +
             std::to_string(timepoints) +
             (timepoints == 1 ? " timepoint (0)"
                              : " timepoints (0 to " + std::to_string(timepoints - 1) + ")"));
  if (timepoints == 1) return "";
  // A plain file seeks to the volume; a decoded stream (gzip, text) steps over the others.
  const bool decoded = source.gzip || source.text;
  const auto before = static_cast<uint64_t>(timepoint);
  const auto after = static_cast<uint64_t>(timepoints - 1 - timepoint);
  uint64_t skipped = 0;
  uint64_t trailing = 0;
  if (__builtin_mul_overflow(before, volumeBytes, &skipped) ||
      __builtin_mul_overflow(after, volumeBytes, &trailing) ||
      __builtin_add_overflow(decoded ? source.skip : source.offset, skipped,
                             decoded ? &source.skip : &source.offset))
    fail(where, std::to_string(timepoints) + " timepoints of " + std::to_string(volumeBytes) +
                    " bytes are beyond any file size");
  source.trailingBytes = trailing;
  return "timepoint " + std::to_string(timepoint) + " of " + std::to_string(timepoints);
}

std::string conversionClause(StoredType type) {
  if (!convertsToFloat(type)) return "";
  return std::string(storedTypeName(type)) + " samples converted to float32";
}

void finishVolume(Volume& volume, const SampleReport& report) {
  if (report.overflowed > 0) {
    // Only float64 overflows, and a float64 volume's note starts with its conversion clause.
    const std::string converted = conversionClause(StoredType::kFloat64);
    SW_CHECK(volume.info.note.rfind(converted, 0) == 0);
    volume.info.note.insert(converted.size(), "; " + overflowClause(report.overflowed));
  }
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
  // erase, not resize: the read never returns more than asked, and resize's growing path
  // draws a false -Wstringop-overflow from GCC 12 once read() is out of line.
  const size_t got = stream.read(bytes.data(), bytes.size());
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(got), bytes.end());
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
  return sw::printableExcerpt(std::string_view(static_cast<const char*>(bytes), size), maxChars);
}

}  // namespace sw::volume
