#include "compositor/shear_warp_renderer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <optional>
#include <vector>

#include "compositor/opacity_math.h"
#include "compositor/opacity_tables.h"
#include "compositor/slab_kernel.h"
#include "compositor/slab_row.h"
#include "compositor/span_kernel.h"
#include "core/check.h"

namespace sw::compositor {

namespace {

// floor and ceil for the finite, moderate values of pixel bounds, without the libm call that
// x86-64's baseline instruction set needs for std::floor (it runs once per cell run).
int64_t floorToInt(double x) {
  const int64_t t = static_cast<int64_t>(x);
  return t - (static_cast<double>(t) > x ? 1 : 0);
}
int64_t ceilToInt(double x) {
  const int64_t t = static_cast<int64_t>(x);
  return t + (static_cast<double>(t) < x ? 1 : 0);
}

// Per-pixel state of one compositeRows call (see there).
struct RowScratch {
  std::vector<int32_t> rayBin;
  std::vector<float> rayDelta, rayExponent;
  std::vector<int> nextOpen;
  std::vector<double> columnTerm;
  // The shade table and what it was built for (opacity_tables.h): a frame's row blocks on
  // one thread share it, so it is built once per thread and view, not once per block.
  std::vector<ShadeEntry> shades;
  uint64_t shadeGeneration = 0;  // TfTable::generation; 0: none built
  int32_t shadeOffset = -1;
  uint32_t shadeDeltaBits = 0;
  int shadeHue = -1;
  // The slab kernel's back-end samples (slab_kernel.h), per pixel of the row range.
  std::vector<float> slabIndex;
  std::vector<int32_t> slabSlice;
  void reserve(size_t pixels, size_t links, size_t columns) {
    if (rayBin.size() < pixels) {
      rayBin.resize(pixels);
      rayDelta.resize(pixels);
      rayExponent.resize(pixels);
    }
    if (nextOpen.size() < links) nextOpen.resize(links);
    if (columnTerm.size() < columns) columnTerm.resize(columns);
  }
};

}  // namespace

ShearWarpRenderer::ShearWarpRenderer(const volume::Volume& volume,
                                     const volume::TransferFunction& tf)
    : mVolume(volume),
      mTable(std::make_unique<TfTable>(tf, tableSizeFor(volume.type()))),
      mOpacity(std::make_unique<OpacityTables>()) {}

void ShearWarpRenderer::setTransferFunction(const volume::TransferFunction& tf) {
  mTable = std::make_unique<TfTable>(tf, tableSizeFor(mVolume.type()));
  mOpacity->clear();
  for (auto& axis : mAxes) axis.reset();
  for (auto& axis : mSlabAxes) axis.reset();
  mPreIntegration.reset();
}

RayLengthTerms::RayLengthTerms(const Factorization& f, const glm::dvec3& spacing)
    : mF(f),
      mSi(spacing[(f.principalAxis + 1) % 3]),
      mSj(spacing[(f.principalAxis + 2) % 3]),
      mSk(spacing[f.principalAxis]),
      mMinSpacing(std::min({spacing.x, spacing.y, spacing.z})) {}

double RayLengthTerms::column(double u) const {
  const double di = ((u - mF.offsetU) * mF.shearW / mF.quality - mF.shearI) * mSi;
  return di * di;
}

double RayLengthTerms::row(double v) const {
  const double dj = ((v - mF.offsetV) * mF.shearW / mF.quality - mF.shearJ) * mSj;
  return dj * dj;
}

float RayLengthTerms::exponent(double columnTerm, double rowTerm) const {
  return static_cast<float>(std::sqrt(columnTerm + rowTerm + mSk * mSk) / mMinSpacing);
}

float rayLengthExponent(const Factorization& f, const glm::dvec3& spacing, double u, double v) {
  const RayLengthTerms terms(f, spacing);
  return terms.exponent(terms.column(u), terms.row(v));
}

bool compositesSlabs(const CompositeOptions& options) {
  return options.classification == Classification::kPreIntegrated || options.sliceSamples > 1;
}

const ClassifiedVolume& ShearWarpRenderer::prepare(const Factorization& f,
                                                   const CompositeOptions& options) {
  const bool slab = compositesSlabs(options);
  auto& slot = (slab ? mSlabAxes : mAxes)[static_cast<size_t>(f.principalAxis)];
  if (!slot)
    slot = std::make_unique<ClassifiedVolume>(mVolume, *mTable, f.principalAxis,
                                              slab ? RunCriterion::kSlab : RunCriterion::kCell);
  if (options.classification == Classification::kPreIntegrated && !mPreIntegration)
    mPreIntegration = std::make_unique<PreIntegration>(*mTable);
  // The ray lengths of f's pixel centres: the step (di, dj) is affine in u alone and v
  // alone, so its length is largest at a corner and smallest where each component is
  // nearest zero within the image. e = 1 is what rays have without opacity correction.
  if (f.imageWidth > 0 && f.imageHeight > 0) {
    const glm::dvec3& s = mVolume.spacing();
    const double uLow = 0.5, uHigh = f.imageWidth - 0.5, vLow = 0.5, vHigh = f.imageHeight - 0.5;
    float eMax = 0.0f;
    for (const double u : {uLow, uHigh})
      for (const double v : {vLow, vHigh}) eMax = std::max(eMax, rayLengthExponent(f, s, u, v));
    double uNearest = uLow, vNearest = vLow;
    if (f.shearW != 0.0) {
      uNearest = std::clamp(f.offsetU + f.shearI * f.quality / f.shearW, uLow, uHigh);
      vNearest = std::clamp(f.offsetV + f.shearJ * f.quality / f.shearW, vLow, vHigh);
    }
    const float eMin = rayLengthExponent(f, s, uNearest, vNearest);
    mOpacity->build(*mTable, 1.0f, 1.0f);
    mOpacity->build(*mTable, eMin, eMax);
  }
  return *slot;
}

size_t ShearWarpRenderer::classifiedMemoryBytes() const {
  size_t bytes = mOpacity->memoryBytes() + (mPreIntegration ? mPreIntegration->memoryBytes() : 0);
  for (const auto* axes : {&mAxes, &mSlabAxes})
    for (const auto& axis : *axes)
      if (axis) bytes += axis->memoryBytes();
  return bytes;
}

int ShearWarpRenderer::builtAxes() const {
  int built = 0;
  for (int a = 0; a < 3; ++a)
    built += mAxes[static_cast<size_t>(a)] || mSlabAxes[static_cast<size_t>(a)] ? 1 : 0;
  return built;
}

PixelLayout ShearWarpRenderer::intermediateLayout(const CompositeOptions& options) const {
  return options.luminance && mTable->oneHue ? PixelLayout::kLuminanceAlpha : PixelLayout::kRgba;
}

glm::vec3 ShearWarpRenderer::intermediateTint(const CompositeOptions& options) const {
  return intermediateLayout(options) == PixelLayout::kLuminanceAlpha ? mTable->tint
                                                                     : glm::vec3(1.0f);
}

namespace {

// Per pixel of a compositeRows range (row r, column x at r * width + x): its ray's opacity
// correction, constant along the ray (the ray's world distance between slices over
// d0 = min(s) / m, its bin table and offset from the bin's centre, opacity_tables.h), and the
// opaque-pixel run links (Lacroute, pixel_links.h), `stride` = width + 1 per row, entry
// `width` of each row its sentinel.
struct RayTables {
  const int32_t* rayBin;  // offset of the ray's bin table, -1: exponential
  const float* rayDelta;  // e / c_b - 1
  const float* rayExponent;
  int* nextOpen;
  size_t stride;
  bool uniform;  // one ray length (and so one bin and offset) for the whole range
};

// A ray's bin offset and its offset from the bin's centre (opacity_tables.h), remembering the
// last bin looked up: neighbouring rays share their bin.
class RayBinCache {
 public:
  struct Ray {
    int32_t offset;
    float delta;
  };
  explicit RayBinCache(const OpacityTables& opacity) : mOpacity(opacity) {}
  Ray of(float e) {
    const int b = OpacityTables::binOf(e);
    if (b != mBin) {
      mBin = b;
      mOffset = mOpacity.offsetOf(b);
      mCentre = OpacityTables::centreOf(b);
    }
    return {mOffset, e / mCentre - 1.0f};
  }

 private:
  const OpacityTables& mOpacity;
  int mBin = -1;
  int32_t mOffset = -1;
  float mCentre = 1.0f;
};

// The shade table of `table` for rays of bin offset `offset` and offset `delta`, from
// `scratch` where it was built for exactly these, else built there now.
const ShadeEntry* shadeTableFor(const TfTable& table, int hue, const OpacityEntry* bins,
                                int32_t offset, float delta, RowScratch& scratch) {
  const uint32_t deltaBits = std::bit_cast<uint32_t>(delta);
  const bool built = scratch.shadeGeneration == table.generation && scratch.shadeOffset == offset &&
                     scratch.shadeDeltaBits == deltaBits && scratch.shadeHue == hue;
  if (!built) {
    buildShadeTable(table, hue, bins + offset, delta, scratch.shades);
    scratch.shadeGeneration = table.generation;
    scratch.shadeOffset = offset;
    scratch.shadeDeltaBits = deltaBits;
    scratch.shadeHue = hue;
  }
  return scratch.shades.data();
}

// Fills the ray tables of rows [first, first + rows) in `scratch`, which is kept per thread
// across calls: every element is written here before it is read, so growing the vectors is
// the only cost (no allocation or zeroing per call). The ray step's i component depends on u
// alone and its j component on v alone, so the squared terms are tabulated per column and per
// row; the sum and the rounding are those of rayLengthExponent, term for term, so both give
// the same float.
RayTables fillRayTables(const Factorization& f, const glm::dvec3& spacing,
                        OpacityCorrection correction, const OpacityTables& opacity, int first,
                        int rows, RowScratch& scratch) {
  const int width = f.imageWidth;
  const size_t stride = static_cast<size_t>(width) + 1;
  const size_t pixels = static_cast<size_t>(rows) * static_cast<size_t>(width);
  scratch.reserve(pixels, static_cast<size_t>(rows) * stride, static_cast<size_t>(width));
  int32_t* rayBin = scratch.rayBin.data();
  float* rayDelta = scratch.rayDelta.data();
  float* rayExponent = scratch.rayExponent.data();
  int* nextOpen = scratch.nextOpen.data();
  const RayLengthTerms terms(f, spacing);
  double* columnTerm = scratch.columnTerm.data();
  for (int x = 0; x < width; ++x) columnTerm[x] = terms.column(x + 0.5);
  // Parallel projection (shearW = 0), no correction or one per frame: every ray has the same
  // length, so one exponent, bin and offset serve the whole range (the per-pixel square root
  // and divisions were a sixth of compositeRows' own time in perf). Per frame, the length is
  // that of the ray through the image's centre (OpacityCorrection), the same for every row
  // range of f; prepare() built its bin, as it lies between the image's shortest and longest.
  const bool uniform = correction != OpacityCorrection::kPerRay || f.shearW == 0.0;
  RayBinCache cache(opacity);
  if (uniform) {
    const bool centre = correction == OpacityCorrection::kPerFrame && f.shearW != 0.0;
    const double u = centre ? 0.5 * width : 0.5, v = centre ? 0.5 * f.imageHeight : 0.5;
    const float e = correction == OpacityCorrection::kOff
                        ? 1.0f
                        : terms.exponent(terms.column(u), terms.row(v));
    const RayBinCache::Ray ray = cache.of(e);
    std::fill(rayBin, rayBin + pixels, ray.offset);
    std::fill(rayDelta, rayDelta + pixels, ray.delta);
    std::fill(rayExponent, rayExponent + pixels, e);
  }
  for (int r = 0; r < rows; ++r) {
    int* links = nextOpen + static_cast<size_t>(r) * stride;
    for (int x = 0; x <= width; ++x) links[x] = x;
    if (uniform) continue;
    const double rowTerm = terms.row(first + r + 0.5);
    const size_t rowAt = static_cast<size_t>(r) * static_cast<size_t>(width);
    for (int x = 0; x < width; ++x) {
      const float e = terms.exponent(columnTerm[x], rowTerm);
      const RayBinCache::Ray ray = cache.of(e);
      rayBin[rowAt + static_cast<size_t>(x)] = ray.offset;
      rayDelta[rowAt + static_cast<size_t>(x)] = ray.delta;
      rayExponent[rowAt + static_cast<size_t>(x)] = e;
    }
  }
  return {rayBin, rayDelta, rayExponent, nextOpen, stride, uniform};
}

// What every slice row of one compositeRows call shares. Luminance-alpha: one float of
// intensity (the entry's colour in the hue channel, which for a grey table is red) and alpha
// per pixel, accumulated exactly as RGBA accumulates that channel.
struct RowsSetup {
  const TfEntry* colours;
  const OpacityEntry* bins;
  const ShadeEntry* shades;   // or null: see opacity_tables.h
  const PreIntegration* pre;  // or null: post-classification
  bool slabs;                 // compositesSlabs(): slab by slab (compositeSlabSample)
  // Or null: pre-integrated slabs with the fast kernel instead (slab_kernel.h), whose cache
  // spans the row range (row r at r * width; set only with slabKernel).
  const SlabKernelSetup* slabKernel;
  SlabSampleCache slabCache;
  int sliceSamples;   // CompositeOptions::sliceSamples
  uint16_t nanIndex;  // TfTable::nanIndex
  float threshold;
  bool bilinear, simd, grey, luminance;
  int channels, hue;
  SpanKernel spanKernel;  // span_kernel.h's, for this call's target, where simd
};

// One slice of the stack: where its rows lie in the intermediate image and what its samples
// weigh.
struct SliceGeometry {
  double kd;  // the slice index ks as a double
  double w;   // 1 + shearW k: the slice's perspective divisor
  int64_t kOriginal;
  // The domain length this slice stands for, in slices: half the gap to each neighbour,
  // none beyond the domain's last slice, and the lead-in from the eye for slice 0.
  float sliceWeight;
  // Pre-integration: what slice ks adds in slices, the slab from the previous slice (1), or
  // for slice 0 its sample over the lead-in from the eye (f.leadIn, 0 for a ray that starts
  // outside); with the post weights' total.
  float slabWeight;
  bool unitWeight;  // interior slices weigh exactly 1: their opacity comes from the bin tables
  bool useSpans;
  double a;             // pixels per voxel: q / w
  double uOrigin;       // u of i = 0
  double inverseScale;  // voxels per pixel: 1 / a
  int64_t footprint;    // pixels of the whole slice row inside this image (RLE statistics)
};

[[gnu::always_inline]] inline SliceGeometry sliceGeometry(const Factorization& f, int64_t ks,
                                                          bool simd) {
  SliceGeometry g;
  g.kd = static_cast<double>(ks);
  g.w = 1.0 + f.shearW * g.kd;
  g.kOriginal = f.reversed ? f.sliceBase - ks : f.sliceBase + ks;
  g.sliceWeight = static_cast<float>((ks == 0 ? f.leadIn : 0.5) + (ks == f.nk - 1 ? 0.0 : 0.5));
  g.slabWeight = static_cast<float>(ks == 0 ? f.leadIn : 1.0);
  g.unitWeight = g.sliceWeight == 1.0f;
  g.useSpans = simd && g.unitWeight;
  g.a = f.quality / g.w;
  g.uOrigin = g.a * f.shearI * g.kd + f.offsetU;
  g.inverseScale = g.w / f.quality;
  g.footprint = std::max<int64_t>(
      0, std::min<int64_t>(f.imageWidth - 1,
                           floorToInt(g.a * static_cast<double>(f.ni - 1) + g.uOrigin - 0.5)) -
             std::max<int64_t>(0, ceilToInt(g.uOrigin - 0.5)) + 1);
  return g;
}

// The near plane restricted to the slice row at (jf, kd) is a bound on i: g0 + gi i >= 0.
// Narrows [iLow, iHigh] to it; false when no i of the row is in front of the plane.
[[gnu::always_inline]] inline bool nearPlaneBounds(const Factorization& f,
                                                   const glm::dvec4& halfSpace, double jf,
                                                   double kd, double& iLow, double& iHigh) {
  const glm::dvec4 origin = f.indexFromPermuted * glm::dvec4(0.0, jf, kd, 1.0);
  const double g0 = glm::dot(glm::dvec3(halfSpace), glm::dvec3(origin)) + halfSpace.w;
  const double gi = glm::dot(glm::dvec3(halfSpace), glm::dvec3(f.indexFromPermuted[0]));
  if (gi > 0.0) {
    iLow = -g0 / gi;
  } else if (gi < 0.0) {
    iHigh = -g0 / gi;
  } else if (g0 < 0.0) {
    return false;
  }
  return true;
}

// The scalar loop's per-row state: copies of the kernel's SpanRow fields it reads (kept in
// locals: SpanRow's address escapes to the kernel) and the slice's weight.
struct ScalarRow {
  float* out;
  int* links;
  const int32_t* rayBin;
  const float* rayDelta;
  const float* rayExponent;
  const uint16_t* row0;
  const uint16_t* row1;
  float fy;
  double uOrigin, inverseScale;
  int64_t iLast;
  float sliceWeight;
  bool unitWeight;
  // Slab compositing only (compositesSlabs): the slab from the previous slice to this one.
  float slabWeight = 0.0f;
  const SlabRow* slab = nullptr;
  SlabKernelRow kernel;  // setup.slabKernel's view of the row (set only with it)
};

// Cell i0 of voxel rows row0, row1 at (fx, fy) in [0, 1]^2: the bilinear interpolation of
// its four table indices (before rounding), or the nearest corner's index.
[[gnu::always_inline]] inline float cellSample(const uint16_t* row0, const uint16_t* row1,
                                               int64_t i0, float fx, float fy, bool bilinear) {
  if (!bilinear) return static_cast<float>((fy < 0.5f ? row0 : row1)[fx < 0.5f ? i0 : i0 + 1]);
  const float top = static_cast<float>(row0[i0]) +
                    fx * (static_cast<float>(row0[i0 + 1]) - static_cast<float>(row0[i0]));
  const float bottom = static_cast<float>(row1[i0]) +
                       fx * (static_cast<float>(row1[i0 + 1]) - static_cast<float>(row1[i0]));
  return top + fy * (bottom - top);
}

// The table index at pixel x of a slice row (rows row0, row1 at height fy; i = (x + 0.5 -
// uOrigin) inverseScale clamped to [iBegin, iEnd]): bilinear, rounded, or the nearest sample.
[[gnu::always_inline]] inline uint16_t sampleIndexAt(const uint16_t* row0, const uint16_t* row1,
                                                     float fy, double uOrigin, double inverseScale,
                                                     int64_t iLast, bool bilinear, int x,
                                                     double iBegin, double iEnd) {
  const double iFloat = std::clamp((x + 0.5 - uOrigin) * inverseScale, iBegin, iEnd);
  const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(iFloat), iLast);
  const float fx = static_cast<float>(iFloat - static_cast<double>(i0));
  const float value = cellSample(row0, row1, i0, fx, fy, bilinear);
  return static_cast<uint16_t>(bilinear ? value + 0.5f : value);
}

// Composites pixel x of a cell run [iBegin, iEnd] the way span_kernel.h's oracle does: the
// sample interpolated in double position, its table entry, its opacity from the ray's bin
// (or the exponential) and front-to-back compositing; finished pixels are linked out.
[[gnu::always_inline]] inline void compositeSample(const ScalarRow& row, const RowsSetup& setup,
                                                   int x, double iBegin, double iEnd,
                                                   int64_t& samples) {
  float* pixel = row.out + static_cast<size_t>(x) * static_cast<size_t>(setup.channels);
  float& pixelAlpha = pixel[setup.channels - 1];
  const uint16_t index = sampleIndexAt(row.row0, row.row1, row.fy, row.uOrigin, row.inverseScale,
                                       row.iLast, setup.bilinear, x, iBegin, iEnd);
  ++samples;
  const TfEntry& entry = setup.colours[index];
  const float logT = entry.logTransparency;
  if (logT == 0.0f) return;
  const int32_t bin = row.rayBin[x];
  if (setup.shades && row.unitWeight) {
    // One hue: the intensity stands for every channel the layout keeps.
    const ShadeEntry& shade = setup.shades[index];
    const float weight = (1.0f - pixelAlpha) * shade.opacity;
    for (int c = 0; c < setup.channels - 1; ++c) pixel[c] += weight * shade.intensity;
    pixelAlpha += weight;
    if (pixelAlpha >= setup.threshold) row.links[x] = x + 1;
    return;
  }
  const float alpha = row.unitWeight && bin >= 0
                          ? 1.0f - transparencyFromBin(setup.bins[bin + index], row.rayDelta[x])
                          : opacityFromLogTransparency(row.rayExponent[x] * row.sliceWeight * logT);
  const float weight = (1.0f - pixelAlpha) * alpha;
  if (setup.luminance) {
    const int hue = setup.hue;
    pixel[0] += weight * (hue == 0 ? entry.red : hue == 1 ? entry.green : entry.blue);
  } else {
    pixel[0] += weight * entry.red;
    pixel[1] += weight * entry.green;
    pixel[2] += weight * entry.blue;
  }
  pixelAlpha += weight;
  if (pixelAlpha >= setup.threshold) row.links[x] = x + 1;
}

// The table index (as a float, before rounding) at permuted (i, j) of slice k, (i, j)
// clamped into the slice (callers clip to it first: only rounding can leave it), or -1 where
// a corner it reads is NaN.
inline float indexAt(const SlabRow& slab, int64_t k, double i, double j) {
  i = std::clamp(i, 0.0, static_cast<double>(slab.ni - 1));
  j = std::clamp(j, 0.0, static_cast<double>(slab.nj - 1));
  const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(i), slab.ni - 2);
  const int64_t j0 = std::min<int64_t>(static_cast<int64_t>(j), slab.nj - 2);
  const uint16_t* r0 = slab.classified->row(k, j0);
  const uint16_t* r1 = slab.classified->row(k, j0 + 1);
  const uint16_t nan = slab.nanIndex;
  if (r0[i0] == nan || r0[i0 + 1] == nan || r1[i0] == nan || r1[i0 + 1] == nan) return -1.0f;
  return cellSample(r0, r1, i0, static_cast<float>(i - static_cast<double>(i0)),
                    static_cast<float>(j - static_cast<double>(j0)), slab.bilinear);
}

// One stretch of pixel x's ray between two slices: point a (t = 0) to point b (t = 1), each
// a slice's end and the ray's i there.
struct RayStretch {
  const SlabRow::End* a;
  const SlabRow::End* b;
  double ia, ib;
  // The part of [0, 1] inside the volume and in front of the near plane (slab_row.h).
  void clip(const SlabRow& slab, double& t0, double& t1) const {
    clipStretch(slab, *a, *b, ia, ib, t0, t1);
  }
  // Trilinear at t: the two slices' bilinear samples at the ray's point, weighed by depth.
  float indexAt(const SlabRow& slab, double t) const {
    const double i = ia + t * (ib - ia), j = a->jf + t * (b->jf - a->jf);
    const float front = t == 1.0 ? 0.0f : compositor::indexAt(slab, a->kOriginal, i, j);
    const float back = t == 0.0 ? 0.0f : compositor::indexAt(slab, b->kOriginal, i, j);
    if (front < 0.0f || back < 0.0f) return -1.0f;
    const float w = static_cast<float>(t);
    return (1.0f - w) * front + w * back;
  }
};

// What slab compositing adds to one pixel: its weight per unit of opacity and the classified
// values it composites, front to back.
struct SlabPixel {
  float* pixel;
  const RowsSetup& setup;
  // Composites `part` over `length` units d0; true once the pixel is finished.
  bool add(float length, const PreIntegration::Slab& part) const {
    return addSlabPart(pixel, setup.channels, setup.luminance, setup.hue, setup.threshold, length,
                       part);
  }
  PreIntegration::Slab entry(float index) const {
    const TfEntry& t = setup.colours[static_cast<uint16_t>(index + 0.5f)];
    return {-t.logTransparency, glm::vec3(t.red, t.green, t.blue)};
  }
};

// The stretch's part inside the volume, e units d0 for the whole stretch, cut into `count`
// sub-slabs: pre-integration classifies each between the trilinear samples at its ends (an
// end on NaN takes the other's value), post takes the sample at its middle. True once the
// pixel is finished.
bool compositeStretch(const SlabRow& slab, const RayStretch& ray, const SlabPixel& out, float e,
                      int count, int64_t& samples) {
  double t0, t1;
  ray.clip(slab, t0, t1);
  if (!(t0 < t1)) return false;
  const float length = e * static_cast<float>(t1 - t0) / static_cast<float>(count);
  const auto at = [&](double fraction) { return t0 + (t1 - t0) * fraction; };
  if (!out.setup.pre) {
    for (int n = 0; n < count; ++n) {
      const float v = ray.indexAt(slab, at((n + 0.5) / count));
      ++samples;
      if (v >= 0.0f && out.add(length, out.entry(v))) return true;
    }
    return false;
  }
  float previous = ray.indexAt(slab, at(0.0));
  ++samples;
  for (int n = 1; n <= count; ++n) {
    const float next = ray.indexAt(slab, at(static_cast<double>(n) / count));
    ++samples;
    const float a = previous >= 0.0f ? previous : next, b = next >= 0.0f ? next : previous;
    previous = next;
    if (a >= 0.0f && out.add(length, out.setup.pre->slab(static_cast<uint16_t>(a + 0.5f),
                                                         static_cast<uint16_t>(b + 0.5f))))
      return true;
  }
  return false;
}

// Slab compositing (compositesSlabs) at pixel x of slice k: the stretch of its ray from the
// previous slice to this one (for slice 0, its own sample over the lead-in from the eye), and,
// where the ray has left the volume by the next slice, the stretch up to where it leaves, so
// that every ray integrates the part of its length inside the volume. `count` sub-slabs a
// stretch: CompositeOptions::sliceSamples, or one per d0 of the ray's slab length.
[[gnu::always_inline]] inline void compositeSlabSample(const ScalarRow& row, const RowsSetup& setup,
                                                       int x, double iBegin, double iEnd,
                                                       int64_t& samples) {
  const SlabPixel out{row.out + static_cast<size_t>(x) * static_cast<size_t>(setup.channels),
                      setup};
  const SlabRow& slab = *row.slab;
  const float e = row.rayExponent[x];
  const int count = setup.sliceSamples > 0 ? setup.sliceSamples
                                           : std::clamp(static_cast<int>(e), 1, kMaxSliceSamples);
  const auto iOf = [x](const SlabRow::End& end) {
    return (x + 0.5 - end.uOrigin) * end.inverseScale;
  };
  bool finished = false;
  if (!slab.hasFront) {
    ++samples;
    finished =
        row.slabWeight > 0.0f &&
        out.add(e * row.slabWeight,
                out.entry(sampleIndexAt(row.row0, row.row1, row.fy, row.uOrigin, row.inverseScale,
                                        row.iLast, setup.bilinear, x, iBegin, iEnd)));
  } else {
    const RayStretch ray{&slab.front, &slab.back, iOf(slab.front), iOf(slab.back)};
    finished = compositeStretch(slab, ray, out, e, count, samples);
  }
  if (!finished && slab.hasNext) {
    const RayStretch ray{&slab.back, &slab.next, iOf(slab.back), iOf(slab.next)};
    double t0, t1;
    ray.clip(slab, t0, t1);
    if (t1 < 1.0) finished = compositeStretch(slab, ray, out, e, count, samples);
  }
  if (finished) row.links[x] = x + 1;
}

// Composites the open pixels x0 .. x1 of one cell run: a vector at a time with the SIMD kernel
// where the slice allows it, the rest (and whatever the kernel hands back) one by one.
// Returns the pixels processed (the rest were skipped as opaque).
template <bool kSlabs>
[[gnu::always_inline]] inline int compositeRun(SpanRow& span, const ScalarRow& row,
                                               const RowsSetup& setup, bool useSpans,
                                               const CellRun& run, int x0, int x1, int width,
                                               CompositeStats& local) {
  int processed = 0;
  span.iBegin = run.begin;
  span.iEnd = run.end;
  const double iBegin = static_cast<double>(run.begin), iEnd = static_cast<double>(run.end);
  int* links = row.links;
  if constexpr (kSlabs) {
    if (setup.slabKernel)
      return compositeSlabRun(row.kernel, *setup.slabKernel, x0, x1, iBegin, iEnd, local.samples);
  }
  for (int x = firstOpenAtOrAfter(links, x0); x <= x1; x = firstOpenAtOrAfter(links, x + 1)) {
    if (useSpans) {
      int64_t taken = 0;
      x = setup.spanKernel(span, x, x1, width, taken);
      processed += static_cast<int>(taken);
      local.samples += taken;
      local.spanSamples += taken;
      if (x > x1) break;
    }
    ++processed;
    if constexpr (kSlabs)
      compositeSlabSample(row, setup, x, iBegin, iEnd, local.samples);
    else
      compositeSample(row, setup, x, iBegin, iEnd, local.samples);
  }
  return processed;
}

// The voxel row a few intermediate rows further down this slice will read as its lower
// corner row, fetched into the cache over the span of this row's runs (neighbouring rows'
// runs nearly coincide). perf put a quarter of the SIMD kernel's time behind the load of that
// row: consecutive slice rows touch a line or two of rows 512 bytes apart, a pattern the
// hardware prefetchers do not follow (docs/performance.md).
constexpr int64_t kPrefetchRows = 3;
[[gnu::always_inline]] inline void prefetchRowAhead(const ClassifiedVolume& classified, int64_t k,
                                                    int64_t j0, const CellRun* runsBegin,
                                                    const CellRun* runsEnd) {
  const int64_t ahead = j0 + 1 + kPrefetchRows;
  if (runsBegin == runsEnd || ahead >= classified.nj()) return;
  const uint16_t* row = classified.row(k, ahead);
  constexpr uint32_t kLine = 64 / sizeof(uint16_t);
  const uint32_t last =
      std::min<uint32_t>((runsEnd - 1)->end + 1, static_cast<uint32_t>(classified.ni() - 1));
  for (uint32_t i = runsBegin->begin & ~(kLine - 1); i <= last; i += kLine)
    __builtin_prefetch(row + i);
}

// Where intermediate row v meets `slice`, as one end of the slabs of slab compositing.
SlabRow::End slabEnd(const Factorization& f, const CompositeOptions& options,
                     const SliceGeometry& slice, double v) {
  SlabRow::End end;
  end.kOriginal = slice.kOriginal;
  end.jf = (v - f.offsetV) * slice.w / f.quality - f.shearJ * slice.kd;
  end.uOrigin = slice.uOrigin;
  end.inverseScale = slice.inverseScale;
  end.g0 = end.gi = 0.0;
  if (options.halfSpace) {
    const glm::dvec4& h = *options.halfSpace;
    const glm::dvec4 origin = f.indexFromPermuted * glm::dvec4(0.0, end.jf, slice.kd, 1.0);
    end.g0 = glm::dot(glm::dvec3(h), glm::dvec3(origin)) + h.w;
    end.gi = glm::dot(glm::dvec3(h), glm::dvec3(f.indexFromPermuted[0]));
  }
  return end;
}

// Where intermediate row v meets the slices around `slice` (null: none there).
SlabRow slabRowFor(const Factorization& f, const CompositeOptions& options,
                   const ClassifiedVolume& classified, const RowsSetup& setup,
                   const SliceGeometry* previous, const SliceGeometry& slice,
                   const SliceGeometry* next, double v) {
  SlabRow slab;
  slab.hasFront = previous != nullptr;
  if (previous) slab.front = slabEnd(f, options, *previous, v);
  slab.back = slabEnd(f, options, slice, v);
  slab.hasNext = next != nullptr;
  if (next) slab.next = slabEnd(f, options, *next, v);
  slab.classified = &classified;
  slab.ni = f.ni;
  slab.nj = f.nj;
  slab.bilinear = setup.bilinear;
  slab.halfSpace = options.halfSpace.has_value();
  slab.nanIndex = setup.nanIndex;
  return slab;
}

// The slab kernel's view of a slice row (slab_kernel.h): the scalar loop's, with the row's
// part of the sample cache.
SlabKernelRow slabKernelRowFor(const ScalarRow& row, const RowsSetup& setup,
                               const SliceGeometry& slice, size_t rowAt) {
  return {row.slab,
          row.out,
          row.links,
          row.rayExponent,
          {setup.slabCache.index + rowAt, setup.slabCache.slice + rowAt},
          static_cast<int32_t>(slice.kd),
          row.slabWeight,
          row.row0,
          row.row1,
          row.fy,
          row.uOrigin,
          row.inverseScale,
          row.iLast};
}

SlabKernelSetup slabKernelSetupOf(const RowsSetup& setup) {
  return {setup.colours,   setup.pre,      setup.sliceSamples, setup.threshold,
          setup.luminance, setup.channels, setup.hue};
}

// The slab kernel's sample cache over the row range's pixels, emptied.
SlabSampleCache emptySlabCache(RowScratch& scratch, int rows, int width) {
  const size_t pixels = static_cast<size_t>(rows) * static_cast<size_t>(width);
  if (scratch.slabSlice.size() < pixels) {
    scratch.slabIndex.resize(pixels);
    scratch.slabSlice.resize(pixels);
  }
  std::fill_n(scratch.slabSlice.begin(), pixels, -1);
  return {scratch.slabIndex.data(), scratch.slabSlice.data()};
}

// Composites intermediate row first + r of one slice: the slice row it meets (voxel rows j0
// and j0 + 1 at height jf), bounded by the near plane, run by run. Returns the run records
// read. `previous`: the slice before it, for pre-integration (null for the first).
template <bool kSlabs>
[[gnu::always_inline]] inline int64_t compositeSliceRow(
    const Factorization& f, const CompositeOptions& options, const ClassifiedVolume& classified,
    const SliceGeometry& slice, const SliceGeometry* previous, const SliceGeometry* next,
    const RayTables& rays, const RowsSetup& setup, int first, int r, IntermediateImage& image,
    CompositeStats& local) {
  const int64_t ni = f.ni, nj = f.nj;
  const int width = f.imageWidth;
  const double v = first + r + 0.5;
  const double jf = (v - f.offsetV) * slice.w / f.quality - f.shearJ * slice.kd;
  if (jf < 0.0 || jf > static_cast<double>(nj - 1)) return 0;
  const int64_t j0 = std::min<int64_t>(static_cast<int64_t>(jf), nj - 2);
  double iLow = -INFINITY, iHigh = INFINITY;
  if (options.halfSpace && !nearPlaneBounds(f, *options.halfSpace, jf, slice.kd, iLow, iHigh))
    return 0;
  ++local.sliceRows;
  const size_t rowAt = static_cast<size_t>(r) * static_cast<size_t>(width);
  ScalarRow row;
  row.out = image.rowData(first + r);
  row.links = rays.nextOpen + static_cast<size_t>(r) * rays.stride;
  row.rayBin = rays.rayBin + rowAt;
  row.rayDelta = rays.rayDelta + rowAt;
  row.rayExponent = rays.rayExponent + rowAt;
  row.row0 = classified.row(slice.kOriginal, j0);
  row.row1 = classified.row(slice.kOriginal, j0 + 1);
  row.fy = static_cast<float>(jf - static_cast<double>(j0));
  row.uOrigin = slice.uOrigin;
  row.inverseScale = slice.inverseScale;
  row.iLast = ni - 2;
  row.sliceWeight = slice.sliceWeight;
  row.unitWeight = slice.unitWeight;
  std::optional<SlabRow> slab;  // slab compositing only: the plain loop pays nothing for it
  if constexpr (kSlabs) {
    row.slabWeight = slice.slabWeight;
    slab = slabRowFor(f, options, classified, setup, previous, slice, next, v);
    row.slab = &*slab;
    if (setup.slabKernel) row.kernel = slabKernelRowFor(row, setup, slice, rowAt);
  }
  SpanRow span{row.out,
               row.links,
               row.rayBin,
               row.rayDelta,
               row.row0,
               row.row1,
               row.fy,
               row.uOrigin,
               row.inverseScale,
               0.0,
               0.0,
               row.iLast,
               setup.colours,
               setup.bins,
               setup.shades,
               setup.threshold,
               setup.grey || setup.luminance,
               setup.luminance,
               setup.hue};
  int64_t visited = 0;
  const CellRun* runsBegin = classified.runsBegin(slice.kOriginal, j0);
  const CellRun* runsEnd = classified.runsEnd(slice.kOriginal, j0);
  prefetchRowAhead(classified, slice.kOriginal, j0, runsBegin, runsEnd);
  for (const CellRun* run = runsBegin; run != runsEnd; ++run) {
    const double iBegin = std::max<double>(run->begin, iLow);
    const double iEnd = std::min<double>(run->end, iHigh);
    if (iBegin > iEnd) continue;
    const int x0 =
        static_cast<int>(std::max<int64_t>(0, ceilToInt(slice.a * iBegin + slice.uOrigin - 0.5)));
    const int x1 = static_cast<int>(
        std::min<int64_t>(width - 1, floorToInt(slice.a * iEnd + slice.uOrigin - 0.5)));
    if (x0 > x1) continue;
    ++local.runsVisited;
    local.pixelsVisited += x1 - x0 + 1;
    const int processed =
        compositeRun<kSlabs>(span, row, setup, slice.useSpans, *run, x0, x1, width, local);
    visited += x1 - x0 + 1;
    local.skippedOpaque += x1 - x0 + 1 - processed;
  }
  local.skippedByRle += std::max<int64_t>(0, slice.footprint - visited);
  return runsEnd - runsBegin;
}

// What every slice row of compositeRows shares that follows from the tables and options
// alone; the caller adds the slab kernel, its cache and the shade table.
RowsSetup rowsSetupOf(const TfTable& table, const OpacityTables& opacity, const PreIntegration* pre,
                      const CompositeOptions& options, bool slabs, const IntermediateImage& image) {
  RowsSetup setup;
  setup.colours = table.entries.data();
  setup.bins = opacity.entries();
  setup.threshold = options.earlyTermination;
  setup.bilinear = options.interpolation == Interpolation::kBilinear;
  setup.pre = pre;
  setup.slabs = slabs;
  setup.sliceSamples = options.sliceSamples;
  setup.nanIndex = table.nanIndex();
  setup.spanKernel = !slabs && options.simd && setup.bilinear ? spanKernel() : nullptr;
  setup.simd = setup.spanKernel != nullptr;
  setup.grey = table.grey;
  setup.luminance = image.layout() == PixelLayout::kLuminanceAlpha;
  setup.channels = image.channels();
  setup.hue = setup.luminance ? table.hueChannel : 0;
  setup.shades = nullptr;
  return setup;
}

}  // namespace

void ShearWarpRenderer::compositeRows(const Factorization& f, const CompositeOptions& options,
                                      IntermediateImage& image, int first, int last,
                                      CompositeStats* stats) const {
  const bool pre = options.classification == Classification::kPreIntegrated;
  const bool slabs = compositesSlabs(options);
  const ClassifiedVolume* classified =
      (slabs ? mSlabAxes : mAxes)[static_cast<size_t>(f.principalAxis)].get();
  SW_CHECK(classified != nullptr);  // prepare(f, options) first
  SW_CHECK(!pre || mPreIntegration != nullptr);
  SW_CHECK_EQ(image.width(), f.imageWidth);
  SW_CHECK_EQ(image.height(), f.imageHeight);
  SW_CHECK(image.layout() == intermediateLayout(options));
  SW_CHECK(first >= 0 && first <= last && last <= f.imageHeight);
  CompositeStats local;
  // A one-sample axis leaves a flat domain (docs/rendering-contract.md): nothing to composite.
  const volume::Dims& dims = mVolume.dims();
  if (dims.x < 2 || dims.y < 2 || dims.z < 2 || f.nk < 1) {
    if (stats) stats->add(local);
    return;
  }
  const int rows = last - first;
  thread_local RowScratch scratch;
  const RayTables rays = fillRayTables(f, mVolume.spacing(), options.opacityCorrection, *mOpacity,
                                       first, rows, scratch);
  RowsSetup setup =
      rowsSetupOf(*mTable, *mOpacity, pre ? mPreIntegration.get() : nullptr, options, slabs, image);
  // The fast slab kernel where the options allow the fast paths; its cache starts empty.
  const SlabKernelSetup kernel = slabKernelSetupOf(setup);
  setup.slabKernel = pre && options.simd ? &kernel : nullptr;
  if (setup.slabKernel) setup.slabCache = emptySlabCache(scratch, rows, f.imageWidth);
  if (!slabs && rays.uniform && rows > 0 && f.imageWidth > 0 && rays.rayBin[0] >= 0 &&
      (setup.luminance || setup.grey))
    setup.shades =
        shadeTableFor(*mTable, setup.hue, setup.bins, rays.rayBin[0], rays.rayDelta[0], scratch);
  int64_t runsRead = 0;
  // Slices outermost, as Lacroute composites: each slice streams through memory once for
  // the whole row range. Every pixel still meets its slices front to back, in the same
  // order and with the same arithmetic, so the image does not depend on the row range.
  // The slab path is its own instantiation, so the plain loop carries none of it (sharing
  // one body cost it 16 % more instructions in callgrind).
  if (slabs) {
    SliceGeometry previous{}, slice = sliceGeometry(f, 0, setup.simd);
    for (int64_t ks = 0; ks < f.nk; ++ks) {
      const SliceGeometry next = sliceGeometry(f, std::min(ks + 1, f.nk - 1), setup.simd);
      for (int r = 0; r < rows; ++r)
        runsRead += compositeSliceRow<true>(
            f, options, *classified, slice, ks > 0 ? &previous : nullptr,
            ks + 1 < f.nk ? &next : nullptr, rays, setup, first, r, image, local);
      previous = slice;
      slice = next;
    }
  } else {
    for (int64_t ks = 0; ks < f.nk; ++ks) {
      const SliceGeometry slice = sliceGeometry(f, ks, setup.simd);
      for (int r = 0; r < rows; ++r)
        runsRead += compositeSliceRow<false>(f, options, *classified, slice, nullptr, nullptr, rays,
                                             setup, first, r, image, local);
    }
  }
  // What the loop loaded from the classified volume: each slice row's two run offsets, its
  // run records, and per sample the corner values it interpolates.
  local.bytesRead =
      local.sliceRows * 2 * static_cast<int64_t>(sizeof(uint64_t)) +
      runsRead * static_cast<int64_t>(sizeof(CellRun)) +
      local.samples * (setup.bilinear ? 4 : 1) * static_cast<int64_t>(sizeof(uint16_t));
  if (stats) stats->add(local);
}

}  // namespace sw::compositor
