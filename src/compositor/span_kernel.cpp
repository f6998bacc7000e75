// The span kernel written once with Google Highway and compiled for each x86 target
// (AVX-512, AVX2, SSE4) by foreach_target.h, which re-includes this file once per target;
// HWY_DYNAMIC_DISPATCH picks the best one this CPU runs (span_kernel.h).

// SSSE3 would add a fourth copy for CPUs older than 2008 (they take the scalar loop).
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "compositor/span_kernel.cpp"
#include "compositor/span_kernel.h"

#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace sw::compositor {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_SCALAR

// One lane is the scalar loop itself: the kernel does not run on this target.
int CompositeSpans(const SpanRow&, int x, int, int, int64_t&) { return x; }
int KernelLanes() { return 0; }

#else

static_assert(kRowReadPadding >= 2 * kSpanMaxLanes, "the corner loads read past a row");

using DF = hn::CappedTag<float, kSpanMaxLanes>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<DF>;
using MI = hn::Mask<DI>;
constexpr int kLanes = static_cast<int>(hn::MaxLanes(DF()));

int KernelLanes() { return kLanes; }

// Float to int32 by truncation, for values known to lie in [0, 2^31): sample positions and
// table indices. Highway's ConvertTo also fixes up values beyond int32, three more
// instructions per conversion that were 3 % of the kernel's (callgrind); x86's own
// conversion is exact in this range.
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128
template <size_t N>
HWY_INLINE hn::Vec128<int32_t, N> truncateSmall(hn::Vec128<float, N> v) {
  return hn::Vec128<int32_t, N>{_mm_cvttps_epi32(v.raw)};
}
#if HWY_TARGET <= HWY_AVX2
HWY_INLINE hn::Vec256<int32_t> truncateSmall(hn::Vec256<float> v) {
  return hn::Vec256<int32_t>{_mm256_cvttps_epi32(v.raw)};
}
#endif
#if HWY_TARGET <= HWY_AVX3
HWY_INLINE hn::Vec512<int32_t> truncateSmall(hn::Vec512<float> v) {
  return hn::Vec512<int32_t>{_mm512_cvttps_epi32(v.raw)};
}
#endif
#else
HWY_INLINE VI truncateSmall(VF v) { return hn::ConvertTo(DI(), v); }
#endif

// The samples at i0 and next (both below 2 kLanes) of the 2 kLanes from `samples`: left and
// right. Each lane picks from the lower or the upper kLanes samples by a register permute.
HWY_INLINE void pickCorners(const uint16_t* samples, VI i0, VI next, VF& left, VF& right) {
  const DF df;
  const DI di;
  const hn::Rebind<uint16_t, DI> du16;
  const VI lower = hn::PromoteTo(di, hn::LoadU(du16, samples));
  const VI upper = hn::PromoteTo(di, hn::LoadU(du16, samples + kLanes));
  const VI laneMask = hn::Set(di, kLanes - 1);
  const VI top = hn::Set(di, kLanes - 1);
  const auto at0 = hn::IndicesFromVec(di, hn::And(i0, laneMask));
  const auto at1 = hn::IndicesFromVec(di, hn::And(next, laneMask));
  left = hn::ConvertTo(df, hn::IfThenElse(hn::Gt(i0, top), hn::TableLookupLanes(upper, at0),
                                          hn::TableLookupLanes(lower, at0)));
  right = hn::ConvertTo(df, hn::IfThenElse(hn::Gt(next, top), hn::TableLookupLanes(upper, at1),
                                           hn::TableLookupLanes(lower, at1)));
}

// Two floats per entry of `table` (a bin's (T0, L0), a shade's (intensity, opacity)) at each
// lane's index `at`: one 64-bit gather per half of the lanes, then split into `first` and
// `second` in lane order.
HWY_INLINE void gatherPairs(const int64_t* table, VI at, VF& first, VF& second) {
  const DF df;
  const hn::Half<DI> dh;
  const hn::Repartition<int64_t, DF> d64;
  const auto lower =
      hn::BitCast(df, hn::GatherIndex(d64, table, hn::PromoteTo(d64, hn::LowerHalf(dh, at))));
  const auto upper =
      hn::BitCast(df, hn::GatherIndex(d64, table, hn::PromoteTo(d64, hn::UpperHalf(dh, at))));
  first = hn::ConcatEven(df, upper, lower);
  second = hn::ConcatOdd(df, upper, lower);
}

// The lanes to composite: open (links[x + k] == x + k) and inside the run (x + k <= last).
// Returns how many (0: none), and -1 when an active ray has no bin table (it takes the
// exponential: these pixels are the scalar loop's). Inactive lanes read bin 0, so that every
// gather stays inside the tables.
HWY_INLINE int activeLanes(const SpanRow& row, int x, int last, MI& active, VI& bins) {
  const DI di;
  const VI pixel = hn::Iota(di, x);
  active =
      hn::And(hn::Eq(hn::LoadU(di, row.links + x), pixel), hn::Lt(pixel, hn::Set(di, last + 1)));
  if (hn::AllFalse(di, active)) return 0;
  const VI rayBins = hn::LoadU(di, row.rayBin + x);
  if (!hn::AllFalse(di, hn::And(active, hn::Lt(rayBins, hn::Zero(di))))) return -1;
  bins = hn::IfThenElseZero(active, rayBins);
  return static_cast<int>(hn::CountTrue(di, active));
}

// The 16-bit table index of every lane's sample. Positions: the first pixel's i in double,
// split into a whole voxel ib and a fraction; the lanes step from the fraction in float, so no
// large number meets float rounding. Corners: kLanes neighbouring pixels span at most
// (kLanes - 1) / q voxels, so their samples usually lie among the 2 kLanes from ib on: two
// loads per voxel row and register permutes. Otherwise (strong minification) one 32-bit
// gather per row reads each sample with its right neighbour.
HWY_INLINE VI sampleIndices(const SpanRow& row, int x) {
  const DF df;
  const DI di;
  const double first = std::clamp((x + 0.5 - row.uOrigin) * row.inverseScale, row.iBegin, row.iEnd);
  const double whole = std::floor(first);
  const int64_t ib = static_cast<int64_t>(whole);
  VF local = hn::MulAdd(hn::Iota(df, 0.0f), hn::Set(df, static_cast<float>(row.inverseScale)),
                        hn::Set(df, static_cast<float>(first - whole)));
  local = hn::Max(local, hn::Set(df, static_cast<float>(row.iBegin - whole)));
  local = hn::Min(local, hn::Set(df, static_cast<float>(row.iEnd - whole)));
  VI i0 = truncateSmall(local);  // local >= 0: truncation floors
  i0 = hn::Min(i0, hn::Set(di, static_cast<int32_t>(row.iLast - ib)));
  const VF fx = hn::Sub(local, hn::ConvertTo(df, i0));

  VF a0, b0, a1, b1;
  const double lastLocal =
      std::min(first - whole + (kLanes - 1) * row.inverseScale, row.iEnd - whole);
  if (lastLocal < 2.0 * kLanes - 2.0) {
    const VI next = hn::Add(i0, hn::Set(di, 1));
    pickCorners(row.row0 + ib, i0, next, a0, b0);
    pickCorners(row.row1 + ib, i0, next, a1, b1);
  } else {
    // Byte offsets: the 32 bits at sample i0 hold it (low half) and its right neighbour.
    const VI offsets = hn::ShiftLeft<1>(i0);
    const VI pair0 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(row.row0 + ib), offsets);
    const VI pair1 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(row.row1 + ib), offsets);
    const hn::RebindToUnsigned<DI> du;
    const VI low = hn::Set(di, 0xFFFF);
    a0 = hn::ConvertTo(df, hn::And(pair0, low));
    b0 = hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<16>(hn::BitCast(du, pair0))));
    a1 = hn::ConvertTo(df, hn::And(pair1, low));
    b1 = hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<16>(hn::BitCast(du, pair1))));
  }
  const VF top = hn::MulAdd(fx, hn::Sub(b0, a0), a0);
  const VF bottom = hn::MulAdd(fx, hn::Sub(b1, a1), a1);
  const VF value = hn::MulAdd(hn::Set(df, row.fy), hn::Sub(bottom, top), top);
  return truncateSmall(hn::Add(value, hn::Set(df, 0.5f)));
}

// Opacity correction: 1 - T0 P(d L0) per lane (opacity_tables.h).
HWY_INLINE VF binnedAlpha(const SpanRow& row, VI index, VI bins, VF delta) {
  const DF df;
  VF t0, l0;
  gatherPairs(reinterpret_cast<const int64_t*>(row.bins), hn::Add(bins, index), t0, l0);
  const VF one = hn::Set(df, 1.0f);
  const VF xs = hn::Mul(delta, l0);
  VF p = hn::MulAdd(xs, hn::Set(df, 1.0f / 6.0f), hn::Set(df, 0.5f));
  p = hn::MulAdd(xs, p, one);
  p = hn::MulAdd(xs, p, one);
  return hn::Sub(one, hn::Mul(t0, p));
}

// kLanes RGBA pixels at px composited with weight (1 - a) alpha on the active lanes; returns
// the new alphas. Inactive lanes get weight 0, which leaves their pixel's four floats exactly
// as they are.
HWY_INLINE VF compositeRgba(float* px, VF red, VF green, VF blue, VF alpha, MF active) {
  const DF df;
  VF r, g, b, a;
  hn::LoadInterleaved4(df, px, r, g, b, a);
  const VF weight = hn::IfThenElseZero(active, hn::Mul(hn::Sub(hn::Set(df, 1.0f), a), alpha));
  r = hn::MulAdd(weight, red, r);
  g = hn::MulAdd(weight, green, g);
  b = hn::MulAdd(weight, blue, b);
  a = hn::Add(a, weight);
  hn::StoreInterleaved4(r, g, b, a, df, px);
  return a;
}

// kLanes (l, a) pairs at px, the same way.
HWY_INLINE VF compositeLuminance(float* px, VF luminance, VF alpha, MF active) {
  const DF df;
  VF l, a;
  hn::LoadInterleaved2(df, px, l, a);
  const VF weight = hn::IfThenElseZero(active, hn::Mul(hn::Sub(hn::Set(df, 1.0f), a), alpha));
  l = hn::MulAdd(weight, luminance, l);
  a = hn::Add(a, weight);
  hn::StoreInterleaved2(l, a, df, px);
  return a;
}

// Early termination: active pixels whose alpha `a` reached the threshold link to their right
// neighbour.
HWY_INLINE void linkFinished(const SpanRow& row, int x, MF active, VF a) {
  const DF df;
  const MF finished = hn::And(active, hn::Ge(a, hn::Set(df, row.threshold)));
  if (hn::AllFalse(df, finished)) return;
  uint8_t bytes[8] = {};
  hn::StoreMaskBits(df, finished, bytes);
  uint64_t bits;
  std::memcpy(&bits, bytes, sizeof(bits));
  while (bits != 0) {
    const int k = __builtin_ctzll(bits);
    bits &= bits - 1;
    row.links[x + k] = x + k + 1;
  }
}

// kLanes pixels from x: lanes, sample indices, classification, opacity, compositing and
// early termination. Returns the pixels composited, or -1 to leave x to the scalar loop.
template <bool kLuminance, bool kShaded>
HWY_INLINE int compositeChunk(const SpanRow& row, int x, int last) {
  const DF df;
  MI activeI;
  VI bins;
  const int count = activeLanes(row, x, last, activeI, bins);
  if (count <= 0) return count;
  const MF active = hn::RebindMask(df, activeI);
  const VI index = sampleIndices(row, x);

  const float* colours = reinterpret_cast<const float*>(row.colours);
  const VI colourAt = hn::ShiftLeft<2>(index);
  VF red, alpha;
  if constexpr (kShaded) {
    gatherPairs(reinterpret_cast<const int64_t*>(row.shades), index, red, alpha);
  } else {
    red = hn::GatherIndex(df, colours + (kLuminance ? row.hue : 0), colourAt);
    alpha = binnedAlpha(row, index, bins, hn::LoadU(df, row.rayDelta + x));
  }
  VF a;
  if constexpr (kLuminance) {
    a = compositeLuminance(row.pixels + 2 * static_cast<int64_t>(x), red, alpha, active);
  } else {
    // A shade table exists only for a grey RGBA picture: green and blue equal red.
    const bool grey = kShaded || row.grey;
    const VF green = grey ? red : hn::GatherIndex(df, colours + 1, colourAt);
    const VF blue = grey ? red : hn::GatherIndex(df, colours + 2, colourAt);
    a = compositeRgba(row.pixels + 4 * static_cast<int64_t>(x), red, green, blue, alpha, active);
  }
  linkFinished(row, x, active, a);
  return count;
}

int CompositeSpans(const SpanRow& row, int x, int last, int width, int64_t& taken) {
  const bool shaded = row.shades != nullptr;
  while (x <= last && x + kLanes <= width) {
    const int count = row.luminance ? (shaded ? compositeChunk<true, true>(row, x, last)
                                              : compositeChunk<true, false>(row, x, last))
                                    : (shaded ? compositeChunk<false, true>(row, x, last)
                                              : compositeChunk<false, false>(row, x, last));
    if (count < 0) return x;
    taken += count;
    x = firstOpenAtOrAfter(row.links, x + kLanes);
  }
  return x;
}

#endif

}  // namespace HWY_NAMESPACE
}  // namespace sw::compositor
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sw::compositor {

HWY_EXPORT(CompositeSpans);
HWY_EXPORT(KernelLanes);

int spanKernelLanes() { return HWY_DYNAMIC_DISPATCH(KernelLanes)(); }

bool spanKernelAvailable() { return spanKernelLanes() > 0; }

std::vector<SpanTarget> spanKernelTargets() {
  std::vector<SpanTarget> out;
  for (const int64_t bits : hwy::SupportedAndGeneratedTargets())
    if (bits != HWY_SCALAR) out.push_back({bits, hwy::TargetName(bits)});
  return out;
}

void forceSpanKernelTargetForTest(int64_t bits) { hwy::SetSupportedTargetsForTest(bits); }

SpanKernel spanKernel() {
  // The lane query also settles Highway's chosen target, so the table entry below is the
  // target's own function rather than the stub that chooses on first call.
  if (!spanKernelAvailable()) return nullptr;
  return &HWY_DYNAMIC_DISPATCH(CompositeSpans);
}

}  // namespace sw::compositor
#endif
