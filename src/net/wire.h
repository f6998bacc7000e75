#pragma once
// Explicit byte order for everything on the wire: little-endian integers
// (core/little_endian.h), IEEE-754 doubles as their 64-bit patterns, strings and byte
// strings with a 32-bit length. The writer appends to a byte vector; the reader walks a
// received payload and throws sw::Error naming the field when a value is truncated, a length
// is beyond its bound, or bytes are left over, so a malformed message is one clear error and
// never a read past the payload.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sw::net {

class WireWriter {
 public:
  WireWriter() = default;
  // Writes into `reuse` (cleared, its capacity kept): frame loops hand their last buffer back
  // so that large replies are not allocated and page-faulted in again every frame.
  explicit WireWriter(std::vector<uint8_t>&& reuse) : mBytes(std::move(reuse)) { mBytes.clear(); }
  void u8(uint8_t v) { mBytes.push_back(v); }
  void u16(uint16_t v) { unsignedLe(v, 2); }
  void u32(uint32_t v) { unsignedLe(v, 4); }
  void u64(uint64_t v) { unsignedLe(v, 8); }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void i64(int64_t v) { u64(static_cast<uint64_t>(v)); }
  void f64(double v);
  void boolean(bool v) { u8(v ? 1 : 0); }
  void string(std::string_view text);         // u32 length + bytes
  void bytes(const void* data, size_t size);  // u32 length + bytes
  void raw(const void* data, size_t size);    // no length

  std::vector<uint8_t>& data() { return mBytes; }
  std::vector<uint8_t> take() { return std::move(mBytes); }

 private:
  void unsignedLe(uint64_t v, int count);
  std::vector<uint8_t> mBytes;
};

class WireReader {
 public:
  // `what` names the message in errors ("frame reply"). The data must outlive the reader.
  WireReader(const uint8_t* data, size_t size, std::string what);
  explicit WireReader(const std::vector<uint8_t>& bytes, std::string what)
      : WireReader(bytes.data(), bytes.size(), std::move(what)) {}

  uint8_t u8(const char* field);
  uint16_t u16(const char* field);
  uint32_t u32(const char* field);
  uint64_t u64(const char* field);
  int32_t i32(const char* field) { return static_cast<int32_t>(u32(field)); }
  int64_t i64(const char* field) { return static_cast<int64_t>(u64(field)); }
  double f64(const char* field);
  // Finite doubles only: every double of the protocol is a coordinate, time or setting.
  double finite(const char* field);
  bool boolean(const char* field);
  // An integer in [lo, hi], else an error naming the field and the range.
  int64_t ranged(const char* field, int64_t lo, int64_t hi);
  std::string string(const char* field, size_t maxBytes);
  std::vector<uint8_t> bytes(const char* field, size_t maxBytes);
  // A view of the next `size` bytes (no copy).
  const uint8_t* raw(const char* field, size_t size);
  size_t remaining() const { return mSize - mAt; }
  // Throws if anything is left: a longer message than its type holds is malformed.
  void finish() const;

 private:
  const uint8_t* take(const char* field, size_t count);
  [[noreturn]] void bad(const char* field, const std::string& problem) const;
  const uint8_t* mData;
  size_t mSize;
  size_t mAt = 0;
  std::string mWhat;
};

}  // namespace sw::net
