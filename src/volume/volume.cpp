#include "volume/volume.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <memory>

namespace sw::volume {

size_t bytesPerSample(SampleType type) {
  switch (type) {
    case SampleType::kUint8:
      return 1;
    case SampleType::kUint16:
      return 2;
    case SampleType::kFloat32:
      return 4;
  }
  return 0;
}

const char* sampleTypeName(SampleType type) {
  switch (type) {
    case SampleType::kUint8:
      return "uint8";
    case SampleType::kUint16:
      return "uint16";
    case SampleType::kFloat32:
      return "float32";
  }
  return "unknown";
}

std::string dimsText(const Dims& dims) {
  return std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z);
}

Volume::Volume(SampleType type, Dims dims, glm::dvec3 spacing)
    : Volume(type, dims, spacing, ForOverwrite{}) {
  std::memset(mData.get(), 0, byteSize());
}

Volume::Volume(SampleType type, Dims dims, glm::dvec3 spacing, ForOverwrite)
    : mType(type), mDims(dims), mSpacing(spacing) {
  SW_CHECK(dims.x > 0 && dims.y > 0 && dims.z > 0);
  SW_CHECK(spacing.x > 0.0 && spacing.y > 0.0 && spacing.z > 0.0);
  const auto max = std::numeric_limits<int64_t>::max();
  SW_CHECK(dims.x <= max / dims.y && dims.x * dims.y <= max / dims.z);
  SW_CHECK(static_cast<uint64_t>(dims.count()) <=
           std::numeric_limits<size_t>::max() / bytesPerSample(type));
  mData = std::make_unique_for_overwrite<std::byte[]>(byteSize());
}

void Volume::finalize() {
  mFinalized = true;
  mNanCount = mInfCount = 0;
  if (mType != SampleType::kFloat32) return;
  const float* s = samples<float>();
  float lo = std::numeric_limits<float>::infinity();
  float hi = -lo;
  const int64_t n = voxelCount();
  for (int64_t i = 0; i < n; ++i) {
    const float x = s[i];
    if (std::isnan(x)) {
      ++mNanCount;
    } else if (std::isinf(x)) {
      ++mInfCount;
    } else {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  if (lo > hi) lo = hi = 0.0f;  // no finite sample at all
  mRangeMin = lo;
  mRangeMax = hi;
}

double Volume::normalized(int64_t linearIndex) const {
  switch (mType) {
    case SampleType::kUint8:
      return static_cast<double>(samples<uint8_t>()[linearIndex]) / 255.0;
    case SampleType::kUint16:
      return static_cast<double>(samples<uint16_t>()[linearIndex]) / 65535.0;
    case SampleType::kFloat32: {
      SW_CHECK(mFinalized);
      const float x = samples<float>()[linearIndex];
      if (std::isnan(x)) return x;
      if (std::isinf(x)) return x > 0.0f ? 1.0 : 0.0;
      if (mRangeMax <= mRangeMin) return 0.0;
      return (static_cast<double>(x) - static_cast<double>(mRangeMin)) /
             (static_cast<double>(mRangeMax) - static_cast<double>(mRangeMin));
    }
  }
  return 0.0;
}

glm::dvec3 Volume::extent() const {
  return glm::dvec3(static_cast<double>(mDims.x), static_cast<double>(mDims.y),
                    static_cast<double>(mDims.z)) *
         mSpacing;
}

double Volume::worldScale() const {
  const glm::dvec3 e = extent();
  return 1.0 / std::max({e.x, e.y, e.z});
}

}  // namespace sw::volume
