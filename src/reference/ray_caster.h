#pragma once
// The reference ray caster: the oracle every renderer in shearwall is measured against. It
// follows docs/rendering-contract.md literally and favours exactness over speed:
// - exact ray-box clipping against the box spanned by the voxel centres, then the eye or the
//   near plane;
// - the clipped chord is cut into N equal segments of length d <= step and each segment is
//   sampled at its midpoint (so a constant medium integrates exactly, whatever the step);
// - post-classification: trilinear interpolation of the normalised scalar, then the exact
//   piecewise-linear transfer function; a sample touching a NaN voxel is transparent;
// - opacity correction 1 - (1 - a)^(d / d0) and front-to-back compositing in double;
// - rays stop once the transmittance falls below 2^-24: what is left could change a pixel
//   by less than 1/2^24, far below an 8-bit step.
// Step control: a fixed step (in voxels, units of d0), or by default per ray: the ray is
// integrated at step h and h/2, starting at kAutoFirstStep, halving until the two 8-bit
// pixels agree, and the coarser of the agreeing pair is kept. So halving the step of any
// converged ray changes no 8-bit channel, by construction. Rays still disagreeing at
// minStep are counted in the stats (and keep the minStep result).

#include <cstdint>
#include <glm/vec3.hpp>

#include "core/camera_spec.h"
#include "core/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::reference {

inline constexpr double kAutoFirstStep = 0.25;
inline constexpr double kAutoMinStep = 1.0 / 64.0;

struct RayCastOptions {
  double step = 0.0;  // in units of d0 (one voxel of the smallest spacing); 0 = automatic
  double minStep = kAutoMinStep;  // automatic mode's finest step
  glm::dvec3 background{0.0, 0.0, 0.0};
  int threads = 0;  // 0 = all cores
};

struct RayCastStats {
  int64_t rays = 0;             // rays that met the volume's domain
  int64_t samples = 0;          // samples classified, over every step level tried
  int64_t raysAtMinStep = 0;    // automatic mode: rays whose 8-bit result never settled
  int64_t terminatedEarly = 0;  // rays stopped by the 2^-24 transmittance floor
  double finestStepUsed = 0.0;  // in units of d0
};

// Renders width x height pixels. Throws sw::Error for a bad camera, size or step.
Image rayCast(const volume::Volume& volume, const volume::TransferFunction& tf,
              const CameraSpec& camera, int width, int height, const RayCastOptions& options,
              RayCastStats* stats = nullptr);

}  // namespace sw::reference
