#pragma once
// The part every volume reader shares: reading the block of samples that follows a header.
// The samples are a plain byte range of a file, or part of the decoded stream of a gzip or
// zlib file (inflate detects the wrapper itself; concatenated gzip members are one stream).
// They are read in chunks of a few MiB, converted to host byte order (and, for types the
// Volume does not store, to float32), with progress on a terminal. The memory budget is
// checked before anything is allocated, and a file with fewer bytes than the header
// promises is an error, never a volume with a zero-filled tail.
//
// Every length taken from a file is bounded by the caller before it reaches these
// functions, or by checkVolumeBudget() here.

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "volume/load_options.h"
#include "volume/volume.h"

namespace sw::volume {

// Sample types as files store them. The first three load as they are; the others convert
// to float32, which CONTRACT.md then normalises by min/max (readers say so in info.note).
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
  uint64_t skip = 0;    // decoded bytes between the start of the stream and the first sample
  // Uncompressed only: the samples must end exactly at the end of the file. A file that is
  // longer than header + samples most likely has a wrong header (sizes or type), so it is a
  // "header/size mismatch" rather than a volume of shifted data.
  bool exactSize = false;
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

// Checks the budget (errors name `where`, the header the dims came from), allocates the
// Volume and fills it from `source`. Progress is labelled "loading <file name of where>".
// A conversion to float32 is recorded in info.note. The volume is not finalized: the
// reader sets info and calls finishVolume().
Volume readSamples(const SampleSource& source, const SampleLayout& layout,
                   const LoadOptions& options, const std::string& where);

// Sets info.source and info.format, finalizes the volume and notes non-finite samples.
void finishVolume(Volume& volume, const std::string& source, const std::string& format);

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
