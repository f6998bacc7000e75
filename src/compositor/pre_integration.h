#pragma once
// Pre-integrated classification (docs/shear-warp.md, "Pre-integration"): between two
// neighbouring slices a ray's scalar runs linearly from the front sample's table index a to
// the back one's b, and the slab is classified as a whole instead of as one point sample.
//
// The slab's 2D table over (a, b) is evaluated from integral functions of the TF table rather
// than stored (65535^2 entries would not fit): with tau_i = -ln(1 - alpha_i), entry i's
// extinction per d0, and prefix sums T(n) = sum_{i<n} tau_i and K(n) = sum_{i<n} c_i tau_i in
// double,
//   extinction(a, b) = (T(hi + 1) - T(lo)) / (hi - lo + 1),   [lo, hi] = the entries between,
//   colour(a, b)     = (K(hi + 1) - K(lo)) / (T(hi + 1) - T(lo)),
// the mean extinction and the extinction-weighted mean colour over the entries the slab
// crosses. A ray whose slab is e units d0 long then takes opacity 1 - exp(-e extinction):
// exact for the linear profile whatever e is (the optical depth of a linear profile is its
// length times the mean extinction), so each ray's own slab length from its slice spacing
// needs no table of its own. The colour ignores the order inside the slab (the front part of
// an opaque slab hides its back; Lum et al. 2004 make the same approximation); a = b gives the
// entry itself, exactly the post-classified sample.
//
// Fully opaque entries (tau = +inf) count as kMaxExtinction, whose opacity is 1 in float for
// any slab of at least a hundredth of d0, so the sums stay finite.

#include <algorithm>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "compositor/classified_volume.h"

namespace sw::compositor {

static_assert(sizeof(glm::dvec3) == 3 * sizeof(double), "colourSums() reads K(n) as doubles");

class PreIntegration {
 public:
  static constexpr double kMaxExtinction = 1e4;

  struct Slab {
    float extinction;  // mean extinction per d0 over the slab's entries, >= 0
    glm::vec3 colour;  // extinction-weighted mean colour (not premultiplied)
  };

  explicit PreIntegration(const TfTable& table);

  // The slab from entry a to entry b (either order), both real entries (not the NaN entry).
  // Inline: it runs once per sub-slab; out of line it took 1.1 % of a `sw-bench trade` run
  // beside the 9.7 % of the stretch loop that calls it (perf).
  Slab slab(uint16_t a, uint16_t b) const {
    if (a == b) {
      const TfEntry& e = mEntries[a];
      return {mTau[a], glm::vec3(e.red, e.green, e.blue)};
    }
    const size_t lo = std::min(a, b), hi = std::max(a, b);
    const double depth = mExtinction[hi + 1] - mExtinction[lo];
    if (!(depth > 0.0)) return {0.0f, glm::vec3(0.0f)};
    const glm::dvec3 colour = (mColour[hi + 1] - mColour[lo]) / depth;
    return {static_cast<float>(depth / static_cast<double>(hi - lo + 1)), glm::vec3(colour)};
  }

  // The tables slab() reads, for the slab kernel's vector path (slab_kernel_simd.h), which
  // evaluates slab() a vector of (a, b) at a time with the same arithmetic: T(n) and K(n)
  // (three doubles per n, red green blue), n = 0 .. size; tau_i; the TF table's entries.
  const double* extinctionSums() const { return mExtinction.data(); }
  const double* colourSums() const { return &mColour[0].x; }
  const float* tau() const { return mTau.data(); }
  const TfEntry* entries() const { return mEntries; }

  uint64_t generation() const { return mGeneration; }  // the TfTable's
  size_t memoryBytes() const { return memoryBytesFor(mTau.size()); }
  // What the tables of a TF table of `entries` entries take.
  static size_t memoryBytesFor(size_t entries) {
    return (entries + 1) * (sizeof(double) + sizeof(glm::dvec3)) + entries * sizeof(float);
  }

 private:
  std::vector<double> mExtinction;  // T(n), n = 0 .. size
  std::vector<glm::dvec3> mColour;  // K(n)
  std::vector<float> mTau;          // tau_i as float, for a = b
  const TfEntry* mEntries;
  uint64_t mGeneration;
};

}  // namespace sw::compositor
