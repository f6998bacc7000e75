#pragma once
// Samples stored as text (NRRD "encoding: ascii"): numbers separated by whitespace, read from
// a ByteStream and written as binary samples of the stored type in host byte order, so that
// SampleReader converts them as it converts binary ones. Memory: one 64 KiB input buffer.
// Every problem is one sw::Error naming the file and the value's index (0-based, counted
// from the first sample of the file): a token that is not a number of the stored type (or
// is out of its range), a token longer than 64 characters, too few or too many values.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "volume/sample_reader.h"

namespace sw::volume {

class ByteStream;

class TextSamples {
 public:
  TextSamples(ByteStream& stream, StoredType type, const std::string& path, uint64_t expected);

  // Parses the next `count` values into `out` (count * storedBytes(type) bytes). Fewer than
  // `count` values left is "expected N values, found M".
  void read(unsigned char* out, size_t count);
  // Steps over `count` values, checking each.
  void skip(uint64_t count);
  // After the last read: no further value may follow.
  void finish();

 private:
  bool nextToken(std::string& token);
  void store(const std::string& token, unsigned char* out);
  [[noreturn]] void failTooFew();

  ByteStream& mStream;
  StoredType mType;
  std::string mPath;
  uint64_t mExpected;   // values in the whole file
  uint64_t mIndex = 0;  // values parsed so far
  std::vector<unsigned char> mBuffer;
  size_t mPos = 0, mEnd = 0;
};

}  // namespace sw::volume
