#include "pipes/axis_ledger.h"

namespace sw::pipes {

std::vector<int> AxisLedger::unbuilt(int slot, const compositor::ViewPlan& plan) const {
  std::array<bool, 3> used{};
  for (const compositor::Factorization& f : plan.parts)
    used[static_cast<size_t>(f.principalAxis)] = true;
  const bool known = slot >= 0 && static_cast<size_t>(slot) < mBuilt.size();
  std::vector<int> axes;
  for (size_t c = 0; c < 3; ++c)
    if (used[c] && !(known && mBuilt[static_cast<size_t>(slot)][c]))
      axes.push_back(static_cast<int>(c));
  return axes;
}

void AxisLedger::built(int slot, const compositor::ViewPlan& plan) {
  if (slot < 0) return;
  if (mBuilt.size() <= static_cast<size_t>(slot)) mBuilt.resize(static_cast<size_t>(slot) + 1);
  for (const compositor::Factorization& f : plan.parts)
    mBuilt[static_cast<size_t>(slot)][static_cast<size_t>(f.principalAxis)] = true;
}

void AxisLedger::follow(uint64_t classificationEpoch) {
  if (classificationEpoch == mEpoch) return;
  mEpoch = classificationEpoch;
  clear();
}

std::string axesText(const std::vector<int>& axes, int slot) {
  std::string text = axes.size() == 1 ? "axis " : "axes ";
  for (size_t i = 0; i < axes.size(); ++i) {
    if (i > 0) text += ", ";
    text += "xyz"[axes[i]];
  }
  return text + " of slot " + std::to_string(slot);
}

}  // namespace sw::pipes
