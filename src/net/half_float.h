#pragma once
// IEEE 754 binary16 ("half") conversion for the lossy float16 pixel format of the
// intermediate-image codecs (codec.h). Written out by hand rather than with F16C or
// _Float16 so that every host and compiler produces the same bits on the wire.
//
// binary16: 1 sign bit, 5 exponent bits (bias 15), 10 mantissa bits. Largest finite value
// 65504, smallest normal 2^-14, smallest subnormal 2^-24. float -> half rounds to nearest,
// ties to even (the rounding IEEE 754 conversions use by default), overflows to infinity,
// keeps the sign of zero, produces subnormals, and maps NaN to a quiet NaN that keeps the top
// 9 payload bits. half -> float is exact (every half is a float).

#include <bit>
#include <cstdint>

namespace sw::net {

inline uint16_t floatToHalfBits(float value) {
  const uint32_t f = std::bit_cast<uint32_t>(value);
  const uint32_t sign = (f >> 16) & 0x8000u;
  const uint32_t magnitude = f & 0x7fffffffu;
  if (magnitude >= 0x7f800000u) {
    if (magnitude == 0x7f800000u) return static_cast<uint16_t>(sign | 0x7c00u);
    // NaN: quiet bit set, so a payload whose top bits are all zero stays a NaN.
    return static_cast<uint16_t>(sign | 0x7e00u | ((magnitude >> 13) & 0x3ffu));
  }
  // 65520 = 0x477ff000 is halfway between 65504 (odd mantissa) and 2^16, so it and everything
  // above round to infinity.
  if (magnitude >= 0x477ff000u) return static_cast<uint16_t>(sign | 0x7c00u);
  if (magnitude >= 0x38800000u) {
    // Normal half: re-bias the exponent (127 -> 15) and drop 13 mantissa bits, rounding to
    // nearest even. A mantissa carry rolls into the exponent, which is the right result.
    uint32_t half = (magnitude - 0x38000000u) >> 13;
    const uint32_t rest = magnitude & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (half & 1u))) ++half;
    return static_cast<uint16_t>(sign | half);
  }
  // Below 2^-25 (and 2^-25 itself, a tie with 0, whose mantissa is even) rounds to zero.
  const uint32_t exponent = magnitude >> 23;
  if (exponent < 102) return static_cast<uint16_t>(sign);
  // Subnormal half: value / 2^-24 = mantissa * 2^(exponent - 126); shift is 14..24. Rounding
  // up from the largest subnormal gives 0x400, the smallest normal, as it should.
  const uint32_t mantissa = (magnitude & 0x7fffffu) | 0x800000u;
  const uint32_t shift = 126 - exponent;
  uint32_t half = mantissa >> shift;
  const uint32_t rest = mantissa & ((1u << shift) - 1u);
  const uint32_t halfway = 1u << (shift - 1);
  if (rest > halfway || (rest == halfway && (half & 1u))) ++half;
  return static_cast<uint16_t>(sign | half);
}

inline float halfBitsToFloat(uint16_t half) {
  const uint32_t sign = static_cast<uint32_t>(half & 0x8000u) << 16;
  const uint32_t exponent = (half >> 10) & 0x1fu;
  uint32_t mantissa = half & 0x3ffu;
  if (exponent == 0x1fu) return std::bit_cast<float>(sign | 0x7f800000u | (mantissa << 13));
  if (exponent != 0)
    return std::bit_cast<float>(sign | ((exponent + 112u) << 23) | (mantissa << 13));
  if (mantissa == 0) return std::bit_cast<float>(sign);
  // Subnormal half: normalise. The value is mantissa * 2^-24; shift the leading one up to bit
  // 10, lowering the float exponent (that of 2^-14, 113) by one per step.
  uint32_t floatExponent = 113;
  while ((mantissa & 0x400u) == 0) {
    mantissa <<= 1;
    --floatExponent;
  }
  return std::bit_cast<float>(sign | (floatExponent << 23) | ((mantissa & 0x3ffu) << 13));
}

}  // namespace sw::net
