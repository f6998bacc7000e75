#pragma once
// Which principal axes a pipe's compositor group has classified, as the display can tell
// without asking it: the group builds the classified (run-length) copy of an axis only when a
// view first needs it (compositor/shear_warp_renderer.h, prepare), and a frame that does so
// pays for the classification, which can take far longer than the swap barrier allows. The
// pipe plans each request's view exactly as the group will (compositor/view_spec.h planFrame:
// the same view, the dims and spacing the group reported, the same quality; planning is
// deterministic) and so knows beforehand which axes are new to the group; the frame-sync
// layer gives such a request the setup deadline instead of the barrier's
// (docs/architecture.md, "Setup").
//
// An axis is recorded once a reply for a view on it has arrived (the reply's own plan says
// which axes the group used); a request that timed out records nothing, so the next one on
// the same axis still counts as setup while the group finishes. What the group forgets is
// forgotten here: a new connection (a restarted group), a volume upload or a new transfer
// function (net::CompositorConnection::classificationEpoch) clears the ledger.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "compositor/view_factorization.h"

namespace sw::pipes {

class AxisLedger {
 public:
  // The axes (0 = x, 1 = y, 2 = z, each once, ascending) of `plan` that slot `slot` has not
  // classified yet.
  std::vector<int> unbuilt(int slot, const compositor::ViewPlan& plan) const;
  // A reply of slot `slot` has arrived for `plan`: the group holds its axes now.
  void built(int slot, const compositor::ViewPlan& plan);
  // Clears the ledger when the group's epoch has moved on since the last call.
  void follow(uint64_t classificationEpoch);
  void clear() { mBuilt.clear(); }

 private:
  std::vector<std::array<bool, 3>> mBuilt;  // by slot
  uint64_t mEpoch = 0;
};

// "axis x of slot 0" or "axes x, z of slot 2": the setup a request does, for reports.
std::string axesText(const std::vector<int>& axes, int slot);

}  // namespace sw::pipes
