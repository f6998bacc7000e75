#include "volume/text_samples.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "volume/byte_stream.h"

namespace sw::volume {

namespace {

constexpr size_t kBufferBytes = size_t{64} << 10;
constexpr size_t kMaxTokenChars = 64;

bool isSeparator(unsigned char c) { return std::isspace(c) != 0; }

template <class T>
void storeAs(T value, unsigned char* out) {
  std::memcpy(out, &value, sizeof value);
}

// An integer token in [lo, hi]; false for anything else (a fraction, garbage, out of range).
bool parseInteger(const std::string& token, int64_t lo, int64_t hi, int64_t& value) {
  errno = 0;
  char* end = nullptr;
  const long long parsed = std::strtoll(token.c_str(), &end, 10);
  if (errno != 0 || end != token.c_str() + token.size() || parsed < lo || parsed > hi) return false;
  value = parsed;
  return true;
}

// A finite or infinite number or nan; false for garbage.
bool parseReal(const std::string& token, double& value) {
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size();
}

}  // namespace

TextSamples::TextSamples(ByteStream& stream, StoredType type, const std::string& path,
                         uint64_t expected)
    : mStream(stream), mType(type), mPath(path), mExpected(expected), mBuffer(kBufferBytes) {}

bool TextSamples::nextToken(std::string& token) {
  token.clear();
  while (true) {
    if (mPos == mEnd) {
      mEnd = mStream.read(mBuffer.data(), mBuffer.size());
      mPos = 0;
      if (mEnd == 0) return !token.empty();
    }
    const unsigned char c = mBuffer[mPos];
    if (isSeparator(c)) {
      ++mPos;
      if (!token.empty()) return true;
      continue;
    }
    if (token.size() == kMaxTokenChars)
      fail(mPath, "ascii data: value " + std::to_string(mIndex) + " is longer than " +
                      std::to_string(kMaxTokenChars) + " characters");
    token.push_back(static_cast<char>(c));
    ++mPos;
  }
}

void TextSamples::store(const std::string& token, unsigned char* out) {
  int64_t whole = 0;
  double real = 0.0;
  bool ok = false;
  switch (mType) {
    case StoredType::kUint8:
      if ((ok = parseInteger(token, 0, 255, whole))) storeAs(static_cast<uint8_t>(whole), out);
      break;
    case StoredType::kInt8:
      if ((ok = parseInteger(token, -128, 127, whole))) storeAs(static_cast<int8_t>(whole), out);
      break;
    case StoredType::kUint16:
      if ((ok = parseInteger(token, 0, 65535, whole))) storeAs(static_cast<uint16_t>(whole), out);
      break;
    case StoredType::kInt16:
      if ((ok = parseInteger(token, -32768, 32767, whole)))
        storeAs(static_cast<int16_t>(whole), out);
      break;
    case StoredType::kInt32:
      if ((ok = parseInteger(token, std::numeric_limits<int32_t>::min(),
                             std::numeric_limits<int32_t>::max(), whole)))
        storeAs(static_cast<int32_t>(whole), out);
      break;
    case StoredType::kUint32:
      if ((ok = parseInteger(token, 0, std::numeric_limits<uint32_t>::max(), whole)))
        storeAs(static_cast<uint32_t>(whole), out);
      break;
    case StoredType::kFloat32:
      // Beyond the float range is refused rather than made infinite.
      ok = parseReal(token, real) &&
           !(std::isfinite(real) && std::fabs(real) > static_cast<double>(std::numeric_limits<float>::max()));
      if (ok) storeAs(static_cast<float>(real), out);
      break;
    case StoredType::kFloat64:
      if ((ok = parseReal(token, real))) storeAs(real, out);
      break;
  }
  if (!ok)
    fail(mPath,
         "ascii data: value " + std::to_string(mIndex) + " '" +
             sw::volume::printableExcerpt(token.data(), token.size()) + "' is not " +
             (mType == StoredType::kFloat32 || mType == StoredType::kFloat64 ? "a number"
                                                                             : "an integer") +
             " in the range of " + storedTypeName(mType));
}

void TextSamples::failTooFew() {
  fail(mPath, "ascii data: expected " + std::to_string(mExpected) + " values, found only " +
                  std::to_string(mIndex));
}

void TextSamples::read(unsigned char* out, size_t count) {
  const size_t width = storedBytes(mType);
  std::string token;
  for (size_t i = 0; i < count; ++i) {
    if (!nextToken(token)) failTooFew();
    store(token, out + i * width);
    ++mIndex;
  }
}

void TextSamples::skip(uint64_t count) {
  unsigned char scratch[sizeof(double)];
  std::string token;
  for (uint64_t i = 0; i < count; ++i) {
    if (!nextToken(token)) failTooFew();
    store(token, scratch);
    ++mIndex;
  }
}

void TextSamples::finish() {
  std::string token;
  if (mIndex < mExpected) skip(mExpected - mIndex);
  if (nextToken(token))
    fail(mPath, "ascii data: more values than the " + std::to_string(mExpected) +
                    " the sizes give (value " + std::to_string(mIndex) + " is '" +
                    sw::volume::printableExcerpt(token.data(), token.size()) + "')");
}

}  // namespace sw::volume
