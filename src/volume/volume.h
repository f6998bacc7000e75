#pragma once
// A regular grid of scalar samples, x fastest in memory, with voxel spacing. Indices and
// sizes are 64-bit throughout so that 2048^3 or 65536x65536x1 volumes index correctly.
//
// Normalised scalar v (docs/rendering-contract.md): uint8 x/255, uint16 x/65535, float32
// (x-min)/(max-min) over the finite samples of the whole volume. NaN stays NaN (transparent); +Inf
// maps to 1 and -Inf to 0. A float32 volume whose finite samples are all equal (max == min) maps
// every finite sample to 0, as VTK's colour maps do for a degenerate range.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>

#include "core/check.h"
#include "volume/ras_from_voxel.h"

namespace sw::volume {

enum class SampleType { kUint8, kUint16, kFloat32 };

size_t bytesPerSample(SampleType type);
const char* sampleTypeName(SampleType type);  // "uint8", "uint16", "float32"

struct Dims {
  int64_t x = 0, y = 0, z = 0;
  int64_t count() const { return x * y * z; }
  int64_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  bool operator==(const Dims&) const = default;
};

std::string dimsText(const Dims& dims);  // "128x128x84"

// A display window a header recommends (DICOM Window Center / Width), in the units of the
// loaded samples: center - width / 2 to center + width / 2 is the range to display.
struct VolumeWindow {
  double center = 0.0;
  double width = 0.0;
};

// Extra facts from a file header that the contract says to report, not apply (unless
// --orientation header applies rasFromVoxel, docs/orientation.md).
struct VolumeInfo {
  std::string source;       // file path or synthetic:NAME:DIMS
  std::string format;       // "nrrd", "nifti", "den", "raw", "synthetic"
  std::string orientation;  // e.g. NIfTI qform/sform or NRRD space directions, as text
  // The header's voxel-to-RAS map (NIfTI sform, else qform; NRRD space directions in an
  // anatomical space; MetaImage TransformMatrix/Offset; DICOM patient orientation/position),
  // in this volume's voxel indices; none when the header gives no anatomical orientation.
  std::optional<RasFromVoxel> rasFromVoxel;
  std::string note;  // anything else worth reporting (units, scl_slope, converted type)
  std::optional<VolumeWindow> window;  // offered as a TF range (docs/dicom.md), never applied
};

class Volume {
 public:
  Volume() = default;
  // Allocates zero-filled storage. Callers that take sizes from a file or flag must call
  // checkMemoryBudget() first; this constructor only checks for overflow.
  Volume(SampleType type, Dims dims, glm::dvec3 spacing);
  // The same without zero-filling: for readers that overwrite every sample. The memory is
  // only reserved, so a file that ends early costs what it held, not what its header claimed.
  struct ForOverwrite {};
  Volume(SampleType type, Dims dims, glm::dvec3 spacing, ForOverwrite);

  SampleType type() const { return mType; }
  const Dims& dims() const { return mDims; }
  const glm::dvec3& spacing() const { return mSpacing; }
  int64_t voxelCount() const { return mDims.count(); }
  size_t byteSize() const { return static_cast<size_t>(voxelCount()) * bytesPerSample(mType); }
  bool empty() const { return voxelCount() == 0; }

  void* data() { return mData.get(); }
  const void* data() const { return mData.get(); }
  template <class T>
  T* samples() {
    SW_CHECK(matches<T>());
    return reinterpret_cast<T*>(mData.get());
  }
  template <class T>
  const T* samples() const {
    SW_CHECK(matches<T>());
    return reinterpret_cast<const T*>(mData.get());
  }

  int64_t index(int64_t i, int64_t j, int64_t k) const { return i + mDims.x * (j + mDims.y * k); }

  // Must be called after the samples are filled (readers and generators do): computes the
  // float32 range and counts non-finite samples. Cheap for integer types.
  void finalize();

  // Contract normalisation of one stored sample; NaN for a NaN sample.
  double normalized(int64_t linearIndex) const;
  double normalized(int64_t i, int64_t j, int64_t k) const { return normalized(index(i, j, k)); }

  // float32 only: the finite range used for normalisation, and counts of non-finite samples.
  float rangeMin() const { return mRangeMin; }
  float rangeMax() const { return mRangeMax; }
  int64_t nanCount() const { return mNanCount; }
  int64_t infCount() const { return mInfCount; }

  // Physical extent E = n * s, and the world scale 1 / max(E) of docs/rendering-contract.md.
  glm::dvec3 extent() const;
  double worldScale() const;

  VolumeInfo info;

 private:
  template <class T>
  bool matches() const;

  SampleType mType = SampleType::kUint8;
  Dims mDims;
  glm::dvec3 mSpacing{1.0, 1.0, 1.0};
  std::unique_ptr<std::byte[]> mData;
  float mRangeMin = 0.0f;
  float mRangeMax = 0.0f;
  int64_t mNanCount = 0;
  int64_t mInfCount = 0;
  bool mFinalized = false;
};

template <>
inline bool Volume::matches<uint8_t>() const {
  return mType == SampleType::kUint8;
}
template <>
inline bool Volume::matches<uint16_t>() const {
  return mType == SampleType::kUint16;
}
template <>
inline bool Volume::matches<float>() const {
  return mType == SampleType::kFloat32;
}

}  // namespace sw::volume
