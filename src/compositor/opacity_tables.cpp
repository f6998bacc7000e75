#include "compositor/opacity_tables.h"

#include <algorithm>
#include <cmath>

namespace sw::compositor {

void OpacityTables::build(const TfTable& table, float eMin, float eMax) {
  const size_t entries = static_cast<size_t>(table.size) + 1;
  for (int b = binOf(eMin); b <= binOf(eMax); ++b) {
    if (mOffsets.count(b)) continue;
    if ((mEntries.size() + entries) * sizeof(OpacityEntry) > kMemoryBudget) return;
    const double centre = centreOf(b);
    const size_t offset = mEntries.size();
    mOffsets[b] = static_cast<int32_t>(offset);
    mEntries.resize(offset + entries);
    for (size_t i = 0; i < entries; ++i) {
      const double l =
          std::max(-80.0, centre * static_cast<double>(table.entries[i].logTransparency));
      mEntries[offset + i] = {static_cast<float>(std::exp(l)), static_cast<float>(l)};
    }
  }
}

void buildShadeTable(const TfTable& table, int hue, const OpacityEntry* bin, float delta,
                     std::vector<ShadeEntry>& out) {
  const size_t entries = static_cast<size_t>(table.size) + 1;
  out.resize(entries);
  for (size_t i = 0; i < entries; ++i) {
    const TfEntry& e = table.entries[i];
    out[i] = {hue == 0   ? e.red
              : hue == 1 ? e.green
                         : e.blue,
              1.0f - transparencyFromBin(bin[i], delta)};
  }
}

}  // namespace sw::compositor
