#include "compositor/shear_warp_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/check.h"

namespace sw::compositor {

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
  return static_cast<int>(std::count_if(mAxes.begin(), mAxes.end(), [](const auto& a) { return a != nullptr; }));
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
  std::vector<float> exponent(static_cast<size_t>(width));
  // Opaque-pixel skipping (Lacroute's run links): nextOpen[x] leads, through path-compressed
  // links, to the first pixel at or after x that is not yet opaque, so finished pixels cost
  // nothing in later slices. nextOpen[width] is the sentinel.
  std::vector<int> nextOpen(static_cast<size_t>(width) + 1);
  const auto findOpen = [&nextOpen](int x) {
    int root = x;
    while (nextOpen[static_cast<size_t>(root)] != root) root = nextOpen[static_cast<size_t>(root)];
    while (nextOpen[static_cast<size_t>(x)] != root) {
      const int next = nextOpen[static_cast<size_t>(x)];
      nextOpen[static_cast<size_t>(x)] = root;
      x = next;
    }
    return root;
  };
  const float threshold = options.earlyTermination;
  const bool bilinear = options.interpolation == Interpolation::kBilinear;
  const double q = f.quality;

  for (int y = first; y < last; ++y) {
    glm::vec4* out = image.row(y);
    for (int x = 0; x <= width; ++x) nextOpen[static_cast<size_t>(x)] = x;
    const double v = y + 0.5;
    for (int x = 0; x < width; ++x) {
      if (!options.opacityCorrection) {
        exponent[static_cast<size_t>(x)] = 1.0f;
        continue;
      }
      const glm::dvec2 step = f.rayStepPerSlice(x + 0.5, v);
      const double di = step.x * si, dj = step.y * sj;
      exponent[static_cast<size_t>(x)] =
          static_cast<float>(std::sqrt(di * di + dj * dj + sk * sk) / minSpacing);
    }
    for (int64_t ks = 0; ks < nk; ++ks) {
      const double kd = static_cast<double>(ks);
      const double w = 1.0 + f.shearW * kd;
      const double jf = (v - f.offsetV) * w / q - f.shearJ * kd;
      if (jf < 0.0 || jf > static_cast<double>(nj - 1)) continue;
      const int64_t j0 = std::min<int64_t>(static_cast<int64_t>(jf), nj - 2);
      const float fy = static_cast<float>(jf - static_cast<double>(j0));
      const int64_t kOriginal = f.reversed ? f.sliceBase - ks : f.sliceBase + ks;
      const uint16_t* row0 = classified->row(kOriginal, j0);
      const uint16_t* row1 = classified->row(kOriginal, j0 + 1);
      // The domain length this slice stands for, in slices: half the gap to each neighbour,
      // none beyond the domain's last slice, and the lead-in from the eye for slice 0.
      const float sliceWeight = static_cast<float>((ks == 0 ? f.leadIn : 0.5) + (ks == nk - 1 ? 0.0 : 0.5));
      const double a = q / w;
      const double uOrigin = a * f.shearI * kd + f.offsetU;  // u of i = 0
      // Footprint of the whole slice row, for the RLE statistics.
      const int64_t footprint =
          std::max<int64_t>(0, static_cast<int64_t>(std::floor(a * static_cast<double>(ni - 1) + uOrigin - 0.5)) -
                                   static_cast<int64_t>(std::ceil(uOrigin - 0.5)) + 1);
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
      int64_t visited = 0;
      for (const CellRun* run = classified->runsBegin(kOriginal, j0);
           run != classified->runsEnd(kOriginal, j0); ++run) {
        const double iBegin = std::max<double>(run->begin, iLow);
        const double iEnd = std::min<double>(run->end, iHigh);
        if (iBegin > iEnd) continue;
        const int x0 = std::max(0, static_cast<int>(std::ceil(a * iBegin + uOrigin - 0.5)));
        const int x1 = std::min(width - 1, static_cast<int>(std::floor(a * iEnd + uOrigin - 0.5)));
        if (x0 > x1) continue;
        int processed = 0;
        for (int x = findOpen(x0); x <= x1; x = findOpen(x + 1)) {
          ++processed;
          glm::vec4& pixel = out[x];
          const double iFloat = std::clamp((x + 0.5 - uOrigin) / a, static_cast<double>(run->begin),
                                           static_cast<double>(run->end));
          const int64_t i0 = std::min<int64_t>(static_cast<int64_t>(iFloat), ni - 2);
          const float fx = static_cast<float>(iFloat - static_cast<double>(i0));
          uint16_t index;
          if (bilinear) {
            const float top = static_cast<float>(row0[i0]) +
                              fx * (static_cast<float>(row0[i0 + 1]) - static_cast<float>(row0[i0]));
            const float bottom = static_cast<float>(row1[i0]) +
                                 fx * (static_cast<float>(row1[i0 + 1]) - static_cast<float>(row1[i0]));
            index = static_cast<uint16_t>(top + fy * (bottom - top) + 0.5f);
          } else {
            const int64_t ix = fx < 0.5f ? i0 : i0 + 1;
            index = (fy < 0.5f ? row0 : row1)[ix];
          }
          ++local.samples;
          const float logT = table.logTransparency[index];
          if (logT == 0.0f) continue;
          const float alpha =
              -std::expm1(exponent[static_cast<size_t>(x)] * sliceWeight * logT);
          const float weight = (1.0f - pixel.a) * alpha;
          pixel.r += weight * table.red[index];
          pixel.g += weight * table.green[index];
          pixel.b += weight * table.blue[index];
          pixel.a += weight;
          if (pixel.a >= threshold) nextOpen[static_cast<size_t>(x)] = x + 1;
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

glm::vec4 sampleWarped(const glm::dmat3& intermediateFromScreen, const IntermediateImage& image,
                       int px, int py) {
      const glm::dvec3 h = intermediateFromScreen * glm::dvec3(px + 0.5, py + 0.5, 1.0);
      glm::vec4 sample(0.0f);
      if (h.z > 0.0) {
        // Pixel centres sit at +0.5: shift to the sample grid, then bilinear with zero outside.
        const double gx = h.x / h.z - 0.5, gy = h.y / h.z - 0.5;
        if (gx > -1.0 && gy > -1.0 && gx < image.width() && gy < image.height()) {
          const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
          const float tx = static_cast<float>(gx - x0), ty = static_cast<float>(gy - y0);
          const auto texel = [&](int x, int y) {
            return (x < 0 || y < 0 || x >= image.width() || y >= image.height()) ? glm::vec4(0.0f)
                                                                                : image.at(x, y);
          };
          const glm::vec4 top = texel(x0, y0) + tx * (texel(x0 + 1, y0) - texel(x0, y0));
          const glm::vec4 bottom = texel(x0, y0 + 1) + tx * (texel(x0 + 1, y0 + 1) - texel(x0, y0 + 1));
          sample = top + ty * (bottom - top);
        }
      }
      return sample;
}

}  // namespace

Image warpToScreen(const Factorization& f, const IntermediateImage& image, int width, int height,
                   const glm::dvec3& background) {
  Image out(width, height);
  const glm::dmat3 intermediateFromScreen = glm::inverse(f.screenFromIntermediate);
  const glm::vec3 bg(background);
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const glm::vec4 sample = sampleWarped(intermediateFromScreen, image, px, py);
      out.at(px, py) = glm::vec4(glm::vec3(sample) + (1.0f - sample.a) * bg, sample.a);
    }
  }
  return out;
}

Image warpPlanToScreen(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                       int width, int height, const glm::dvec3& background) {
  SW_CHECK_EQ(images.size(), plan.parts.size());
  Image out(width, height);
  std::vector<glm::dmat3> intermediateFromScreen;
  for (const Factorization& f : plan.parts) intermediateFromScreen.push_back(glm::inverse(f.screenFromIntermediate));
  const glm::vec3 bg(background);
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      const int part = plan.partForScreen(px + 0.5, py + 0.5, width, height);
      glm::vec4 sample(0.0f);
      if (part >= 0)
        sample = sampleWarped(intermediateFromScreen[static_cast<size_t>(part)],
                              images[static_cast<size_t>(part)], px, py);
      out.at(px, py) = glm::vec4(glm::vec3(sample) + (1.0f - sample.a) * bg, sample.a);
    }
  }
  return out;
}

}  // namespace sw::compositor
