#include "compositor/pre_integration.h"

#include <algorithm>
#include <cmath>

namespace sw::compositor {

PreIntegration::PreIntegration(const TfTable& table)
    : mEntries(table.entries.data()), mGeneration(table.generation) {
  const size_t n = static_cast<size_t>(table.size);
  mExtinction.assign(n + 1, 0.0);
  mColour.assign(n + 1, glm::dvec3(0.0));
  mTau.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const TfEntry& e = table.entries[i];
    const double tau = std::min(kMaxExtinction, -static_cast<double>(e.logTransparency));
    mTau[i] = static_cast<float>(tau);
    mExtinction[i + 1] = mExtinction[i] + tau;
    mColour[i + 1] = mColour[i] + glm::dvec3(e.red, e.green, e.blue) * tau;
  }
}

}  // namespace sw::compositor
