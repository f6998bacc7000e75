#include "compositor/frame_memory.h"

#include <array>
#include <cstdio>

#include "compositor/opacity_tables.h"
#include "core/error.h"
#include "core/image.h"

namespace sw::compositor {

void checkIntermediateLimits(const ViewPlan& plan, double quality, const std::string& where) {
  for (const Factorization& f : plan.parts) {
    const int64_t pixels = int64_t{f.imageWidth} * f.imageHeight;
    if (f.imageWidth <= kMaxIntermediateExtent && f.imageHeight <= kMaxIntermediateExtent &&
        pixels <= kMaxIntermediatePixels)
      continue;
    char qualityText[32];
    std::snprintf(qualityText, sizeof qualityText, "%g", quality);
    fail(where, "intermediate image " + std::to_string(f.imageWidth) + "x" +
                    std::to_string(f.imageHeight) + " (" + std::to_string(pixels) +
                    " pixels) is over the limit of " + std::to_string(kMaxIntermediatePixels) +
                    " pixels and " + std::to_string(kMaxIntermediateExtent) +
                    " per side; lower the quality (now " + qualityText + ")");
  }
}

uint64_t intermediateImageBytes(int width, int height, PixelLayout layout) {
  return static_cast<uint64_t>(width) * static_cast<uint64_t>(height) *
         static_cast<uint64_t>(channelsOf(layout)) * sizeof(float);
}

namespace {

const char* const kAxisNames[] = {"x", "y", "z"};

void addClassifiedCopies(const ShearWarpRenderer& renderer, const ViewPlan& plan, bool slabs,
                         std::vector<volume::MemoryItem>& items) {
  std::array<bool, 3> used{};
  for (const Factorization& f : plan.parts) used[static_cast<size_t>(f.principalAxis)] = true;
  for (int axis = 0; axis < 3; ++axis) {
    for (const bool ofSlabs : {false, true}) {
      const ClassifiedVolume* built = renderer.classifiedAxis(axis, ofSlabs);
      const std::string what = std::string("its classified copy for views along ") +
                               kAxisNames[axis] + (ofSlabs ? ", slab runs" : "");
      if (built)
        items.push_back({what, built->memoryBytes()});
      else if (used[static_cast<size_t>(axis)] && ofSlabs == slabs)
        items.push_back(
            {what + " (at most)", ClassifiedVolume::memoryBound(renderer.volume().dims(), axis)});
    }
  }
}

}  // namespace

std::vector<volume::MemoryItem> frameMemoryItems(const ShearWarpRenderer& renderer,
                                                 const ViewPlan& plan, PixelLayout layout,
                                                 int screenWidth, int screenHeight,
                                                 const CompositeOptions& options) {
  std::vector<volume::MemoryItem> items;
  items.push_back({"the volume", renderer.volume().byteSize()});
  addClassifiedCopies(renderer, plan, compositesSlabs(options), items);
  items.push_back(
      {"the transfer-function and opacity tables (at most)",
       renderer.tableMemoryBytes(options.classification == Classification::kPreIntegrated) +
           OpacityTables::kMemoryBudget});
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    const Factorization& f = plan.parts[p];
    items.push_back({"intermediate image " + std::to_string(f.imageWidth) + "x" +
                         std::to_string(f.imageHeight) + " " + pixelLayoutName(layout),
                     intermediateImageBytes(f.imageWidth, f.imageHeight, layout)});
  }
  if (screenWidth == 0 || screenHeight == 0) return items;
  items.push_back(
      {"screen image " + std::to_string(screenWidth) + "x" + std::to_string(screenHeight),
       static_cast<uint64_t>(screenWidth) * static_cast<uint64_t>(screenHeight) *
           sizeof(glm::vec4)});
  return items;
}

}  // namespace sw::compositor
