#pragma once
// sw-bench trade's measurement loop (docs/speed-vs-accuracy.md): for every volume and view,
// the reference ray caster's frames of the view's short rotation once, then every setting of
// the sweep (trade_knobs.h) and, with peers, VolPack and VTK on the same frames, each scored
// against those references (trade_score.h). Rows come out in that order.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sw-bench/trade_knobs.h"
#include "sw-bench/trade_score.h"
#include "volume/transfer_function.h"

namespace sw::bench {

struct TradeOptions {
  std::vector<std::string> volumes;
  std::vector<std::string> views;
  std::vector<KnobChanges> sweep;
  volume::TransferFunction transferFunction = volume::TransferFunction::ramp();
  int width = 256, height = 256;
  int frames = 4;   // rotation frames per view (>= 2 for popping)
  int repeats = 3;  // timed passes over the frames after the first (which warms and draws)
  double stepDeg = 1.0;
  int threads = 1;  // shear-warp's and VTK's; VolPack has one
  bool peers = false;
  std::string vtkPython;
};

struct TradeRow {
  std::string volume, view;
  nlohmann::json knobs;
  double frameMs = 0.0;  // median of the timed frames
  TradeError error;
};

// Throws sw::Error for a volume that cannot be loaded or an unknown view; a peer that cannot
// run is skipped with one line in `notes`.
std::vector<TradeRow> runTrade(const TradeOptions& options, std::vector<std::string>& notes);

}  // namespace sw::bench
