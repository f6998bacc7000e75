#include "compositor/shear_warp_renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <vector>

#include "compositor/opacity_math.h"
#include "compositor/opacity_tables.h"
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

const ClassifiedVolume& ShearWarpRenderer::prepare(const Factorization& f) {
  auto& slot = mAxes[static_cast<size_t>(f.principalAxis)];
  if (!slot) slot = std::make_unique<ClassifiedVolume>(mVolume, *mTable, f.principalAxis);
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
  size_t bytes = mOpacity->memoryBytes();
  for (const auto& axis : mAxes)
    if (axis) bytes += axis->memoryBytes();
  return bytes;
}

int ShearWarpRenderer::builtAxes() const {
  return static_cast<int>(
      std::count_if(mAxes.begin(), mAxes.end(), [](const auto& a) { return a != nullptr; }));
}

PixelLayout ShearWarpRenderer::intermediateLayout(const CompositeOptions& options) const {
  return options.luminance && mTable->oneHue ? PixelLayout::kLuminanceAlpha : PixelLayout::kRgba;
}

glm::vec3 ShearWarpRenderer::intermediateTint(const CompositeOptions& options) const {
  return intermediateLayout(options) == PixelLayout::kLuminanceAlpha ? mTable->tint
                                                                     : glm::vec3(1.0f);
}

void ShearWarpRenderer::compositeRows(const Factorization& f, const CompositeOptions& options,
                                      IntermediateImage& image, int first, int last,
                                      CompositeStats* stats) const {
  const ClassifiedVolume* classified = mAxes[static_cast<size_t>(f.principalAxis)].get();
  SW_CHECK(classified != nullptr);
  SW_CHECK_EQ(image.width(), f.imageWidth);
  SW_CHECK_EQ(image.height(), f.imageHeight);
  SW_CHECK(image.layout() == intermediateLayout(options));
  SW_CHECK(first >= 0 && first <= last && last <= f.imageHeight);
  CompositeStats local;
  const TfTable& table = *mTable;
  const int64_t ni = f.ni, nj = f.nj, nk = f.nk;
  // A one-sample axis leaves a flat domain (docs/rendering-contract.md): nothing to composite.
  const volume::Dims& dims = mVolume.dims();
  if (dims.x < 2 || dims.y < 2 || dims.z < 2 || nk < 1) {
    if (stats) stats->add(local);
    return;
  }
  const glm::dvec3& s = mVolume.spacing();
  const int width = f.imageWidth;
  const int rows = last - first;
  const size_t stride = static_cast<size_t>(width) + 1;
  // Per pixel of the range: its ray's opacity correction (constant along a ray: the ray's
  // world distance between slices over d0 = min(s) / m, its bin table and offset from the
  // bin's centre, opacity_tables.h) and the opaque-pixel run links (Lacroute): nextOpen
  // leads, through path-compressed links, to the first pixel at or after x that is not yet
  // opaque, so finished pixels cost nothing in later slices; entry `width` of each row is
  // its sentinel.
  // Scratch kept per thread across calls: every element is written below before it is read,
  // so growing the vectors is the only cost (no allocation or zeroing per call).
  thread_local RowScratch scratch;
  const size_t pixels = static_cast<size_t>(rows) * static_cast<size_t>(width);
  scratch.reserve(pixels, static_cast<size_t>(rows) * stride, static_cast<size_t>(width));
  int32_t* rayBin = scratch.rayBin.data();    // offset of the ray's bin table, -1: exponential
  float* rayDelta = scratch.rayDelta.data();  // e / c_b - 1
  float* rayExponent = scratch.rayExponent.data();
  int* nextOpen = scratch.nextOpen.data();
  // The ray step's i component depends on u alone and its j component on v alone, so the
  // squared terms are tabulated per column and per row; the sum and the rounding are those
  // of rayLengthExponent, term for term, so both give the same float.
  const RayLengthTerms terms(f, s);
  double* columnTerm = scratch.columnTerm.data();
  for (int x = 0; x < width; ++x) columnTerm[x] = terms.column(x + 0.5);
  int lastBin = -1;
  int32_t lastOffset = -1;
  for (int r = 0; r < rows; ++r) {
    const double rowTerm = terms.row(first + r + 0.5);
    for (int x = 0; x <= width; ++x)
      nextOpen[static_cast<size_t>(r) * stride + static_cast<size_t>(x)] = x;
    for (int x = 0; x < width; ++x) {
      const float e = options.opacityCorrection ? terms.exponent(columnTerm[x], rowTerm) : 1.0f;
      const int b = OpacityTables::binOf(e);
      if (b != lastBin) {
        lastBin = b;
        lastOffset = mOpacity->offsetOf(b);
      }
      const size_t at =
          static_cast<size_t>(r) * static_cast<size_t>(width) + static_cast<size_t>(x);
      rayBin[at] = lastOffset;
      rayDelta[at] = e / OpacityTables::centreOf(b) - 1.0f;
      rayExponent[at] = e;
    }
  }
  const float threshold = options.earlyTermination;
  const bool bilinear = options.interpolation == Interpolation::kBilinear;
  int64_t runsRead = 0;
  const bool simd = options.simd && bilinear && spanKernelAvailable();
  const bool grey = table.grey;
  // Luminance-alpha: one float of intensity (the entry's colour in the hue channel, which
  // for a grey table is red) and alpha per pixel, accumulated exactly as RGBA accumulates
  // that channel.
  const bool luminance = image.layout() == PixelLayout::kLuminanceAlpha;
  const int channels = image.channels();
  const int hue = luminance ? table.hueChannel : 0;
  const double q = f.quality;

  // Slices outermost, as Lacroute composites: each slice streams through memory once for
  // the whole row range. Every pixel still meets its slices front to back, in the same
  // order and with the same arithmetic, so the image does not depend on the row range.
  for (int64_t ks = 0; ks < nk; ++ks) {
    const double kd = static_cast<double>(ks);
    const double w = 1.0 + f.shearW * kd;
    const int64_t kOriginal = f.reversed ? f.sliceBase - ks : f.sliceBase + ks;
    // The domain length this slice stands for, in slices: half the gap to each neighbour,
    // none beyond the domain's last slice, and the lead-in from the eye for slice 0.
    const float sliceWeight =
        static_cast<float>((ks == 0 ? f.leadIn : 0.5) + (ks == nk - 1 ? 0.0 : 0.5));
    // Interior slices weigh exactly 1: their opacity comes from the bin tables.
    const bool unitWeight = sliceWeight == 1.0f;
    const bool useSpans = simd && unitWeight;
    const double a = q / w;
    const double uOrigin = a * f.shearI * kd + f.offsetU;  // u of i = 0
    const double inverseScale = w / q;                     // voxels per pixel: 1 / a
    // Footprint of the whole slice row inside this image, for the RLE statistics.
    const int64_t footprint = std::max<int64_t>(
        0,
        std::min<int64_t>(width - 1, floorToInt(a * static_cast<double>(ni - 1) + uOrigin - 0.5)) -
            std::max<int64_t>(0, ceilToInt(uOrigin - 0.5)) + 1);
    for (int r = 0; r < rows; ++r) {
      const double v = first + r + 0.5;
      const double jf = (v - f.offsetV) * w / q - f.shearJ * kd;
      if (jf < 0.0 || jf > static_cast<double>(nj - 1)) continue;
      const int64_t j0 = std::min<int64_t>(static_cast<int64_t>(jf), nj - 2);
      const float fy = static_cast<float>(jf - static_cast<double>(j0));
      const uint16_t* row0 = classified->row(kOriginal, j0);
      const uint16_t* row1 = classified->row(kOriginal, j0 + 1);
      // The near plane, restricted to this slice row, is a bound on i: g0 + gi i >= 0.
      double iLow = -INFINITY, iHigh = INFINITY;
      if (options.halfSpace) {
        const glm::dvec4 n = *options.halfSpace;
        const glm::dvec4 origin = f.indexFromPermuted * glm::dvec4(0.0, jf, kd, 1.0);
        const double g0 = glm::dot(glm::dvec3(n), glm::dvec3(origin)) + n.w;
        const double gi = glm::dot(glm::dvec3(n), glm::dvec3(f.indexFromPermuted[0]));
        if (gi > 0.0) {
          iLow = -g0 / gi;
        } else if (gi < 0.0) {
          iHigh = -g0 / gi;
        } else if (g0 < 0.0) {
          continue;
        }
      }
      ++local.sliceRows;
      float* out = image.rowData(first + r);
      int* links = nextOpen + static_cast<size_t>(r) * stride;
      const size_t rowAt = static_cast<size_t>(r) * static_cast<size_t>(width);
      const float* rowExponent = rayExponent + rowAt;
      SpanRow span{out,
                   links,
                   rayBin + rowAt,
                   rayDelta + rowAt,
                   row0,
                   row1,
                   fy,
                   uOrigin,
                   inverseScale,
                   0.0,
                   0.0,
                   ni - 2,
                   table.entries.data(),
                   mOpacity->entries(),
                   threshold,
                   grey || luminance,
                   luminance,
                   hue};
      const auto findOpen = [links](int x) { return firstOpenAtOrAfter(links, x); };
      int64_t visited = 0;
      const CellRun* runsEnd = classified->runsEnd(kOriginal, j0);
      runsRead += runsEnd - classified->runsBegin(kOriginal, j0);
      for (const CellRun* run = classified->runsBegin(kOriginal, j0); run != runsEnd; ++run) {
        const double iBegin = std::max<double>(run->begin, iLow);
        const double iEnd = std::min<double>(run->end, iHigh);
        if (iBegin > iEnd) continue;
        const int x0 =
            static_cast<int>(std::max<int64_t>(0, ceilToInt(a * iBegin + uOrigin - 0.5)));
        const int x1 =
            static_cast<int>(std::min<int64_t>(width - 1, floorToInt(a * iEnd + uOrigin - 0.5)));
        if (x0 > x1) continue;
        ++local.runsVisited;
        local.pixelsVisited += x1 - x0 + 1;
        int processed = 0;
        span.iBegin = run->begin;
        span.iEnd = run->end;
        for (int x = findOpen(x0); x <= x1; x = findOpen(x + 1)) {
          if (useSpans) {
            int64_t taken = 0;
            x = compositeSpans(span, x, x1, width, taken);
            processed += static_cast<int>(taken);
            local.samples += taken;
            local.spanSamples += taken;
            if (x > x1) break;
          }
          ++processed;
          float* pixel = out + static_cast<size_t>(x) * static_cast<size_t>(channels);
          float& pixelAlpha = pixel[channels - 1];
          const double iFloat =
              std::clamp((x + 0.5 - uOrigin) * inverseScale, static_cast<double>(run->begin),
                         static_cast<double>(run->end));
          const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(iFloat), ni - 2);
          const float fx = static_cast<float>(iFloat - static_cast<double>(i0));
          uint16_t index;
          if (bilinear) {
            const float top =
                static_cast<float>(row0[i0]) +
                fx * (static_cast<float>(row0[i0 + 1]) - static_cast<float>(row0[i0]));
            const float bottom =
                static_cast<float>(row1[i0]) +
                fx * (static_cast<float>(row1[i0 + 1]) - static_cast<float>(row1[i0]));
            index = static_cast<uint16_t>(top + fy * (bottom - top) + 0.5f);
          } else {
            const int64_t ix = fx < 0.5f ? i0 : i0 + 1;
            index = (fy < 0.5f ? row0 : row1)[ix];
          }
          ++local.samples;
          const TfEntry& entry = table.entries[index];
          const float logT = entry.logTransparency;
          if (logT == 0.0f) continue;
          const int32_t bin = span.rayBin[x];
          const float alpha =
              unitWeight && bin >= 0
                  ? 1.0f - transparencyFromBin(span.bins[bin + index], span.rayDelta[x])
                  : opacityFromLogTransparency(rowExponent[x] * sliceWeight * logT);
          const float weight = (1.0f - pixelAlpha) * alpha;
          if (luminance) {
            pixel[0] += weight * (hue == 0 ? entry.red : hue == 1 ? entry.green : entry.blue);
          } else {
            pixel[0] += weight * entry.red;
            pixel[1] += weight * entry.green;
            pixel[2] += weight * entry.blue;
          }
          pixelAlpha += weight;
          if (pixelAlpha >= threshold) links[x] = x + 1;
        }
        visited += x1 - x0 + 1;
        local.skippedOpaque += x1 - x0 + 1 - processed;
      }
      local.skippedByRle += std::max<int64_t>(0, footprint - visited);
    }
  }
  // What the loop loaded from the classified volume: each slice row's two run offsets, its
  // run records, and per sample the corner values it interpolates.
  local.bytesRead = local.sliceRows * 2 * static_cast<int64_t>(sizeof(uint64_t)) +
                    runsRead * static_cast<int64_t>(sizeof(CellRun)) +
                    local.samples * (bilinear ? 4 : 1) * static_cast<int64_t>(sizeof(uint16_t));
  if (stats) stats->add(local);
}

}  // namespace sw::compositor
