#include "compositor/span_kernel.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace sw::compositor {

#if defined(__x86_64__)

bool spanKernelAvailable() {
  static const bool available = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return available;
}

// The samples at i0 and next (both below 16) of the 16 from `samples`: left and right.
__attribute__((target("avx2,fma"))) inline void pickCorners(const uint16_t* samples, __m256i i0,
                                                            __m256i next, __m256i upper0,
                                                            __m256i upper1, __m256& left,
                                                            __m256& right) {
  const __m256i words = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(samples));
  const __m256i low8 = _mm256_cvtepu16_epi32(_mm256_castsi256_si128(words));
  const __m256i high8 = _mm256_cvtepu16_epi32(_mm256_extracti128_si256(words, 1));
  left = _mm256_cvtepi32_ps(_mm256_blendv_epi8(_mm256_permutevar8x32_epi32(low8, i0),
                                               _mm256_permutevar8x32_epi32(high8, i0), upper0));
  right = _mm256_cvtepi32_ps(_mm256_blendv_epi8(_mm256_permutevar8x32_epi32(low8, next),
                                                _mm256_permutevar8x32_epi32(high8, next), upper1));
}

// Eight RGBA pixels at px to four 8-lane channels (lane order LaneOrder<false>), composited
// with weight (1 - a) alpha on the active lanes, and back; the new alphas are left in `a`.
__attribute__((target("avx2,fma"), always_inline)) inline void compositeRgba(
    float* px, __m256 red, __m256 green, __m256 blue, __m256 alpha, __m256i active, __m256& a) {
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 p01 = _mm256_loadu_ps(px), p23 = _mm256_loadu_ps(px + 8);
  const __m256 p45 = _mm256_loadu_ps(px + 16), p67 = _mm256_loadu_ps(px + 24);
  const __m256 u0 = _mm256_unpacklo_ps(p01, p23), u1 = _mm256_unpackhi_ps(p01, p23);
  const __m256 u2 = _mm256_unpacklo_ps(p45, p67), u3 = _mm256_unpackhi_ps(p45, p67);
  __m256 r = _mm256_shuffle_ps(u0, u2, 0x44), g = _mm256_shuffle_ps(u0, u2, 0xEE);
  __m256 b = _mm256_shuffle_ps(u1, u3, 0x44);
  a = _mm256_shuffle_ps(u1, u3, 0xEE);
  // Inactive lanes get weight 0, which leaves their pixel's four floats exactly as they are.
  const __m256 weight =
      _mm256_and_ps(_mm256_mul_ps(_mm256_sub_ps(one, a), alpha), _mm256_castsi256_ps(active));
  r = _mm256_fmadd_ps(weight, red, r);
  g = _mm256_fmadd_ps(weight, green, g);
  b = _mm256_fmadd_ps(weight, blue, b);
  a = _mm256_add_ps(a, weight);
  const __m256 v0 = _mm256_unpacklo_ps(r, g), v1 = _mm256_unpackhi_ps(r, g);
  const __m256 v2 = _mm256_unpacklo_ps(b, a), v3 = _mm256_unpackhi_ps(b, a);
  _mm256_storeu_ps(px, _mm256_shuffle_ps(v0, v2, 0x44));
  _mm256_storeu_ps(px + 8, _mm256_shuffle_ps(v0, v2, 0xEE));
  _mm256_storeu_ps(px + 16, _mm256_shuffle_ps(v1, v3, 0x44));
  _mm256_storeu_ps(px + 24, _mm256_shuffle_ps(v1, v3, 0xEE));
}

// Lane k of every vector holds pixel x + kLane[k]: the order in which de-interleaving eight
// pixels leaves them (the 4x8 transpose of RGBA pixels, the even/odd split of luminance-alpha
// pairs), so the pixels need no further shuffling. Every lane does the same arithmetic, so
// the order changes nothing in the result.
template <bool kLuminance>
struct LaneOrder;
template <>
struct LaneOrder<false> {
  static constexpr int kLane[8] = {0, 2, 4, 6, 1, 3, 5, 7};
};
template <>
struct LaneOrder<true> {
  static constexpr int kLane[8] = {0, 1, 4, 5, 2, 3, 6, 7};
};

// Eight (l, a) pairs at px to two 8-lane channels (lane order LaneOrder<true>), composited
// with weight (1 - a) alpha on the active lanes, and back; the new alphas are left in `a`.
// Inactive lanes get weight 0 and keep their two floats exactly.
__attribute__((target("avx2,fma"), always_inline)) inline void compositeLuminance(
    float* px, __m256 luminance, __m256 alpha, __m256i active, __m256& a) {
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256 p03 = _mm256_loadu_ps(px), p47 = _mm256_loadu_ps(px + 8);
  __m256 l = _mm256_shuffle_ps(p03, p47, 0x88);
  a = _mm256_shuffle_ps(p03, p47, 0xDD);
  const __m256 weight =
      _mm256_and_ps(_mm256_mul_ps(_mm256_sub_ps(one, a), alpha), _mm256_castsi256_ps(active));
  l = _mm256_fmadd_ps(weight, luminance, l);
  a = _mm256_add_ps(a, weight);
  _mm256_storeu_ps(px, _mm256_unpacklo_ps(l, a));
  _mm256_storeu_ps(px + 8, _mm256_unpackhi_ps(l, a));
}

// The lanes to composite: open (links[x + k] == x + k) and inside the run (x + k <= last).
// Returns their bits (0: none), and -1 when an active ray has no bin table (it takes the
// exponential: these pixels are the scalar loop's). Inactive lanes read bin 0, so that every
// gather stays inside the tables.
__attribute__((target("avx2,fma"), always_inline)) inline int activeLanes(
    const SpanRow& row, int x, int last, __m256i laneOrder, __m256i& active, __m256i& binsInOrder) {
  const __m256i pixel = _mm256_add_epi32(_mm256_set1_epi32(x), laneOrder);
  const __m256i links = _mm256_permutevar8x32_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row.links + x)), laneOrder);
  active = _mm256_and_si256(_mm256_cmpeq_epi32(links, pixel),
                            _mm256_cmpgt_epi32(_mm256_set1_epi32(last + 1), pixel));
  const int activeBits = _mm256_movemask_ps(_mm256_castsi256_ps(active));
  if (activeBits == 0) return 0;
  const __m256i rayBins = _mm256_permutevar8x32_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row.rayBin + x)), laneOrder);
  const __m256i missing =
      _mm256_and_si256(active, _mm256_cmpgt_epi32(_mm256_setzero_si256(), rayBins));
  if (_mm256_movemask_ps(_mm256_castsi256_ps(missing)) != 0) return -1;
  binsInOrder = _mm256_and_si256(rayBins, active);
  return activeBits;
}

// The 16-bit table index of every lane's sample. Positions: the first pixel's i in double,
// split into a whole voxel ib and a fraction; the lanes step from the fraction in float, so no
// large number meets float rounding. Corners: eight neighbouring pixels span at most 7 / q
// voxels, so their samples usually lie among the 16 from ib on: one load per voxel row and
// register permutes. Otherwise (strong minification) one 32-bit gather per row reads each
// sample with its right neighbour.
__attribute__((target("avx2,fma"), always_inline)) inline __m256i sampleIndices(const SpanRow& row,
                                                                                int x,
                                                                                __m256i laneOrder) {
  const double first = std::clamp((x + 0.5 - row.uOrigin) * row.inverseScale, row.iBegin, row.iEnd);
  const double whole = std::floor(first);
  const int64_t ib = static_cast<int64_t>(whole);
  const __m256 lane = _mm256_cvtepi32_ps(laneOrder);
  __m256 local = _mm256_fmadd_ps(lane, _mm256_set1_ps(static_cast<float>(row.inverseScale)),
                                 _mm256_set1_ps(static_cast<float>(first - whole)));
  local = _mm256_max_ps(local, _mm256_set1_ps(static_cast<float>(row.iBegin - whole)));
  local = _mm256_min_ps(local, _mm256_set1_ps(static_cast<float>(row.iEnd - whole)));
  __m256i i0 = _mm256_cvttps_epi32(local);  // local >= 0: truncation floors
  i0 = _mm256_min_epi32(i0, _mm256_set1_epi32(static_cast<int32_t>(row.iLast - ib)));
  const __m256 fx = _mm256_sub_ps(local, _mm256_cvtepi32_ps(i0));

  __m256 a0, b0, a1, b1;
  const double lastLocal = std::min(first - whole + 7.0 * row.inverseScale, row.iEnd - whole);
  if (lastLocal < 14.0) {
    const __m256i next = _mm256_add_epi32(i0, _mm256_set1_epi32(1));
    const __m256i upper0 = _mm256_cmpgt_epi32(i0, _mm256_set1_epi32(7));
    const __m256i upper1 = _mm256_cmpgt_epi32(next, _mm256_set1_epi32(7));
    pickCorners(row.row0 + ib, i0, next, upper0, upper1, a0, b0);
    pickCorners(row.row1 + ib, i0, next, upper0, upper1, a1, b1);
  } else {
    const int* base0 = reinterpret_cast<const int*>(row.row0 + ib);
    const int* base1 = reinterpret_cast<const int*>(row.row1 + ib);
    const __m256i pair0 = _mm256_i32gather_epi32(base0, i0, 2);
    const __m256i pair1 = _mm256_i32gather_epi32(base1, i0, 2);
    const __m256i low = _mm256_set1_epi32(0xFFFF);
    a0 = _mm256_cvtepi32_ps(_mm256_and_si256(pair0, low));
    b0 = _mm256_cvtepi32_ps(_mm256_srli_epi32(pair0, 16));
    a1 = _mm256_cvtepi32_ps(_mm256_and_si256(pair1, low));
    b1 = _mm256_cvtepi32_ps(_mm256_srli_epi32(pair1, 16));
  }
  const __m256 top = _mm256_fmadd_ps(fx, _mm256_sub_ps(b0, a0), a0);
  const __m256 bottom = _mm256_fmadd_ps(fx, _mm256_sub_ps(b1, a1), a1);
  const __m256 value = _mm256_fmadd_ps(_mm256_set1_ps(row.fy), _mm256_sub_ps(bottom, top), top);
  return _mm256_cvttps_epi32(_mm256_add_ps(value, _mm256_set1_ps(0.5f)));
}

// Opacity correction: 1 - T0 P(d L0) per lane (opacity_tables.h), each bin entry (T0, L0) one
// 64-bit gather; the two gathers take lanes (0, 1, 4, 5) and (2, 3, 6, 7) so that
// de-interleaving leaves T0 and L0 in lane order.
__attribute__((target("avx2,fma"), always_inline)) inline __m256 binnedAlpha(const SpanRow& row,
                                                                             __m256i index,
                                                                             __m256i binsInOrder,
                                                                             __m256 delta) {
  const long long* bins = reinterpret_cast<const long long*>(row.bins);
  const __m256i binAt = _mm256_permutevar8x32_epi32(_mm256_add_epi32(binsInOrder, index),
                                                    _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7));
  const __m256 pairsA =
      _mm256_castsi256_ps(_mm256_i32gather_epi64(bins, _mm256_castsi256_si128(binAt), 8));
  const __m256 pairsB =
      _mm256_castsi256_ps(_mm256_i32gather_epi64(bins, _mm256_extracti128_si256(binAt, 1), 8));
  const __m256 t0 = _mm256_shuffle_ps(pairsA, pairsB, 0x88);
  const __m256 l0 = _mm256_shuffle_ps(pairsA, pairsB, 0xDD);
  const __m256 xs = _mm256_mul_ps(delta, l0);
  __m256 p = _mm256_fmadd_ps(xs, _mm256_set1_ps(1.0f / 6.0f), _mm256_set1_ps(0.5f));
  p = _mm256_fmadd_ps(xs, p, _mm256_set1_ps(1.0f));
  p = _mm256_fmadd_ps(xs, p, _mm256_set1_ps(1.0f));
  return _mm256_sub_ps(_mm256_set1_ps(1.0f), _mm256_mul_ps(t0, p));
}

// Intensity and opacity per lane from the shade table: one 64-bit gather per four lanes,
// taken in the order (0, 1, 4, 5), (2, 3, 6, 7) so that de-interleaving leaves lane order.
__attribute__((target("avx2,fma"), always_inline)) inline void shadedSample(const SpanRow& row,
                                                                            __m256i index,
                                                                            __m256& intensity,
                                                                            __m256& opacity) {
  const long long* shades = reinterpret_cast<const long long*>(row.shades);
  const __m256i at = _mm256_permutevar8x32_epi32(index, _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7));
  const __m256 pairsA =
      _mm256_castsi256_ps(_mm256_i32gather_epi64(shades, _mm256_castsi256_si128(at), 8));
  const __m256 pairsB =
      _mm256_castsi256_ps(_mm256_i32gather_epi64(shades, _mm256_extracti128_si256(at, 1), 8));
  intensity = _mm256_shuffle_ps(pairsA, pairsB, 0x88);
  opacity = _mm256_shuffle_ps(pairsA, pairsB, 0xDD);
}

// Early termination: active pixels whose alpha `a` reached the threshold link to their right
// neighbour.
template <bool kLuminance>
__attribute__((target("avx2,fma"), always_inline)) inline void linkFinished(const SpanRow& row,
                                                                            int x,
                                                                            unsigned activeBits,
                                                                            __m256 a) {
  static constexpr const int* kLane = LaneOrder<kLuminance>::kLane;
  unsigned finished = activeBits & static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(
                                       a, _mm256_set1_ps(row.threshold), _CMP_GE_OQ)));
  while (finished != 0) {
    const int k = __builtin_ctz(finished);
    finished &= finished - 1;
    row.links[x + kLane[k]] = x + kLane[k] + 1;
  }
}

// Eight pixels from x: lanes, sample indices, classification, opacity, compositing and
// early termination. Returns the pixels composited, or -1 to leave x to the scalar loop.
template <bool kLuminance, bool kShaded>
__attribute__((target("avx2,fma"), always_inline)) inline int compositeChunk(const SpanRow& row,
                                                                             int x, int last) {
  static constexpr const int* kLane = LaneOrder<kLuminance>::kLane;
  const __m256i laneOrder = _mm256_setr_epi32(kLane[0], kLane[1], kLane[2], kLane[3], kLane[4],
                                              kLane[5], kLane[6], kLane[7]);
  __m256i active, binsInOrder;
  const int lanes = activeLanes(row, x, last, laneOrder, active, binsInOrder);
  if (lanes <= 0) return lanes;
  const unsigned activeBits = static_cast<unsigned>(lanes);
  const __m256i index = sampleIndices(row, x, laneOrder);

  const float* colours = reinterpret_cast<const float*>(row.colours);
  const __m256i colourAt = _mm256_slli_epi32(index, 2);
  __m256 red, alpha;
  if constexpr (kShaded) {
    shadedSample(row, index, red, alpha);
  } else {
    const __m256 delta = _mm256_permutevar8x32_ps(_mm256_loadu_ps(row.rayDelta + x), laneOrder);
    red = _mm256_i32gather_ps(colours + (kLuminance ? row.hue : 0), colourAt, 4);
    alpha = binnedAlpha(row, index, binsInOrder, delta);
  }
  __m256 a;
  if constexpr (kLuminance) {
    compositeLuminance(row.pixels + 2 * static_cast<int64_t>(x), red, alpha, active, a);
  } else {
    // A shade table exists only for a grey RGBA picture: green and blue equal red.
    const bool grey = kShaded || row.grey;
    const __m256 green = grey ? red : _mm256_i32gather_ps(colours + 1, colourAt, 4);
    const __m256 blue = grey ? red : _mm256_i32gather_ps(colours + 2, colourAt, 4);
    compositeRgba(row.pixels + 4 * static_cast<int64_t>(x), red, green, blue, alpha, active, a);
  }
  linkFinished<kLuminance>(row, x, activeBits, a);
  return __builtin_popcount(activeBits);
}

__attribute__((target("avx2,fma"))) int compositeSpans(const SpanRow& row, int x, int last,
                                                       int width, int64_t& taken) {
  const bool shaded = row.shades != nullptr;
  while (x <= last && x + 7 < width) {
    const int count = row.luminance ? (shaded ? compositeChunk<true, true>(row, x, last)
                                              : compositeChunk<true, false>(row, x, last))
                                    : (shaded ? compositeChunk<false, true>(row, x, last)
                                              : compositeChunk<false, false>(row, x, last));
    if (count < 0) return x;
    taken += count;
    x = firstOpenAtOrAfter(row.links, x + 8);
  }
  return x;
}

#else

bool spanKernelAvailable() { return false; }
int compositeSpans(const SpanRow&, int x, int, int, int64_t&) { return x; }

#endif

}  // namespace sw::compositor
