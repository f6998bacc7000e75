#pragma once
// Shared by the distributed-equals-serial tests (tests/unit/net with a thread group,
// tests/mpi under mpirun): the views they render and bit-for-bit image equality.

#include <cmath>
#include <cstring>
#include <numbers>

#include "compositor/intermediate_image.h"
#include "core/camera_spec.h"
#include "core/image.h"

namespace sw::test {

// A semi-transparent TF: empty space, RLE-skipped cells, partly opaque material.
inline constexpr const char* kSessionTf = "0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.6:0.3:0.3,1:1:1:1:0.9";

// The eye `degrees` round the vertical axis, slightly above the centre, looking at it.
inline CameraSpec orbitCamera(double degrees, double distance = 2.8) {
  CameraSpec camera;
  const double a = degrees * std::numbers::pi / 180.0;
  camera.eye = {distance * std::sin(a), 0.3, distance * std::cos(a)};
  return camera;
}

inline bool sameBits(const compositor::IntermediateImage& a,
                     const compositor::IntermediateImage& b) {
  return a.width() == b.width() && a.height() == b.height() && a.layout() == b.layout() &&
         a.tint() == b.tint() &&
         std::memcmp(a.samples().data(), b.samples().data(), a.samples().size() * sizeof(float)) ==
             0;
}

inline bool sameBits(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height()) return false;
  for (int y = 0; y < a.height(); ++y)
    if (std::memcmp(&a.at(0, y), &b.at(0, y), sizeof(glm::vec4) * static_cast<size_t>(a.width())) !=
        0)
      return false;
  return true;
}

}  // namespace sw::test
