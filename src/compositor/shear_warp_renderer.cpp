#include "compositor/shear_warp_renderer.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <vector>

#include "compositor/opacity_math.h"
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

}  // namespace

ShearWarpRenderer::ShearWarpRenderer(const volume::Volume& volume,
                                     const volume::TransferFunction& tf)
    : mVolume(volume), mTable(std::make_unique<TfTable>(tf)) {}

void ShearWarpRenderer::setTransferFunction(const volume::TransferFunction& tf) {
  mTable = std::make_unique<TfTable>(tf);
  for (auto& axis : mAxes) axis.reset();
}

const ClassifiedVolume& ShearWarpRenderer::prepare(const Factorization& f) {
  auto& slot = mAxes[static_cast<size_t>(f.principalAxis)];
  if (!slot) slot = std::make_unique<ClassifiedVolume>(mVolume, *mTable, f.principalAxis);
  return *slot;
}

size_t ShearWarpRenderer::classifiedMemoryBytes() const {
  size_t bytes = 0;
  for (const auto& axis : mAxes)
    if (axis) bytes += axis->memoryBytes();
  return bytes;
}

int ShearWarpRenderer::builtAxes() const {
  return static_cast<int>(
      std::count_if(mAxes.begin(), mAxes.end(), [](const auto& a) { return a != nullptr; }));
}

void ShearWarpRenderer::compositeRows(const Factorization& f, const CompositeOptions& options,
                                      IntermediateImage& image, int first, int last,
                                      CompositeStats* stats) const {
  const ClassifiedVolume* classified = mAxes[static_cast<size_t>(f.principalAxis)].get();
  SW_CHECK(classified != nullptr);
  SW_CHECK_EQ(image.width(), f.imageWidth);
  SW_CHECK_EQ(image.height(), f.imageHeight);
  SW_CHECK(first >= 0 && first <= last && last <= f.imageHeight);
  CompositeStats local;
  const TfTable& table = *mTable;
  const int64_t ni = f.ni, nj = f.nj, nk = f.nk;
  // A one-sample axis leaves a flat domain (CONTRACT.md): nothing to composite.
  const volume::Dims& dims = mVolume.dims();
  if (dims.x < 2 || dims.y < 2 || dims.z < 2 || nk < 1) {
    if (stats) stats->add(local);
    return;
  }
  // Opacity correction: the ray's world distance between slices over d0 = min(s) / m.
  const glm::dvec3& s = mVolume.spacing();
  const int c = f.principalAxis;
  const double si = s[(c + 1) % 3], sj = s[(c + 2) % 3], sk = s[c];
  const double minSpacing = std::min({s.x, s.y, s.z});
  const int width = f.imageWidth;
  const int rows = last - first;
  const size_t stride = static_cast<size_t>(width) + 1;
  // Per pixel of the range: the opacity-correction exponent (constant along a ray) and the
  // opaque-pixel run links (Lacroute): nextOpen leads, through path-compressed links, to the
  // first pixel at or after x that is not yet opaque, so finished pixels cost nothing in
  // later slices; entry `width` of each row is its sentinel.
  std::vector<float> exponent(static_cast<size_t>(rows) * static_cast<size_t>(width));
  std::vector<int> nextOpen(static_cast<size_t>(rows) * stride);
  for (int r = 0; r < rows; ++r) {
    const double v = first + r + 0.5;
    for (int x = 0; x <= width; ++x)
      nextOpen[static_cast<size_t>(r) * stride + static_cast<size_t>(x)] = x;
    for (int x = 0; x < width; ++x) {
      float e = 1.0f;
      if (options.opacityCorrection) {
        const glm::dvec2 step = f.rayStepPerSlice(x + 0.5, v);
        const double di = step.x * si, dj = step.y * sj;
        e = static_cast<float>(std::sqrt(di * di + dj * dj + sk * sk) / minSpacing);
      }
      exponent[static_cast<size_t>(r) * static_cast<size_t>(width) + static_cast<size_t>(x)] = e;
    }
  }
  const float threshold = options.earlyTermination;
  const bool bilinear = options.interpolation == Interpolation::kBilinear;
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
      glm::vec4* out = image.row(first + r);
      int* links = nextOpen.data() + static_cast<size_t>(r) * stride;
      const float* rowExponent =
          exponent.data() + static_cast<size_t>(r) * static_cast<size_t>(width);
      const auto findOpen = [links](int x) {
        int root = x;
        while (links[root] != root) root = links[root];
        while (links[x] != root) {
          const int next = links[x];
          links[x] = root;
          x = next;
        }
        return root;
      };
      int64_t visited = 0;
      for (const CellRun* run = classified->runsBegin(kOriginal, j0);
           run != classified->runsEnd(kOriginal, j0); ++run) {
        const double iBegin = std::max<double>(run->begin, iLow);
        const double iEnd = std::min<double>(run->end, iHigh);
        if (iBegin > iEnd) continue;
        const int x0 =
            static_cast<int>(std::max<int64_t>(0, ceilToInt(a * iBegin + uOrigin - 0.5)));
        const int x1 =
            static_cast<int>(std::min<int64_t>(width - 1, floorToInt(a * iEnd + uOrigin - 0.5)));
        if (x0 > x1) continue;
        int processed = 0;
        for (int x = findOpen(x0); x <= x1; x = findOpen(x + 1)) {
          ++processed;
          glm::vec4& pixel = out[x];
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
          const float alpha = opacityFromLogTransparency(rowExponent[x] * sliceWeight * logT);
          const float weight = (1.0f - pixel.a) * alpha;
          pixel.r += weight * entry.red;
          pixel.g += weight * entry.green;
          pixel.b += weight * entry.blue;
          pixel.a += weight;
          if (pixel.a >= threshold) links[x] = x + 1;
        }
        visited += x1 - x0 + 1;
        local.skippedOpaque += x1 - x0 + 1 - processed;
      }
      local.skippedByRle += std::max<int64_t>(0, footprint - visited);
    }
  }
  if (stats) stats->add(local);
}

namespace {

// Bilinear sample of the intermediate image at continuous position (u, v), pixel centres at
// +0.5, zero outside. Positions a whole pixel outside return early.
glm::vec4 sampleIntermediate(const IntermediateImage& image, double u, double v) {
  const double gx = u - 0.5, gy = v - 0.5;
  const int w = image.width(), h = image.height();
  if (!(gx > -1.0 && gy > -1.0 && gx < w && gy < h)) return glm::vec4(0.0f);
  // gx, gy > -1 here, so truncating gx + 1 floors without a libm call (x86-64's baseline
  // has no rounding instruction).
  const int x0 = static_cast<int>(gx + 1.0) - 1, y0 = static_cast<int>(gy + 1.0) - 1;
  const float tx = static_cast<float>(gx - x0), ty = static_cast<float>(gy - y0);
  glm::vec4 c00(0.0f), c10(0.0f), c01(0.0f), c11(0.0f);
  if (x0 >= 0 && y0 >= 0 && x0 + 1 < w && y0 + 1 < h) {
    const glm::vec4* r0 = image.row(y0) + x0;
    const glm::vec4* r1 = image.row(y0 + 1) + x0;
    c00 = r0[0];
    c10 = r0[1];
    c01 = r1[0];
    c11 = r1[1];
  } else {
    const auto texel = [&](int x, int y) {
      return (x < 0 || y < 0 || x >= w || y >= h) ? glm::vec4(0.0f) : image.at(x, y);
    };
    c00 = texel(x0, y0);
    c10 = texel(x0 + 1, y0);
    c01 = texel(x0, y0 + 1);
    c11 = texel(x0 + 1, y0 + 1);
  }
  const glm::vec4 top = c00 + tx * (c10 - c00);
  const glm::vec4 bottom = c01 + tx * (c11 - c01);
  return top + ty * (bottom - top);
}

// Warps every pixel of `out` whose part (by choosePart) has an image; the homogeneous
// intermediate position advances by one column of the inverse warp per pixel.
// Screen pixels [x0, x1) x [y0, y1) that can see an intermediate image: its four corners
// warped to the screen (the warp is projective, so the image of the rectangle is the convex
// quadrilateral of the corners), or the whole screen if a corner maps behind the eye.
PixelWindow screenBounds(const Factorization& f, const IntermediateImage& image, int width,
                         int height) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int corner = 0; corner < 4; ++corner) {
    const double u = (corner & 1) ? image.width() : 0.0, v = (corner & 2) ? image.height() : 0.0;
    const glm::dvec3 h = f.screenFromIntermediate * glm::dvec3(u, v, 1.0);
    if (!(h.z > 0.0)) return {0, 0, width, height};
    x0 = std::min(x0, h.x / h.z);
    x1 = std::max(x1, h.x / h.z);
    y0 = std::min(y0, h.y / h.z);
    y1 = std::max(y1, h.y / h.z);
  }
  const auto clampTo = [](double value, int limit) {
    return static_cast<int>(std::clamp(value, 0.0, static_cast<double>(limit)));
  };
  // One pixel of slack on each side covers the bilinear filter's reach.
  return {clampTo(std::floor(x0) - 1.0, width), clampTo(std::floor(y0) - 1.0, height),
          clampTo(std::ceil(x1) + 1.0, width), clampTo(std::ceil(y1) + 1.0, height)};
}

// Warps every pixel of `out`: pixels outside the union of the parts' screen bounds are
// background; inside, each pixel samples the part choosePart names (-1: none).
template <class ChoosePart>
void warpRows(const std::vector<glm::dmat3>& intermediateFromScreen,
              const std::vector<const IntermediateImage*>& images, const PixelWindow& bounds,
              Image& out, const glm::vec3& background, ChoosePart choosePart) {
  const glm::vec4 empty(background, 0.0f);
  for (int py = 0; py < out.height(); ++py) {
    glm::vec4* row = &out.at(0, py);
    if (py < bounds.y0 || py >= bounds.y1) {
      std::fill(row, row + out.width(), empty);
      continue;
    }
    std::fill(row, row + bounds.x0, empty);
    std::fill(row + bounds.x1, row + out.width(), empty);
    for (int px = bounds.x0; px < bounds.x1; ++px) {
      const int part = choosePart(px, py);
      if (part < 0) {
        row[px] = empty;
        continue;
      }
      const glm::dmat3& m = intermediateFromScreen[static_cast<size_t>(part)];
      const glm::dvec3 h = m[0] * (px + 0.5) + m[1] * (py + 0.5) + m[2];
      if (!(h.z > 0.0)) {
        row[px] = empty;
        continue;
      }
      const double inverseW = 1.0 / h.z;
      const glm::vec4 sample =
          sampleIntermediate(*images[static_cast<size_t>(part)], h.x * inverseW, h.y * inverseW);
      row[px] = sample.a > 0.0f
                    ? glm::vec4(glm::vec3(sample) + (1.0f - sample.a) * background, sample.a)
                    : empty;
    }
  }
}

}  // namespace

Image warpToScreen(const Factorization& f, const IntermediateImage& image, int width, int height,
                   const glm::dvec3& background) {
  Image out(width, height);
  warpRows({glm::inverse(f.screenFromIntermediate)}, {&image},
           screenBounds(f, image, width, height), out, glm::vec3(background),
           [](int, int) { return 0; });
  return out;
}

Image warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                       int width, int height, const glm::dvec3& background) {
  Image out(width, height);
  warpPlanToScreen(plan, images, background, out);
  return out;
}

void warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                      const glm::dvec3& background, Image& out) {
  SW_CHECK_EQ(images.size(), plan.parts.size());
  const int width = out.width(), height = out.height();
  std::vector<glm::dmat3> intermediateFromScreen;
  std::vector<const IntermediateImage*> pointers;
  PixelWindow bounds{width, height, 0, 0};
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    intermediateFromScreen.push_back(glm::inverse(plan.parts[p].screenFromIntermediate));
    pointers.push_back(&images[p]);
    const PixelWindow b = screenBounds(plan.parts[p], images[p], width, height);
    bounds = {std::min(bounds.x0, b.x0), std::min(bounds.y0, b.y0), std::max(bounds.x1, b.x1),
              std::max(bounds.y1, b.y1)};
  }
  if (bounds.empty()) bounds = {0, 0, 0, 0};
  if (plan.parts.size() == 1) {
    warpRows(intermediateFromScreen, pointers, bounds, out, glm::vec3(background),
             [](int, int) { return 0; });
  } else {
    warpRows(intermediateFromScreen, pointers, bounds, out, glm::vec3(background),
             [&](int px, int py) { return plan.partForScreen(px + 0.5, py + 0.5, width, height); });
  }
}

}  // namespace sw::compositor
