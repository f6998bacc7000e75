#pragma once
// Synthetic volumes by name, generated deterministically (no random state), each with a
// default size that an optional NXxNYxNZ overrides:
//   engine          256x256x110 uint8   CT-like machine part standing in for the paper's GE
//                                       engine: cast block, bores, shafts, bolt holes,
//                                       partial-volume edges ("engine:128x128x55" is the
//                                       paper's small engine); ~57% air, cast metal ~155-177,
//                                       steel shafts ~236-248 (engine_phantom.h)
//   marschner-lobb  41x41x41    uint16  Marschner & Lobb's test signal, fM = 6, alpha = 0.25,
//                                       on [-1,1]^3 with voxels 0 and n-1 at -1 and +1,
//                                       stored as round(rho * 65535)
//   sphere          64x64x64    uint8   solid ball of radius 0.4 * min(n) voxels centred at
//                                       (n-1)/2, partial-volume edge
//                                       255 * clamp(0.5 - signed distance in voxels, 0, 1)
//   fog             64x64x64    uint8   constant density box (every sample 64)
//   shepp-logan     128x128x128 uint8   3D (modified) Shepp-Logan head phantom on [-1,1]^3,
//                                       point sampled, round(255 * clamp(sum, 0, 1))
//                                       (shepp_logan.h)
// All have spacing 1,1,1.

#include <string>
#include <string_view>
#include <vector>

#include "volume/load_options.h"
#include "volume/volume.h"
#include "volume/volume_description.h"

namespace sw::volume {

// What makes a volume spec synthetic: "synthetic:NAME[:NXxNYxNZ]".
inline constexpr std::string_view kSyntheticPrefix = "synthetic:";

// spec is "NAME" or "NAME:NXxNYxNZ" (without the "synthetic:" prefix). Throws sw::Error for
// an unknown name (listing the known ones), a malformed size, or one over the memory budget.
Volume makeSynthetic(std::string_view spec, const LoadOptions& options);

// What makeSynthetic(spec, options) would generate (type, dims, spacing, info), with the
// same checks and errors, without generating it. The description's spec is
// "synthetic:" + spec, and synthetic is set.
VolumeDescription describeSynthetic(std::string_view spec, const LoadOptions& options);

std::vector<std::string> syntheticNames();

// The exact ball the sphere phantom samples (for analytic tests): centre and radius in
// voxel-index units (voxel centres at integer indices).
struct SphereGeometry {
  double centerX, centerY, centerZ, radius;
};
SphereGeometry sphereGeometry(const Dims& dims);

}  // namespace sw::volume
