#pragma once
// Little-endian integers, the byte order of everything shearwall writes itself (the wire
// protocol, intermediate-image codecs, PFM images), and the byte swaps that files in the
// other order need (volume/byte_order.h). One definition for every module: the same bytes
// whatever the host's order (a swap on a big-endian host, a plain copy on a little-endian
// one). Every access goes through memcpy, so no buffer needs to be aligned.

#include <bit>
#include <cstdint>
#include <cstring>

namespace sw {

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "mixed-endian hosts are not supported");
inline constexpr bool kLittleEndianHost = std::endian::native == std::endian::little;

inline uint16_t byteSwap(uint16_t value) { return __builtin_bswap16(value); }
inline uint32_t byteSwap(uint32_t value) { return __builtin_bswap32(value); }
inline uint64_t byteSwap(uint64_t value) { return __builtin_bswap64(value); }

// An unsigned integer between host order and little-endian order (the same operation both
// ways).
template <class T>
T littleEndian(T value) {
  static_assert(sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
  if constexpr (kLittleEndianHost) {
    return value;
  } else {
    return byteSwap(value);
  }
}

// Writes `value` as sizeof(T) little-endian bytes at `out`.
template <class T>
void storeLittleEndian(T value, void* out) {
  value = littleEndian(value);
  std::memcpy(out, &value, sizeof value);
}

// Reads sizeof(T) little-endian bytes at `in`.
template <class T>
T loadLittleEndian(const void* in) {
  T value;
  std::memcpy(&value, in, sizeof value);
  return littleEndian(value);
}

}  // namespace sw
