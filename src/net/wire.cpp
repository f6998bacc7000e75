#include "net/wire.h"

#include <bit>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/little_endian.h"

namespace sw::net {

void WireWriter::unsignedLe(uint64_t v, int count) {
  uint8_t bytes[8];
  storeLittleEndian(v, bytes);  // the low `count` bytes come first
  mBytes.insert(mBytes.end(), bytes, bytes + count);
}

void WireWriter::f64(double v) { u64(std::bit_cast<uint64_t>(v)); }

void WireWriter::string(std::string_view text) { bytes(text.data(), text.size()); }

void WireWriter::bytes(const void* data, size_t size) {
  u32(static_cast<uint32_t>(size));
  raw(data, size);
}

void WireWriter::raw(const void* data, size_t size) {
  const auto* p = static_cast<const uint8_t*>(data);
  mBytes.insert(mBytes.end(), p, p + size);
}

WireReader::WireReader(const uint8_t* data, size_t size, std::string what)
    : mData(data), mSize(size), mWhat(std::move(what)) {}

void WireReader::bad(const char* field, const std::string& problem) const {
  fail(mWhat, std::string(field) + ": " + problem);
}

const uint8_t* WireReader::take(const char* field, size_t count) {
  if (count > mSize - mAt)
    bad(field, "truncated (" + std::to_string(count) + " bytes needed, " +
                   std::to_string(mSize - mAt) + " left)");
  const uint8_t* p = mData + mAt;
  mAt += count;
  return p;
}

uint8_t WireReader::u8(const char* field) { return *take(field, 1); }

uint16_t WireReader::u16(const char* field) { return loadLittleEndian<uint16_t>(take(field, 2)); }

uint32_t WireReader::u32(const char* field) { return loadLittleEndian<uint32_t>(take(field, 4)); }

uint64_t WireReader::u64(const char* field) { return loadLittleEndian<uint64_t>(take(field, 8)); }

double WireReader::f64(const char* field) { return std::bit_cast<double>(u64(field)); }

double WireReader::finite(const char* field) {
  const double v = f64(field);
  if (!std::isfinite(v)) bad(field, "not a finite number");
  return v;
}

bool WireReader::boolean(const char* field) {
  const uint8_t v = u8(field);
  if (v > 1) bad(field, "not 0 or 1 (" + std::to_string(v) + ")");
  return v == 1;
}

int64_t WireReader::ranged(const char* field, int64_t lo, int64_t hi) {
  const int64_t v = i64(field);
  if (v < lo || v > hi)
    bad(field,
        std::to_string(v) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::string WireReader::string(const char* field, size_t maxBytes) {
  const uint32_t size = u32(field);
  if (size > maxBytes)
    bad(field, "length " + std::to_string(size) + " over the limit of " + std::to_string(maxBytes));
  const uint8_t* p = take(field, size);
  return std::string(reinterpret_cast<const char*>(p), size);
}

std::vector<uint8_t> WireReader::bytes(const char* field, size_t maxBytes) {
  const uint32_t size = u32(field);
  if (size > maxBytes)
    bad(field, "length " + std::to_string(size) + " over the limit of " + std::to_string(maxBytes));
  const uint8_t* p = take(field, size);
  return std::vector<uint8_t>(p, p + size);
}

const uint8_t* WireReader::raw(const char* field, size_t size) { return take(field, size); }

void WireReader::finish() const {
  if (mAt != mSize) fail(mWhat, std::to_string(mSize - mAt) + " unexpected bytes at the end");
}

}  // namespace sw::net
