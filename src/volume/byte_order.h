#pragma once
// Byte order of stored samples and header fields. Files name their order (NRRD "endian:",
// NIfTI's sizeof_hdr, the .den magic); samples are converted to the host order as they are
// read, one fixed-width group at a time. Every access goes through memcpy, so neither the
// file buffers nor header fields need to be aligned. The swaps themselves are
// core/little_endian.h's, shared with the formats shearwall writes.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/little_endian.h"
#include "volume/load_options.h"

namespace sw::volume {

constexpr ByteOrder hostByteOrder() {
  return std::endian::native == std::endian::big ? ByteOrder::kBig : ByteOrder::kLittle;
}

constexpr const char* byteOrderName(ByteOrder order) {
  return order == ByteOrder::kBig ? "big" : "little";
}

// Reverses the bytes of each of `count` groups of `width` bytes (1, 2, 4 or 8) in place.
inline void swapGroups(void* data, size_t count, size_t width) {
  auto* bytes = static_cast<unsigned char*>(data);
  switch (width) {
    case 2:
      for (size_t i = 0; i < count; ++i) {
        uint16_t v;
        std::memcpy(&v, bytes + 2 * i, 2);
        v = byteSwap(v);
        std::memcpy(bytes + 2 * i, &v, 2);
      }
      break;
    case 4:
      for (size_t i = 0; i < count; ++i) {
        uint32_t v;
        std::memcpy(&v, bytes + 4 * i, 4);
        v = byteSwap(v);
        std::memcpy(bytes + 4 * i, &v, 4);
      }
      break;
    case 8:
      for (size_t i = 0; i < count; ++i) {
        uint64_t v;
        std::memcpy(&v, bytes + 8 * i, 8);
        v = byteSwap(v);
        std::memcpy(bytes + 8 * i, &v, 8);
      }
      break;
    default:
      break;  // single bytes have no order
  }
}

// Converts `count` groups of `width` bytes stored in `order` to host order in place.
inline void toHostOrder(void* data, size_t count, size_t width, ByteOrder order) {
  if (order != hostByteOrder()) swapGroups(data, count, width);
}

// Reads a T (an integer or float of 1, 2, 4 or 8 bytes) stored in `order` at `bytes`.
template <class T>
T loadValue(const void* bytes, ByteOrder order) {
  static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
  unsigned char buffer[sizeof(T)];
  std::memcpy(buffer, bytes, sizeof(T));
  toHostOrder(buffer, 1, sizeof(T), order);
  T value;
  std::memcpy(&value, buffer, sizeof(T));
  return value;
}

// Writes `value` at `bytes` in `order`.
template <class T>
void storeValue(T value, void* bytes, ByteOrder order) {
  static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
  unsigned char buffer[sizeof(T)];
  std::memcpy(buffer, &value, sizeof(T));
  toHostOrder(buffer, 1, sizeof(T), order);
  std::memcpy(bytes, buffer, sizeof(T));
}

}  // namespace sw::volume
