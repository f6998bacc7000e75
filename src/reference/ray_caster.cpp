#include "reference/ray_caster.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "core/error.h"
#include "reference/reference_camera.h"

namespace sw::reference {

namespace {

using volume::Volume;

constexpr double kTransmittanceFloor = 1.0 / 16777216.0;  // 2^-24

// The volume seen in voxel-index coordinates: voxel (i, j, k) has its centre at index
// (i, j, k); the domain is [0, n-1] per axis. World p maps to index (p m + E/2) / s - 1/2.
struct IndexFrame {
  glm::dvec3 scale;   // index units per world unit, per axis: m / s
  glm::dvec3 offset;  // index of the world origin: E / (2 s) - 1/2
  glm::dvec3 upper;   // n - 1
};

IndexFrame indexFrame(const Volume& volume) {
  const double m = 1.0 / volume.worldScale();
  const glm::dvec3 s = volume.spacing();
  const glm::dvec3 n(static_cast<double>(volume.dims().x), static_cast<double>(volume.dims().y),
                     static_cast<double>(volume.dims().z));
  return {glm::dvec3(m) / s, volume.extent() / (2.0 * s) - 0.5, n - 1.0};
}

// Trilinear interpolation of the normalised scalar at index position p inside the domain.
template <class T>
class Sampler {
 public:
  explicit Sampler(const Volume& volume)
      : mData(volume.samples<T>()),
        mNx(volume.dims().x),
        mNy(volume.dims().y),
        mNz(volume.dims().z),
        mVolume(volume) {
    if constexpr (std::is_same_v<T, uint8_t>) mScale = 1.0 / 255.0;
    if constexpr (std::is_same_v<T, uint16_t>) mScale = 1.0 / 65535.0;
  }

  double operator()(const glm::dvec3& p) const {
    int64_t i0, j0, k0;
    double fx, fy, fz;
    split(p.x, mNx, i0, fx);
    split(p.y, mNy, j0, fy);
    split(p.z, mNz, k0, fz);
    const int64_t di = mNx > 1 ? 1 : 0;
    const int64_t dj = mNy > 1 ? mNx : 0;
    const int64_t dk = mNz > 1 ? mNx * mNy : 0;
    const int64_t base = i0 + mNx * (j0 + mNy * k0);
    const double c000 = value(base), c100 = value(base + di);
    const double c010 = value(base + dj), c110 = value(base + di + dj);
    const double c001 = value(base + dk), c101 = value(base + di + dk);
    const double c011 = value(base + dj + dk), c111 = value(base + di + dj + dk);
    const double c00 = c000 + fx * (c100 - c000), c10 = c010 + fx * (c110 - c010);
    const double c01 = c001 + fx * (c101 - c001), c11 = c011 + fx * (c111 - c011);
    const double c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);  // NaN if any corner was NaN: that sample is transparent
  }

 private:
  static void split(double x, int64_t n, int64_t& cell, double& fraction) {
    if (n == 1) {
      cell = 0;
      fraction = 0.0;
      return;
    }
    const double clamped = std::clamp(x, 0.0, static_cast<double>(n - 1));
    cell = std::min(static_cast<int64_t>(clamped), n - 2);
    fraction = clamped - static_cast<double>(cell);
  }
  double value(int64_t index) const {
    if constexpr (std::is_same_v<T, float>) return mVolume.normalized(index);
    return static_cast<double>(mData[index]) * mScale;
  }

  const T* mData;
  int64_t mNx, mNy, mNz;
  const Volume& mVolume;
  double mScale = 1.0;
};

struct RayResult {
  glm::dvec3 color{0.0};  // associated colour C
  double transmittance = 1.0;
  bool terminatedEarly = false;
};

struct Segment {
  glm::dvec3 entryIndex;      // index-space point at t0
  glm::dvec3 directionIndex;  // index-space change per world unit of t
  double length = 0.0;        // world units
};

// Slab clipping in index space; t is a world distance along the unit ray.
bool clip(const Ray& ray, const IndexFrame& frame, Segment& segment) {
  const glm::dvec3 o = ray.origin * frame.scale + frame.offset;
  const glm::dvec3 d = ray.direction * frame.scale;
  double t0 = ray.tMin;
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < 0.0 || o[a] > frame.upper[a]) return false;
      continue;
    }
    double near = (0.0 - o[a]) / d[a];
    double far = (frame.upper[a] - o[a]) / d[a];
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
  }
  if (!(t1 > t0)) return false;
  segment = {o + t0 * d, d, t1 - t0};
  return true;
}

template <class T>
RayResult integrate(const Segment& segment, double step, double d0, const Sampler<T>& sample,
                    const volume::TransferFunction& tf, int64_t& samples) {
  RayResult result;
  const double count = std::ceil(segment.length / step);
  const int64_t n = std::max<int64_t>(1, static_cast<int64_t>(count));
  const double d = segment.length / static_cast<double>(n);
  const double exponent = d / d0;  // opacity correction 1 - (1 - a)^(d / d0)
  for (int64_t k = 0; k < n; ++k) {
    const double t = (static_cast<double>(k) + 0.5) * d;
    const double v = sample(segment.entryIndex + t * segment.directionIndex);
    ++samples;
    if (std::isnan(v)) continue;
    const glm::dvec4 rgba = tf.evaluate(v);
    if (rgba.a <= 0.0) continue;
    const double alpha = rgba.a >= 1.0 ? 1.0 : -std::expm1(exponent * std::log1p(-rgba.a));
    result.color += result.transmittance * alpha * glm::dvec3(rgba);
    result.transmittance *= 1.0 - alpha;
    if (result.transmittance < kTransmittanceFloor) {
      result.terminatedEarly = k + 1 < n;
      break;
    }
  }
  return result;
}

glm::vec4 pixelOf(const RayResult& r, const glm::dvec3& background) {
  const glm::dvec3 rgb = r.color + r.transmittance * background;
  return glm::vec4(glm::dvec3(rgb), 1.0 - r.transmittance);
}

bool same8Bit(const glm::vec4& a, const glm::vec4& b) {
  for (int c = 0; c < 4; ++c)
    if (quantize8(static_cast<double>(a[c])) != quantize8(static_cast<double>(b[c]))) return false;
  return true;
}

template <class T>
Image render(const Volume& volume, const volume::TransferFunction& tf, const CameraSpec& camera,
             int width, int height, const RayCastOptions& options, RayCastStats& total) {
  const ReferenceCamera rays(camera, width, height);
  const IndexFrame frame = indexFrame(volume);
  const Sampler<T> sampler(volume);
  const glm::dvec3 s = volume.spacing();
  const double d0 = std::min({s.x, s.y, s.z}) * volume.worldScale();
  const glm::vec4 backgroundPixel(glm::dvec3(options.background), 0.0f);
  Image image(width, height);
  const bool automatic = options.step == 0.0;

  std::atomic<int> nextRow{0};
  std::mutex statsMutex;
  const auto worker = [&] {
    RayCastStats local;
    for (int y = nextRow++; y < height; y = nextRow++) {
      for (int x = 0; x < width; ++x) {
        Segment segment;
        if (!clip(rays.ray(x, y), frame, segment)) {
          image.at(x, y) = backgroundPixel;
          continue;
        }
        ++local.rays;
        if (!automatic) {
          const RayResult r = integrate(segment, options.step * d0, d0, sampler, tf, local.samples);
          local.terminatedEarly += r.terminatedEarly;
          image.at(x, y) = pixelOf(r, options.background);
          local.finestStepUsed = options.step;
          continue;
        }
        double step = kAutoFirstStep;
        RayResult coarse = integrate(segment, step * d0, d0, sampler, tf, local.samples);
        while (true) {
          const RayResult fine =
              integrate(segment, step * 0.5 * d0, d0, sampler, tf, local.samples);
          if (same8Bit(pixelOf(coarse, options.background), pixelOf(fine, options.background)))
            break;
          coarse = fine;
          step *= 0.5;
          if (step <= options.minStep) {
            ++local.raysAtMinStep;
            break;
          }
        }
        local.terminatedEarly += coarse.terminatedEarly;
        local.finestStepUsed =
            local.finestStepUsed == 0.0 ? step : std::min(local.finestStepUsed, step);
        image.at(x, y) = pixelOf(coarse, options.background);
      }
    }
    const std::lock_guard<std::mutex> lock(statsMutex);
    total.rays += local.rays;
    total.samples += local.samples;
    total.raysAtMinStep += local.raysAtMinStep;
    total.terminatedEarly += local.terminatedEarly;
    if (local.finestStepUsed > 0.0)
      total.finestStepUsed = total.finestStepUsed == 0.0
                                 ? local.finestStepUsed
                                 : std::min(total.finestStepUsed, local.finestStepUsed);
  };

  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::clamp(options.threads > 0 ? options.threads : hardware, 1, height);
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return image;
}

}  // namespace

Image rayCast(const Volume& volume, const volume::TransferFunction& tf, const CameraSpec& camera,
              int width, int height, const RayCastOptions& options, RayCastStats* stats) {
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    fail("--size", "the image size must lie in [1, 65536] per side");
  // The lower bounds keep a ray's sample count bounded (at most ~2^10 samples per voxel).
  if (!(std::isfinite(options.step) && (options.step == 0.0 || options.step >= 1.0 / 1024.0)))
    fail("--step", "the step must be 0 (automatic) or a number of voxels >= 1/1024");
  if (!(std::isfinite(options.minStep) && options.minStep >= 1.0 / 1024.0 &&
        options.minStep <= kAutoFirstStep))
    fail("--min-step", "the finest automatic step must lie in [1/1024, 1/4] voxels");
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(options.background[c])) fail("--background", "not finite");
  SW_CHECK(!volume.empty());
  RayCastStats local;
  Image image;
  switch (volume.type()) {
    case volume::SampleType::kUint8:
      image = render<uint8_t>(volume, tf, camera, width, height, options, local);
      break;
    case volume::SampleType::kUint16:
      image = render<uint16_t>(volume, tf, camera, width, height, options, local);
      break;
    case volume::SampleType::kFloat32:
      image = render<float>(volume, tf, camera, width, height, options, local);
      break;
  }
  if (stats) *stats = local;
  return image;
}

}  // namespace sw::reference
