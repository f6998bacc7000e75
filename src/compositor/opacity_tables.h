#pragma once
// Opacity correction from tables instead of an exponential per sample (docs/performance.md).
//
// A sample of table entry i on a ray whose slice-to-slice length is e (in units of d0, see
// docs/performance.md) has transparency T = (1 - a_i)^e = exp(e L_i), L_i = ln(1 - a_i). The
// ray lengths of a view are binned on a fixed geometric grid: bin b holds e within 1/64 of
// its centre c_b (32 bins per octave, read off the float's exponent and top mantissa bits,
// so no logarithm is taken), and each bin has a table of T0_i = exp(c_b L_i) and
// L0_i = c_b L_i. A ray with e = c_b (1 + d), |d| <= 1/64, then gets
//   T = T0 exp(d L0) ~= T0 P(d L0),  P(x) = 1 + x + x^2/2 + x^3/6,
// whose absolute error T0 |exp(x) - P(x)| <= e^L0 (d L0)^4 / 24 e^|d L0| is at most
// 1.3e-8 for every L0 <= 0 (the maximum, at L0 ~ -4, is 0.2 d^4 e^(d)); with the float
// rounding of T0, d and P the whole error stays below 2e-7 (1.1e-7 measured by
// opacity_tables_test), under the 3e-7 of the exponential it replaces (opacity_math.h). In
// parallel projection every ray has the same e, so the same bin and d: the shade table
// below folds them into one entry per table index.
//
// The grid is fixed, so a bin's table stays valid across frames (until the transfer function
// changes) and a rotating camera builds each bin once. Bins are built only for the lengths a
// view needs (prepare), within a memory budget; a ray whose bin is missing is corrected with
// the exponential instead (the same picture within both bounds).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "compositor/classified_volume.h"

namespace sw::compositor {

struct OpacityEntry {
  float transparency;  // T0 = exp(L0)
  // L0 = c_b ln(1 - a), clamped at -80 so that d L0 stays finite and T0 a normal float
  // (exp(-80) = 1.8e-35: denormals cost a hundred cycles a multiply)
  float logTransparency;
};

class OpacityTables {
 public:
  // 32 bins per octave: the float's exponent and its top 5 mantissa bits, rounded.
  static constexpr int kMantissaShift = 18;
  static int binOf(float e) {
    return static_cast<int>((std::bit_cast<uint32_t>(e) + (1u << (kMantissaShift - 1))) >>
                            kMantissaShift);
  }
  static float centreOf(int bin) {
    return std::bit_cast<float>(static_cast<uint32_t>(bin) << kMantissaShift);
  }
  // Tables beyond this many bytes are not built (their rays use the exponential).
  static constexpr size_t kMemoryBudget = size_t{48} << 20;

  // Builds the bins covering ray lengths [eMin, eMax] that do not exist yet.
  void build(const TfTable& table, float eMin, float eMax);
  // Offset of bin b's table (table.size + 1 entries) in entries(), or -1 when it was not
  // built. One flat array, so that a SIMD kernel gathers from every ray's bin at once.
  int32_t offsetOf(int b) const {
    const auto it = mOffsets.find(b);
    return it == mOffsets.end() ? -1 : it->second;
  }
  const OpacityEntry* entries() const { return mEntries.data(); }
  void clear() {
    mOffsets.clear();
    mEntries.clear();
  }
  size_t memoryBytes() const { return mEntries.size() * sizeof(OpacityEntry); }

 private:
  std::map<int, int32_t> mOffsets;
  std::vector<OpacityEntry> mEntries;
};

// T0 P(d L0) of the header comment: the transparency of a sample whose ray length is
// c_b (1 + delta), from its bin entry.
inline float transparencyFromBin(const OpacityEntry& entry, float delta) {
  const float x = delta * entry.logTransparency;
  return entry.transparency * (1.0f + x * (1.0f + x * (0.5f + x * (1.0f / 6.0f))));
}

// A range whose rays all share one bin and one offset d (parallel projection, or opacity
// correction off) and whose picture has one hue needs only two numbers per table entry: the
// intensity (the entry's colour in the hue channel) and the opacity 1 - T0 P(d L0). One
// 64-bit load per sample instead of a colour load, a bin load and the cubic
// (docs/performance.md, "the shade table"); the values are those the bins give, so the
// picture is the same.
struct ShadeEntry {
  float intensity;
  float opacity;
};

// The shade table of `table` (table.size + 1 entries) for rays of bin entries `bin` and
// offset `delta`, intensities from channel `hue` (0, 1, 2).
void buildShadeTable(const TfTable& table, int hue, const OpacityEntry* bin, float delta,
                     std::vector<ShadeEntry>& out);

}  // namespace sw::compositor
