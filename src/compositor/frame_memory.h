#pragma once
// What a shear-warp frame will hold in memory, known from the view plan before any of it is
// allocated, and the limits it is checked against (docs/architecture.md, "Memory"):
//   - every intermediate image within kMaxIntermediateExtent a side and kMaxIntermediatePixels
//     (the most a display pipe takes, net/protocol.h), whatever the budget;
//   - the volume, its classified copies, the tables, the intermediate images and the screen
//     image together within the run's memory budget (volume/memory_budget.h).
// Both throw sw::Error before the frame allocates, so a small file whose header or quality
// asks for gigabytes is one clear line, not an allocation that takes the machine down.

#include <cstdint>
#include <string>
#include <vector>

#include "compositor/intermediate_image.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_factorization.h"
#include "volume/memory_budget.h"

namespace sw::compositor {

// 16384 is the largest texture a GL warp can count on (GL_MAX_TEXTURE_SIZE of the drivers the
// pipes meet); 4096^2 pixels is 256 MiB of RGBA floats, the most one pipe receives per part.
inline constexpr int kMaxIntermediateExtent = 16384;
inline constexpr int64_t kMaxIntermediatePixels = int64_t{4096} * 4096;

// Throws sw::Error naming `where` for the first part whose intermediate image is over the
// limits, with its size and `quality` (the way out: lower it).
void checkIntermediateLimits(const ViewPlan& plan, double quality, const std::string& where);

// Bytes of a width x height intermediate image in `layout`.
uint64_t intermediateImageBytes(int width, int height, PixelLayout layout);

// Everything the frame will hold: the volume, for each axis the plan uses its classified copy
// (measured when built, else ClassifiedVolume::memoryBound; an axis built for an earlier view
// stays and is counted too), the transfer-function and opacity tables (at their cap), each
// part's intermediate image in `layout`, and the screen image of screenWidth x screenHeight
// (none when either is 0: a compositor group leaves the warp to its pipe). `options` says
// which classified copies the frame builds (slab runs, pre-integration tables).
std::vector<volume::MemoryItem> frameMemoryItems(const ShearWarpRenderer& renderer,
                                                 const ViewPlan& plan, PixelLayout layout,
                                                 int screenWidth, int screenHeight,
                                                 const CompositeOptions& options = {});

}  // namespace sw::compositor
