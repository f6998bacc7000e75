// The slab kernel's vector path (slab_kernel_simd.h) written once with Google Highway and
// compiled for each x86 target (AVX-512, AVX2, SSE4) by foreach_target.h, which re-includes
// this file once per target; HWY_DYNAMIC_DISPATCH picks the best one this CPU runs. Every
// operation mirrors one of the scalar slab kernel's (slab_kernel.cpp, slab_row.h,
// pre_integration.h, opacity_math.h) in the same order, so that each lane's result is the
// scalar one bit for bit; this file is compiled with -ffp-contract=off (CMakeLists.txt), or the
// compiler would fuse the separate products and sums into FMAs on AVX2 and AVX-512.

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "compositor/slab_kernel_simd.cpp"
#include "compositor/slab_kernel_simd.h"

#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

#include <cstring>

HWY_BEFORE_NAMESPACE();
namespace sw::compositor {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_SCALAR

// One lane is the scalar kernel itself: the vector path does not run on this target.
SlabWindow CompositeSlabWindow(const SlabLanes&, int, int, int) { return {0, 0, 0}; }
int SlabWindowLaneCount() { return 0; }

#else

using DF = hn::CappedTag<float, 16>;
using DI = hn::RebindToSigned<DF>;
using DH = hn::Half<DF>;            // half the lanes, as float
using DHI = hn::Half<DI>;           // and as int32
using DD = hn::Rebind<double, DH>;  // the same lanes as double
using DL = hn::Rebind<int64_t, DH>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VD = hn::Vec<DD>;
using MF = hn::Mask<DF>;
using MI = hn::Mask<DI>;
constexpr int kLanes = static_cast<int>(hn::MaxLanes(DF()));
static_assert(kLanes <= 32, "SlabWindow keeps one bit per lane in 32 bits");

int SlabWindowLaneCount() { return kLanes; }

HWY_INLINE uint32_t bitsOf(MI mask) {
  uint8_t bytes[8] = {};
  hn::StoreMaskBits(DI(), mask, bytes);
  uint32_t bits;
  std::memcpy(&bits, bytes, sizeof(bits));
  return bits;
}

// One half of the lanes' back-end position, as bilinearIndex computes it in double: i0 and
// the fraction fx (the ends are inside, so the clamp to the slice changes nothing).
HWY_INLINE void positionHalf(const SlabLanes& l, hn::Vec<DHI> pixel, hn::Vec<DHI>& i0,
                             hn::Vec<DH>& fx) {
  const DD dd;
  const VD i =
      hn::Mul(hn::Sub(hn::Add(hn::PromoteTo(dd, pixel), hn::Set(dd, 0.5)), hn::Set(dd, l.uOrigin)),
              hn::Set(dd, l.inverseScale));
  i0 = hn::Min(hn::DemoteTo(DHI(), i), hn::Set(DHI(), l.iLast));  // i >= 0: truncation floors
  fx = hn::DemoteTo(DH(), hn::Sub(i, hn::PromoteTo(dd, i0)));
}

// The back end's table index of every active lane (bilinearIndex, slab_kernel.cpp): -1 where
// a corner is NaN. Inactive lanes read cell 0, so that every gather stays in the row.
HWY_INLINE VF backIndex(const SlabLanes& l, int s, MI active) {
  const DF df;
  const DI di;
  const DHI dhi;
  const VI pixel = hn::Iota(di, s);
  hn::Vec<DHI> lowI0, highI0;
  hn::Vec<DH> lowFx, highFx;
  positionHalf(l, hn::LowerHalf(dhi, pixel), lowI0, lowFx);
  positionHalf(l, hn::UpperHalf(dhi, pixel), highI0, highFx);
  const VI i0 = hn::IfThenElseZero(active, hn::Combine(di, highI0, lowI0));
  const VF fx = hn::Combine(df, highFx, lowFx);
  // The 32 bits at sample i0 hold it (low half) and its right neighbour.
  const VI offsets = hn::ShiftLeft<1>(i0);
  const VI pair0 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(l.row0), offsets);
  const VI pair1 = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(l.row1), offsets);
  const hn::RebindToUnsigned<DI> du;
  const VI low = hn::Set(di, 0xFFFF);
  const VI c00 = hn::And(pair0, low), c01 = hn::And(pair1, low);
  const VI c10 = hn::BitCast(di, hn::ShiftRight<16>(hn::BitCast(du, pair0)));
  const VI c11 = hn::BitCast(di, hn::ShiftRight<16>(hn::BitCast(du, pair1)));
  const VI nan = hn::Set(di, l.nanIndex);
  const MI anyNan = hn::Or(hn::Or(hn::Eq(c00, nan), hn::Eq(c10, nan)),
                           hn::Or(hn::Eq(c01, nan), hn::Eq(c11, nan)));
  const VF a0 = hn::ConvertTo(df, c00), b0 = hn::ConvertTo(df, c10);
  const VF a1 = hn::ConvertTo(df, c01), b1 = hn::ConvertTo(df, c11);
  const VF top = hn::Add(a0, hn::Mul(fx, hn::Sub(b0, a0)));
  const VF bottom = hn::Add(a1, hn::Mul(fx, hn::Sub(b1, a1)));
  const VF value = hn::Add(top, hn::Mul(hn::Set(df, l.fy), hn::Sub(bottom, top)));
  return hn::IfThenElse(hn::RebindMask(df, anyNan), hn::Set(df, -1.0f), value);
}

// PreIntegration::slab for entries lo < hi in one half of the lanes, in double: the mean
// extinction and (channels from `first`, `count` of them) the extinction-weighted mean colour;
// zero where the depth is not positive.
HWY_INLINE void slabHalf(const SlabLanes& l, hn::Vec<DHI> lo, hn::Vec<DHI> hi, int first, int count,
                         hn::Vec<DH>& extinction, hn::Vec<DH>* colour) {
  const DD dd;
  const DL dl;
  const DH dh;
  const DHI dhi;
  const auto top = hn::Add(hi, hn::Set(dhi, 1));
  const VD depth = hn::Sub(hn::GatherIndex(dd, l.extinction, hn::PromoteTo(dl, top)),
                           hn::GatherIndex(dd, l.extinction, hn::PromoteTo(dl, lo)));
  const auto positive = hn::Gt(depth, hn::Zero(dd));
  const VD entries = hn::PromoteTo(dd, hn::Sub(top, lo));  // hi - lo + 1
  extinction = hn::DemoteTo(dh, hn::IfThenElseZero(positive, hn::Div(depth, entries)));
  const VD safeDepth = hn::IfThenElse(positive, depth, hn::Set(dd, 1.0));
  const auto three = hn::Set(dhi, 3);
  const auto topAt = hn::PromoteTo(dl, hn::Mul(top, three));
  const auto loAt = hn::PromoteTo(dl, hn::Mul(lo, three));
  for (int c = 0; c < count; ++c) {
    const double* sums = l.colour + first + c;
    const VD sum = hn::Sub(hn::GatherIndex(dd, sums, topAt), hn::GatherIndex(dd, sums, loAt));
    colour[c] = hn::DemoteTo(dh, hn::IfThenElseZero(positive, hn::Div(sum, safeDepth)));
  }
}

// PreIntegration::slab(a, b) per lane: a = b takes the entry itself (tau and its colour, as
// floats), a != b the prefix sums; kChannels colour channels from the entry's `first`.
template <int kChannels>
HWY_INLINE void slabTable(const SlabLanes& l, VI a, VI b, int first, VF& extinction, VF* colour) {
  const DF df;
  const DI di;
  const DHI dhi;
  const MI same = hn::Eq(a, b);
  extinction = hn::Zero(df);
  for (int c = 0; c < kChannels; ++c) colour[c] = hn::Zero(df);
  if (!hn::AllTrue(di, same)) {
    const VI lo = hn::Min(a, b), hi = hn::Max(a, b);
    hn::Vec<DH> lowE, highE, lowC[kChannels], highC[kChannels];
    slabHalf(l, hn::LowerHalf(dhi, lo), hn::LowerHalf(dhi, hi), first, kChannels, lowE, lowC);
    slabHalf(l, hn::UpperHalf(dhi, lo), hn::UpperHalf(dhi, hi), first, kChannels, highE, highC);
    extinction = hn::Combine(df, highE, lowE);
    for (int c = 0; c < kChannels; ++c) colour[c] = hn::Combine(df, highC[c], lowC[c]);
  }
  if (!hn::AllFalse(di, same)) {
    const MF sameF = hn::RebindMask(df, same);
    const VI at = hn::ShiftLeft<2>(a);
    extinction = hn::IfThenElse(sameF, hn::GatherIndex(df, l.tau, a), extinction);
    for (int c = 0; c < kChannels; ++c)
      colour[c] = hn::IfThenElse(sameF, hn::GatherIndex(df, l.entries + first + c, at), colour[c]);
  }
}

// opacityFromLogTransparency (opacity_math.h) per lane, both branches evaluated and selected.
HWY_INLINE VF opacityFromLogTransparency(VF y) {
  const DF df;
  const DI di;
  const VF one = hn::Set(df, 1.0f);
  VF series = hn::Mul(y, hn::Set(df, 1.0f / 720.0f));
  series = hn::Mul(y, hn::Add(hn::Set(df, 1.0f / 120.0f), series));
  series = hn::Mul(y, hn::Add(hn::Set(df, 1.0f / 24.0f), series));
  series = hn::Mul(y, hn::Add(hn::Set(df, 1.0f / 6.0f), series));
  series = hn::Mul(y, hn::Add(hn::Set(df, 0.5f), series));
  series = hn::Mul(hn::Neg(y), hn::Add(one, series));

  const VF t = hn::Mul(y, hn::Set(df, 1.44269504088896f));
  const VI whole = hn::ConvertTo(di, hn::Sub(t, hn::Set(df, 0.5f)));  // t < 0: truncation rounds
  const VF n = hn::ConvertTo(df, whole);
  const VF f = hn::Sub(t, n);
  VF p = hn::Mul(f, hn::Set(df, 0.0000152527338f));
  p = hn::Mul(f, hn::Add(hn::Set(df, 0.000154035304f), p));
  p = hn::Mul(f, hn::Add(hn::Set(df, 0.00133335581f), p));
  p = hn::Mul(f, hn::Add(hn::Set(df, 0.00961812911f), p));
  p = hn::Mul(f, hn::Add(hn::Set(df, 0.0555041087f), p));
  p = hn::Mul(f, hn::Add(hn::Set(df, 0.240226507f), p));
  p = hn::Mul(f, hn::Add(hn::Set(df, 0.693147181f), p));
  p = hn::Add(one, p);
  const VF scale = hn::BitCast(df, hn::ShiftLeft<23>(hn::Add(whole, hn::Set(di, 127))));
  const VF exponential = hn::Sub(one, hn::Mul(p, scale));

  return hn::IfThenElse(hn::Gt(y, hn::Set(df, -0.0625f)), series,
                        hn::IfThenElse(hn::Lt(y, hn::Set(df, -87.0f)), one, exponential));
}

// addSlabPart on the lanes `adding`: weight (1 - alpha) opacity, the colour channels and
// alpha; returns the lanes that reached the threshold. Other lanes are stored unchanged.
template <bool kLuminance>
HWY_INLINE MF composite(const SlabLanes& l, int s, VF opacity, const VF* colour, MF adding) {
  const DF df;
  const VF one = hn::Set(df, 1.0f);
  VF alpha, weight;
  if constexpr (kLuminance) {
    float* px = l.out + 2 * static_cast<int64_t>(s);
    VF lum;
    hn::LoadInterleaved2(df, px, lum, alpha);
    weight = hn::Mul(hn::Sub(one, alpha), opacity);
    lum = hn::IfThenElse(adding, hn::Add(lum, hn::Mul(weight, colour[0])), lum);
    alpha = hn::IfThenElse(adding, hn::Add(alpha, weight), alpha);
    hn::StoreInterleaved2(lum, alpha, df, px);
  } else {
    float* px = l.out + 4 * static_cast<int64_t>(s);
    VF c[3];
    hn::LoadInterleaved4(df, px, c[0], c[1], c[2], alpha);
    weight = hn::Mul(hn::Sub(one, alpha), opacity);
    for (int k = 0; k < 3; ++k)
      c[k] = hn::IfThenElse(adding, hn::Add(c[k], hn::Mul(weight, colour[k])), c[k]);
    alpha = hn::IfThenElse(adding, hn::Add(alpha, weight), alpha);
    hn::StoreInterleaved4(c[0], c[1], c[2], alpha, df, px);
  }
  return hn::And(adding, hn::Ge(alpha, hn::Set(df, l.threshold)));
}

// The lanes a window takes: open, in [first, last], one sub-slab, the front end cached.
HWY_INLINE MI takenLanes(const SlabLanes& l, int s, int first, int last, SlabWindow& out) {
  const DF df;
  const DI di;
  const VI pixel = hn::Iota(di, s);
  const MI candidates =
      hn::And(hn::Eq(hn::LoadU(di, l.links + s), pixel),
              hn::And(hn::Gt(pixel, hn::Set(di, first - 1)), hn::Lt(pixel, hn::Set(di, last + 1))));
  MI taken =
      hn::And(candidates, hn::Eq(hn::LoadU(di, l.cacheSlice + s), hn::Set(di, l.sliceFront)));
  if (!l.oneSubSlab)
    taken = hn::And(
        taken, hn::RebindMask(di, hn::Lt(hn::LoadU(df, l.rayExponent + s), hn::Set(df, 2.0f))));
  out.fallback = bitsOf(hn::AndNot(taken, candidates));
  out.active = bitsOf(taken);
  return taken;
}

// compositeStretch (slab_kernel.cpp) for the taken lanes of the window from s: the front end
// from the cache, the back end sampled and cached, the slab between them composited.
template <bool kLuminance>
HWY_INLINE SlabWindow compositeWindow(const SlabLanes& l, int s, int first, int last) {
  const DF df;
  const DI di;
  SlabWindow out{0, 0, 0};
  const MI takenI = takenLanes(l, s, first, last, out);
  if (out.active == 0) return out;
  const MF taken = hn::RebindMask(df, takenI);
  const VF front = hn::LoadU(df, l.cacheIndex + s);
  const VF back = backIndex(l, s, takenI);
  hn::StoreU(hn::IfThenElse(taken, back, front), df, l.cacheIndex + s);
  hn::StoreU(hn::IfThenElse(takenI, hn::Set(di, l.sliceBack), hn::LoadU(di, l.cacheSlice + s)), di,
             l.cacheSlice + s);

  // An end on NaN takes the other's value; both on NaN add nothing.
  const VF zero = hn::Zero(df), half = hn::Set(df, 0.5f);
  const VF a = hn::IfThenElse(hn::Ge(front, zero), front, back);
  const VF b = hn::IfThenElse(hn::Ge(back, zero), back, front);
  const MI valid = hn::RebindMask(di, hn::And(taken, hn::Ge(a, zero)));
  const VI ai = hn::IfThenElseZero(valid, hn::ConvertTo(di, hn::Add(a, half)));
  const VI bi = hn::IfThenElseZero(valid, hn::ConvertTo(di, hn::Add(b, half)));
  constexpr int kChannels = kLuminance ? 1 : 3;
  VF extinction, colour[kChannels];
  slabTable<kChannels>(l, ai, bi, kLuminance ? l.hue : 0, extinction, colour);

  // One sub-slab inside every bound: its length is the ray's exponent e itself.
  const MF adding = hn::And(hn::RebindMask(df, valid), hn::Gt(extinction, zero));
  const VF e = hn::LoadU(df, l.rayExponent + s);
  const VF y = hn::IfThenElseZero(adding, hn::Mul(hn::Neg(e), extinction));
  const MF finished = composite<kLuminance>(l, s, opacityFromLogTransparency(y), colour, adding);
  out.finished = bitsOf(hn::RebindMask(di, finished));
  for (uint32_t bits = out.finished; bits != 0; bits &= bits - 1) {
    const int x = s + __builtin_ctz(bits);
    l.links[x] = x + 1;
  }
  return out;
}

SlabWindow CompositeSlabWindow(const SlabLanes& l, int s, int first, int last) {
  return l.luminance ? compositeWindow<true>(l, s, first, last)
                     : compositeWindow<false>(l, s, first, last);
}

#endif

}  // namespace HWY_NAMESPACE
}  // namespace sw::compositor
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace sw::compositor {

HWY_EXPORT(CompositeSlabWindow);
HWY_EXPORT(SlabWindowLaneCount);

int slabWindowLanes() { return HWY_DYNAMIC_DISPATCH(SlabWindowLaneCount)(); }

SlabWindowKernel slabWindowKernel() {
  // The lane query also settles Highway's chosen target (span_kernel.cpp does the same).
  if (slabWindowLanes() == 0) return nullptr;
  return &HWY_DYNAMIC_DISPATCH(CompositeSlabWindow);
}

}  // namespace sw::compositor
#endif
