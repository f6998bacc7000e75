#pragma once
// The part every volume reader shares: reading the block of samples that follows a header.
// The samples are a plain byte range of a file, or part of the decoded stream of a gzip or
// zlib file (byte_stream.h). They are read in chunks of at most 4 MiB, converted to host
// byte order (and, for types the Volume does not store, to float32), with progress on a
// terminal. The memory budget is checked before anything is allocated, and a file with
// fewer bytes than the header promises is an error, never a volume with a zero-filled tail.
//
// Every length taken from a file is bounded by the caller before it reaches these
// functions, or by checkVolumeBudget() here.

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "volume/load_options.h"
#include "volume/volume.h"

namespace sw::volume {

class ByteStream;
class TextSamples;

// Sample types as files store them. The first three load as they are; the others convert
// to float32, which docs/rendering-contract.md then normalises by min/max (readers say so in
// info.note).
enum class StoredType { kUint8, kUint16, kFloat32, kInt8, kInt16, kInt32, kUint32, kFloat64 };

size_t storedBytes(StoredType type);
const char* storedTypeName(StoredType type);  // "uint8", "int16", "float64", ...
SampleType loadedType(StoredType type);
StoredType storedTypeOf(SampleType type);
inline bool convertsToFloat(StoredType type) {
  return loadedType(type) == SampleType::kFloat32 && type != StoredType::kFloat32;
}

// Where the samples lie in their file.
struct SampleSource {
  std::string path;     // the file holding the samples; named in every message about them
  uint64_t offset = 0;  // byte offset in the file where the stored (maybe gzip) stream starts
  bool gzip = false;    // the bytes from offset on are gzip or zlib data
  // The samples are numbers written as text (text_samples.h), in host byte order once read;
  // skip and trailingBytes then count the stored bytes of the values before and after them.
  bool text = false;
  uint64_t skip = 0;  // decoded bytes between the start of the stream and the first sample
  // Uncompressed only: the samples must end exactly at the end of the file. A file that is
  // longer than header + samples most likely has a wrong header (sizes or type), so it is a
  // "header/size mismatch" rather than a volume of shifted data.
  bool exactSize = false;
  // With exactSize (or text): bytes that must follow the samples (the later timepoints of a 4-D
  // file).
  uint64_t trailingBytes = 0;
};

// What the samples are.
struct SampleLayout {
  StoredType type = StoredType::kUint8;
  ByteOrder order = ByteOrder::kLittle;
  Dims dims;
  glm::dvec3 spacing{1.0, 1.0, 1.0};
};

// checkMemoryBudget() made safe for any positive dims: a product that overflows 64 bits is
// reported as over budget (checkMemoryBudget's own 128-bit product could wrap for sizes
// near 2^63). Returns the byte count of the loaded volume.
uint64_t checkVolumeBudget(const Dims& dims, SampleType type, uint64_t budgetBytes,
                           const std::string& where);

// Stored bytes of one volume of `layout`, after checkVolumeBudget() of the loaded volume
// (errors name `where`): the size a reader steps over per timepoint.
uint64_t storedSampleBytes(const SampleLayout& layout, const LoadOptions& options,
                           const std::string& where);

// Everything about the samples that is known before reading them, checked as reading them
// would check it: the memory budget for the loaded volume (errors name `where`, the header
// the dims came from), the file (it opens, is a regular file, the offset can be reached)
// and, for a plain file, its size (truncated data; with exactSize, a header/size mismatch).
// What only decoding can tell (a short gzip stream, a corrupt one) is left to SampleReader.
// Returns the byte count of the loaded samples.
uint64_t checkSamples(const SampleSource& source, const SampleLayout& layout,
                      const LoadOptions& options, const std::string& where);

// A 4-D file holds `timepoints` volumes of `volumeBytes` stored bytes each, one after the
// other; points `source` at volume `timepoint` (options.timepoint): a plain file is read from
// that volume's first byte on (seeking, never reading the earlier ones), a gzip stream steps
// over the earlier volumes' decoded bytes. An out-of-range timepoint is the sw::Error
// "WHERE: --timepoint T is out of range: the volume has N timepoints (0 to N-1)". volumeBytes
// must already be bounded (checkVolumeBudget). Returns the clause for info.note
// ("timepoint T of N"), empty for a file of one volume.
std::string selectTimepoint(SampleSource& source, uint64_t volumeBytes, int64_t timepoints,
                            int64_t timepoint, const std::string& where);

// What only reading the samples reveals (the header cannot say).
struct SampleReport {
  uint64_t overflowed = 0;  // float64 samples beyond the float32 range, stored as +-Inf
};

// Reads the samples of `source` in order, in the loaded type and host byte order, into
// memory the caller owns: a whole Volume (loadVolume) or one chunk at a time (streaming).
// Memory of its own, whatever the volume's size: at most 4 MiB of stored samples (for type
// conversion, or while stepping over gzip skip bytes) plus the ByteStream's.
// The constructor runs checkSamples() and, for gzip, steps over the decoded skip bytes.
// A file shorter than the header promises is the sw::Error "PATH: truncated data: expected
// N bytes of samples, found M" (N, M in stored bytes), whatever pieces the caller asks for.
// progressLabel names the progress line ("loading brain.nii.gz"), shown only when
// options.progress is set.
class SampleReader {
 public:
  SampleReader(const SampleSource& source, const SampleLayout& layout, const LoadOptions& options,
               const std::string& where, const std::string& progressLabel);
  ~SampleReader();
  SampleReader(const SampleReader&) = delete;
  SampleReader& operator=(const SampleReader&) = delete;

  SampleType type() const { return loadedType(mLayout.type); }
  size_t sampleBytes() const { return bytesPerSample(type()); }  // of one loaded sample
  uint64_t loadedBytes() const { return mLoadedBytes; }          // of all loaded samples

  // Writes the next `bytes` bytes of loaded samples to `out` (any alignment). `bytes` must be
  // a whole number of samples and at most what is left (a programming error otherwise).
  void read(void* out, size_t bytes);
  // After the last read (all samples read): checks the gzip trailer and ends the progress.
  SampleReport finish();

 private:
  SampleSource mSource;
  SampleLayout mLayout;
  uint64_t mLoadedBytes = 0;
  uint64_t mStoredBytes = 0;  // what the header promises: samples times stored width
  uint64_t mDone = 0;         // stored bytes read so far
  std::unique_ptr<ByteStream> mStream;
  std::unique_ptr<TextSamples> mText;   // text samples only
  std::vector<unsigned char> mScratch;  // stored samples awaiting conversion
  std::optional<Progress> mProgress;
  SampleReport mReport;
};

// The clause a reader adds to info.note for samples converted to float32 ("int16 samples
// converted to float32"): known from the header, so a VolumeDescription's note has it,
// first. Empty for types loaded as stored.
std::string conversionClause(StoredType type);

// Finishes a volume whose info is its description's and whose samples are filled (by
// loadVolume, or by whoever received streamed samples): adds the report's overflow clause
// right after the conversion clause, where loadVolume has always put it, finalizes, and
// appends the NaN and infinite sample counts. The volume is then what loadVolume returns.
void finishVolume(Volume& volume, const SampleReport& report);

// Up to maxBytes from the start of the file, or of its decoded gzip stream; fewer when the
// file (stream) is shorter. Headers are read this way, so their length is always bounded.
std::vector<unsigned char> readPrefix(const std::string& path, bool gzip, size_t maxBytes);

// True when the file starts with the gzip magic bytes 1f 8b.
bool hasGzipMagic(const std::string& path);

// Size of a regular file; sw::Error naming the path when it is missing or not a file.
uint64_t regularFileSize(const std::string& path);

// "a; b": adds a clause to an info.note or info.orientation text.
void appendClause(std::string& text, const std::string& clause);

// The file name without its folders, for progress labels.
std::string baseName(const std::string& path);

// A short printable rendering of bytes from a file for messages: at most maxChars, with
// anything unprintable written as \xHH.
std::string printableExcerpt(const void* bytes, size_t size, size_t maxChars = 40);

}  // namespace sw::volume
