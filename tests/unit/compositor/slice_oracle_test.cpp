// The slice-intersection oracle of docs/shear-warp.md. For every intermediate pixel the test
// walks the slices front to back itself, finds the ray's crossing of each slice with
// Factorization::sliceOf, samples the volume there with its own trilinear interpolation in
// voxel-index space (on a slice the weight across slices is exactly 0, so this is the
// in-slice bilinear interpolation; or its own nearest-voxel rule), classifies with
// TransferFunction::evaluate, applies opacity correction with the ray's own world distance
// between slice crossings over d0, weighs each slice by the domain length it stands for,
// drops what lies behind the near plane (or, in parallel projection, the eye plane) with its
// own test in world space, and composites in double. It shares with the renderer only the
// factorization (view_factorization_test.cpp pins its identities); the crossings themselves
// are checked here to lie on one ray from the eye, front to back, in world coordinates built
// from the contract's placement formula. Early termination is off (a threshold of 2 is never
// reached), so every sample counts. Views include the pyramid split (eye at a face, eye
// inside): each part is compared with its own intermediate image.
//
// What is compared is the intermediate image, so the method's approximation error (sampling
// only at slices, the warp) is absent: what is left is float arithmetic, and any mismatch
// above it is a bug in slice order, sub-pixel placement, interpolation, classification,
// opacity correction, slice weights, clipping or compositing.
//
// Table resolution. ClassifiedVolume stores every voxel as its 16-bit transfer-function index
// round(v * (N - 1)) (TfTable::indexOf, an N-entry table over v in [0, 1]; N = 65535, or
// 4081 = 255 * 16 + 1 for uint8 volumes, classified_volume.h) and interpolates those
// indices, rounding the result to an entry. The oracle quantises the same way, voxels first,
// because a TF evaluated at the unquantised v differs from the table by up to half an entry,
// 7.6e-6 times the TF's slope, per sample, and even interpolating unquantised v and rounding
// afterwards lands one entry off often enough to measure 2.5e-5: ten times the float error
// this test is after. The rounding itself is the one place the two cannot agree exactly: the
// renderer interpolates in float, whose error at magnitudes below 65536 is a few 2^-9, so
// where the oracle's double-precision index lies within kRoundingBand of a half-integer the
// renderer may round to the other entry. The oracle counts such samples as ambiguous and adds
// to that pixel's tolerance the largest change either choice can make: T (2 |d alpha| +
// |d colour|), the sample's own term plus the rescaling of everything behind it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "compositor/shear_warp_renderer.h"
#include "compositor/view_factorization.h"
#include "core/camera_spec.h"
#include "shear_warp_test_support.h"
#include "volume/load_options.h"
#include "volume/synthetic.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::compositor {
namespace {

using volume::TransferFunction;
using volume::Volume;

// Entries of the renderer's table over v in [0, 1] (tableSizeFor, documented in
// classified_volume.h); restated here so that the oracle's quantisation is its own.
double tableEntries(const Volume& v) {
  return v.type() == volume::SampleType::kUint8 ? 4081.0 : 65535.0;
}

// Float32 interpolation of indices below 65536 rounds each of its ~8 operations by at most
// 2^-9 and fx, fy's own rounding adds < 0.002 each: worst case ~0.03 entries. 0.05 covers it.
constexpr double kRoundingBand = 0.05;

// Voxels: the renderer computes a crossing with its own (equivalent) double formula, which
// can differ from sliceOf by ~1e-13 for coordinates below 100. Only nearest-voxel selection
// is discontinuous there, and only at exact .5 ties, which simple view numbers do produce
// (a tie within 4e-15 occurs in the "perspective -x" view of the 41^3 volume).
constexpr double kTieBand = 1e-9;

// Float arithmetic in the renderer: each sample's alpha is 1 - e^(x ln(1 - a)) from a float
// exponent x, a float table entry ln(1 - a) and opacityFromLogTransparency (absolute error
// < 3e-7, opacity_math.h), and C and alpha are accumulated in float, each addition rounding
// by up to 6e-8 near 1. Over the <= 64 slices of these volumes a systematic worst case would
// be ~64 * 4e-7 ~ 3e-5; the errors are not systematic, and the measured maxima over every
// view here are 1e-8 .. 4.5e-7 (printed per part as "unambiguous"). 2e-6 is four times that,
// and still several times below the smallest real error this test has to see: one table
// entry too high on every sample (rounding down instead of to nearest) measures 2.5e-5.
constexpr double kFloatTolerance = 2e-6;

struct OracleImage {
  int width = 0, height = 0;
  std::vector<glm::dvec4> pixels;  // rgb = C (associated), a = 1 - T, like IntermediateImage
  std::vector<double> bound;       // extra tolerance from ambiguous table roundings
  int64_t samples = 0;             // samples inside the domain (any opacity)
  int64_t ambiguous = 0;
  double maxRayDeviation = 0.0;      // world units: crossings off the line from the eye
  double maxExponentMismatch = 0.0;  // own slice spacing vs Factorization::rayStepPerSlice
  bool frontToBack = true;
};

// The contract's placement (docs/rendering-contract.md): index p has world position (p + 0.5) s / m
// - E/(2m).
struct WorldFrame {
  glm::dvec3 scale, offset;
  explicit WorldFrame(const Volume& v) {
    const glm::dvec3 n(static_cast<double>(v.dims().x), static_cast<double>(v.dims().y),
                       static_cast<double>(v.dims().z));
    const glm::dvec3 extent = n * v.spacing();
    const double m = std::max({extent.x, extent.y, extent.z});
    scale = v.spacing() / m;
    offset = 0.5 * v.spacing() / m - extent / (2.0 * m);
  }
  glm::dvec3 world(const glm::dvec3& index) const { return index * scale + offset; }
};

// The TF-table index of every voxel, as a double (exact integers).
std::vector<double> quantisedVoxels(const Volume& v) {
  std::vector<double> out(static_cast<size_t>(v.voxelCount()));
  for (int64_t n = 0; n < v.voxelCount(); ++n)
    out[static_cast<size_t>(n)] =
        std::round(std::clamp(v.normalized(n), 0.0, 1.0) * (tableEntries(v) - 1.0));
  return out;
}

class Sampler {
 public:
  explicit Sampler(const Volume& v) : mDims(v.dims()), mIndex(quantisedVoxels(v)) {}

  double trilinear(const glm::dvec3& p) const {
    int64_t c[3];
    double t[3];
    for (int a = 0; a < 3; ++a) {
      const double x = std::clamp(p[a], 0.0, static_cast<double>(mDims[a] - 1));
      c[a] = std::min(static_cast<int64_t>(std::floor(x)), mDims[a] - 2);
      t[a] = x - static_cast<double>(c[a]);
    }
    double sum = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      double w = 1.0;
      int64_t q[3];
      for (int a = 0; a < 3; ++a) {
        const bool up = (corner >> a) & 1;
        w *= up ? t[a] : 1.0 - t[a];
        q[a] = c[a] + (up ? 1 : 0);
      }
      if (w != 0.0) sum += w * at(q[0], q[1], q[2]);
    }
    return sum;
  }

  // The interpolated index rounded half up to an entry, then the neighbouring entry when the
  // value lies within kRoundingBand of the rounding threshold.
  std::vector<double> bilinearEntries(const glm::dvec3& p) const {
    const double exact = trilinear(p);
    const double entry = std::floor(exact + 0.5);
    if (std::abs(exact - std::floor(exact) - 0.5) >= kRoundingBand) return {entry};
    return {entry, exact < entry ? entry - 1.0 : entry + 1.0};
  }

  // The nearest voxel centre, ties (a coordinate at .5) to the upper voxel. A coordinate
  // within kTieBand of .5 is a tie that double rounding in the renderer's own formula for the
  // same crossing may break the other way; the other voxels follow as candidates.
  std::vector<double> nearestEntries(const glm::dvec3& p) const {
    int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double x = std::clamp(p[a], 0.0, static_cast<double>(mDims[a] - 1));
      lo[a] = hi[a] = static_cast<int64_t>(std::floor(x + 0.5));
      const double fraction = x - std::floor(x);
      if (std::abs(fraction - 0.5) < kTieBand) {
        lo[a] = static_cast<int64_t>(std::floor(x));
        hi[a] = lo[a] + 1;
      }
      lo[a] = std::clamp(lo[a], int64_t{0}, mDims[a] - 1);
      hi[a] = std::clamp(hi[a], int64_t{0}, mDims[a] - 1);
    }
    std::vector<double> entries{at(hi[0], hi[1], hi[2])};
    for (int corner = 0; corner < 8; ++corner) {
      const double e = at((corner & 1) ? hi[0] : lo[0], (corner & 2) ? hi[1] : lo[1],
                          (corner & 4) ? hi[2] : lo[2]);
      if (std::find(entries.begin(), entries.end(), e) == entries.end()) entries.push_back(e);
    }
    return entries;
  }

 private:
  double at(int64_t x, int64_t y, int64_t z) const {
    return mIndex[static_cast<size_t>(x + mDims.x * (y + mDims.y * z))];
  }
  volume::Dims mDims;
  std::vector<double> mIndex;
};

struct Classified {
  double alpha;  // opacity-corrected for this segment
  glm::dvec3 colour;
};

Classified classify(const TransferFunction& tf, double entry, double entries, double exponent) {
  const glm::dvec4 c = tf.evaluate(entry / (entries - 1.0));
  const double alpha = c.a >= 1.0 ? 1.0 : -std::expm1(exponent * std::log1p(-c.a));
  return {c.a > 0.0 ? alpha : 0.0, glm::dvec3(c)};
}

OracleImage sliceOracle(const Volume& vol, const TransferFunction& tf, const CameraSpec& camera,
                        const Factorization& f, Interpolation interpolation) {
  const Sampler sampler(vol);
  const double entries = tableEntries(vol);
  const WorldFrame frame(vol);
  const glm::dvec3 s = vol.spacing();
  const double d0 = std::min({s.x, s.y, s.z}) * vol.worldScale();  // min(s) / m
  const int c = f.principalAxis, ai = (c + 1) % 3, aj = (c + 2) % 3;
  const double iMax = static_cast<double>(f.ni - 1), jMax = static_cast<double>(f.nj - 1);
  // Slice k of this factorization is original slice sliceBase +- k, front to back.
  const auto indexOf = [&](const glm::dvec2& ij, double k) {
    glm::dvec3 p;
    p[ai] = ij.x;
    p[aj] = ij.y;
    p[c] = static_cast<double>(f.sliceBase) + (f.reversed ? -k : k);
    return p;
  };
  // The contract's exclusion: behind the near plane (or, for parallel rays, behind the plane
  // through the eye where they start), measured along the view direction.
  const glm::dvec3 forward = camera.projection == Projection::kOffAxis
                                 ? -glm::normalize(glm::cross(camera.screenLR - camera.screenLL,
                                                              camera.screenUL - camera.screenLL))
                                 : glm::normalize(camera.center - camera.eye);
  const bool clipped = camera.near.has_value() || camera.projection == Projection::kParallel;
  const double nearDistance = camera.near.value_or(0.0);
  const glm::dvec3 viewDirection = glm::normalize(camera.center - camera.eye);

  OracleImage out;
  out.width = f.imageWidth;
  out.height = f.imageHeight;
  out.pixels.assign(static_cast<size_t>(out.width) * static_cast<size_t>(out.height),
                    glm::dvec4(0.0));
  out.bound.assign(out.pixels.size(), 0.0);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const double u = x + 0.5, v = y + 0.5;
      glm::dvec3 colour(0.0);
      double transmittance = 1.0, bound = 0.0, previousDepth = -INFINITY;
      bool first = true;
      glm::dvec3 rayDirection(0.0);
      for (int64_t ks = 0; ks < f.nk; ++ks) {
        const double k = static_cast<double>(ks);
        const glm::dvec2 ij = f.sliceOf(u, v, k);
        if (ij.x < 0.0 || ij.x > iMax || ij.y < 0.0 || ij.y > jMax) continue;
        const glm::dvec3 index = indexOf(ij, k);
        const glm::dvec3 world = frame.world(index);
        // Geometry: every crossing lies on the one ray from the eye (along the view
        // direction in parallel projection), farther along it than the previous crossing.
        const glm::dvec3 step = frame.world(indexOf(f.sliceOf(u, v, k + 1.0), k + 1.0)) - world;
        const double stepLength = glm::length(step);
        if (first) {
          rayDirection = camera.projection == Projection::kParallel
                             ? viewDirection
                             : glm::normalize(world - camera.eye);
          first = false;
        }
        const glm::dvec3 fromEye = world - camera.eye;
        const double depth = glm::dot(fromEye, rayDirection);
        const glm::dvec3 offLine = camera.projection == Projection::kParallel
                                       ? glm::cross(step / stepLength, rayDirection)
                                       : fromEye - depth * rayDirection;
        out.maxRayDeviation = std::max(out.maxRayDeviation, glm::length(offLine));
        // A perspective stack lies wholly in front of the eye; parallel rays extend behind the
        // eye plane in the sheared frame, and the clip below removes that part.
        const bool ahead = camera.projection == Projection::kParallel || depth > 0.0;
        if (!(depth > previousDepth && ahead)) out.frontToBack = false;
        previousDepth = depth;

        if (clipped && glm::dot(fromEye, forward) < nearDistance) continue;
        ++out.samples;

        // Opacity correction with this ray's world distance between slices. Each slice stands
        // for half the gap to each neighbour inside the stack, and slice 0 also for the lead-in
        // from the eye where the stack does not start at the domain's face (view_factorization.h;
        // the classic case is half weight on the first and last slice).
        const double weight = (ks == 0 ? f.leadIn : 0.5) + (ks == f.nk - 1 ? 0.0 : 0.5);
        const double spacing = stepLength / d0;
        const glm::dvec2 rendererStep = f.rayStepPerSlice(u, v);
        glm::dvec3 physical(0.0);
        physical[ai] = rendererStep.x * s[ai];
        physical[aj] = rendererStep.y * s[aj];
        physical[c] = s[c];
        out.maxExponentMismatch = std::max(
            out.maxExponentMismatch,
            std::abs(glm::length(physical) / std::min({s.x, s.y, s.z}) - spacing) / spacing);

        // candidates[0] is the oracle's table entry; any others are entries the renderer may
        // equally pick (see the header comment).
        const std::vector<double> candidates = interpolation == Interpolation::kBilinear
                                                   ? sampler.bilinearEntries(index)
                                                   : sampler.nearestEntries(index);
        const Classified here = classify(tf, candidates[0], entries, spacing * weight);
        if (candidates.size() > 1) ++out.ambiguous;
        double worst = 0.0;
        for (size_t n = 1; n < candidates.size(); ++n) {
          const Classified alt = classify(tf, candidates[n], entries, spacing * weight);
          const glm::dvec3 dc = glm::abs(alt.colour - here.colour);
          worst = std::max(worst,
                           2.0 * std::abs(alt.alpha - here.alpha) + std::max({dc.x, dc.y, dc.z}));
        }
        bound += transmittance * worst;
        colour += transmittance * here.alpha * here.colour;
        transmittance *= 1.0 - here.alpha;
      }
      const size_t p =
          static_cast<size_t>(y) * static_cast<size_t>(out.width) + static_cast<size_t>(x);
      out.pixels[p] = glm::dvec4(colour, 1.0 - transmittance);
      out.bound[p] = bound;
    }
  }
  return out;
}

struct Comparison {
  double maxClean = 0.0;  // pixels whose oracle had no ambiguous rounding
  double maxAny = 0.0;
  double maxBound = 0.0;
  int64_t violations = 0;  // channels off by more than kFloatTolerance + bound
  int64_t drawnPixels = 0;
};

Comparison compare(const IntermediateImage& image, const OracleImage& oracle) {
  Comparison r;
  for (int y = 0; y < oracle.height; ++y) {
    for (int x = 0; x < oracle.width; ++x) {
      const size_t p =
          static_cast<size_t>(y) * static_cast<size_t>(oracle.width) + static_cast<size_t>(x);
      const glm::dvec4 want = oracle.pixels[p];
      const glm::dvec4 got(image.rgba(x, y));
      if (want.a > 0.0 || got.a > 0.0) ++r.drawnPixels;
      for (int ch = 0; ch < 4; ++ch) {
        const double d = std::abs(got[ch] - want[ch]);
        r.maxAny = std::max(r.maxAny, d);
        if (oracle.bound[p] == 0.0) r.maxClean = std::max(r.maxClean, d);
        if (!(d <= kFloatTolerance + oracle.bound[p])) ++r.violations;
      }
      r.maxBound = std::max(r.maxBound, oracle.bound[p]);
    }
  }
  return r;
}

struct ViewCase {
  std::string name;
  CameraSpec camera;
  double quality = 1.0;
};

CameraSpec perspectiveAt(glm::dvec3 eye, double fovy = 30.0) {
  CameraSpec c;
  c.eye = eye;
  c.fovyDeg = fovy;
  return c;
}

// Every principal axis, both slice orders, parallel and off-axis, a non-unit quality, a near
// plane through the volume, and eyes that need the pyramid split (just outside a face, and
// inside), whose parts each have their own slice range and lead-in.
std::vector<ViewCase> viewCases() {
  std::vector<ViewCase> cases;
  cases.push_back({"perspective +z", perspectiveAt({0.9, 0.7, 2.5})});
  cases.push_back({"perspective -x", perspectiveAt({-2.4, 0.5, -1.0})});
  cases.push_back({"perspective +y q=1.5", perspectiveAt({0.3, 1.9, 0.7}), 1.5});
  cases.push_back({"perspective close", perspectiveAt({0.2, -0.1, 0.75}, 90.0)});
  CameraSpec nearPlane = perspectiveAt({0.9, 0.7, 2.5});
  nearPlane.near = 2.65;  // the centre is 2.75 away: about a third of the volume is cut
  cases.push_back({"perspective near plane", nearPlane});
  cases.push_back({"at a face (split)", perspectiveAt({0.1, 0.05, 0.52}, 90.0)});
  cases.push_back({"inside (split)", perspectiveAt({0.1, 0.05, 0.2}, 90.0)});
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = {-1.1, 0.6, -2.3};
  parallel.orthoHeight = 1.6;
  cases.push_back({"parallel -z", parallel});
  parallel.eye = {0.4, -2.7, 1.0};
  cases.push_back({"parallel -y", parallel});
  parallel.eye = {0.25, 0.3, 0.1};  // the eye plane, where parallel rays start, cuts the volume
  parallel.center = {0.25, 0.3, -2.0};
  cases.push_back({"parallel eye inside", parallel});
  CameraSpec offAxis;
  offAxis.projection = Projection::kOffAxis;
  offAxis.eye = {0.25, -0.1, 1.9};
  offAxis.screenLL = {-0.9, -0.6, 0.8};
  offAxis.screenLR = {0.7, -0.6, 0.8};
  offAxis.screenUL = {-0.9, 0.5, 0.8};
  cases.push_back({"off-axis", offAxis});
  return cases;
}

void expectOracleMatches(const std::string& volumeName, const Volume& vol,
                         const TransferFunction& tf, Interpolation interpolation) {
  const char* interp = interpolation == Interpolation::kBilinear ? "bilinear" : "nearest";
  for (const ViewCase& view : viewCases()) {
    test::ShearWarpSettings settings;
    settings.quality = view.quality;
    settings.options.interpolation = interpolation;
    settings.options.earlyTermination = test::kNoEarlyTermination;
    const test::ShearWarpResult sw = test::renderShearWarp(vol, tf, view.camera, 96, 96, settings);
    ASSERT_FALSE(sw.plan.parts.empty()) << view.name;
    int64_t drawn = 0, pixels = 0;
    for (size_t part = 0; part < sw.plan.parts.size(); ++part) {
      const Factorization& f = sw.plan.parts[part];
      const OracleImage oracle = sliceOracle(vol, tf, view.camera, f, interpolation);
      const Comparison r = compare(sw.intermediates[part], oracle);
      drawn += r.drawnPixels;
      pixels += int64_t{f.imageWidth} * f.imageHeight;
      std::printf(
          "SliceOracle %s %s %-24s part %zu/%zu %c%c slices %lld image %dx%d: max|diff| "
          "%.2e (unambiguous) %.2e (all), ambiguous %lld of %lld samples, max bound "
          "%.1e, ray deviation %.1e\n",
          volumeName.c_str(), interp, view.name.c_str(), part + 1, sw.plan.parts.size(),
          f.reversed ? '-' : '+', "xyz"[f.principalAxis], static_cast<long long>(f.nk),
          f.imageWidth, f.imageHeight, r.maxClean, r.maxAny,
          static_cast<long long>(oracle.ambiguous), static_cast<long long>(oracle.samples),
          r.maxBound, oracle.maxRayDeviation);
      // Crossings on one straight ray, to double rounding of world positions of size ~1.
      EXPECT_LT(oracle.maxRayDeviation, 1e-12) << view.name;
      EXPECT_TRUE(oracle.frontToBack) << view.name;
      // rayStepPerSlice is (u - tU) sW / q - sI: a difference of terms up to ~100 voxels in
      // the steep pyramids, so its relative rounding reaches a few 1e-12.
      EXPECT_LT(oracle.maxExponentMismatch, 1e-10) << view.name;
      EXPECT_LE(r.maxClean, kFloatTolerance) << view.name << " part " << part;
      EXPECT_EQ(r.violations, 0) << view.name << " part " << part << ": max diff " << r.maxAny;
      // Ambiguity is the exception, or the bounds would carry the comparison: ~10% of
      // samples lie in the bilinear rounding band (2 x 0.05 of every entry), ties are rare.
      EXPECT_LE(oracle.ambiguous,
                oracle.samples / (interpolation == Interpolation::kBilinear ? 5 : 100))
          << view.name;
    }
    // Something must have been drawn, or the comparison proves nothing.
    EXPECT_GT(drawn, pixels / 20) << view.name;
  }
}

Volume synthetic(const std::string& spec) {
  volume::LoadOptions options;
  options.progress = false;
  return volume::makeSynthetic(spec, options);
}

// Semi-transparent: a ray through the whole volume keeps a visible transmittance, so every
// slice's contribution (and its order) shows in the pixel.
TransferFunction marschnerLobbTf() {
  return TransferFunction::parse("0:0:0:0:0,0.3:0.2:0.4:0.9:0.02,0.6:1:0.8:0.3:0.12,1:1:1:1:0.3");
}

// Air transparent, cast metal (~0.65) faint, steel (~0.95) denser.
TransferFunction engineTf() {
  return TransferFunction::parse(
      "0:0:0:0:0,0.2:0:0:0:0,0.5:0.8:0.5:0.3:0.03,0.7:0.9:0.7:0.5:0.08,1:1:1:1:0.35");
}

TEST(SliceOracle, BilinearMarschnerLobb) {
  expectOracleMatches("marschner-lobb", synthetic("marschner-lobb"), marschnerLobbTf(),
                      Interpolation::kBilinear);
}

TEST(SliceOracle, BilinearEngine) {
  expectOracleMatches("engine:64x64x28", synthetic("engine:64x64x28"), engineTf(),
                      Interpolation::kBilinear);
}

TEST(SliceOracle, NearestMarschnerLobb) {
  expectOracleMatches("marschner-lobb", synthetic("marschner-lobb"), marschnerLobbTf(),
                      Interpolation::kNearest);
}

TEST(SliceOracle, NearestEngine) {
  expectOracleMatches("engine:64x64x28", synthetic("engine:64x64x28"), engineTf(),
                      Interpolation::kNearest);
}

}  // namespace
}  // namespace sw::compositor
