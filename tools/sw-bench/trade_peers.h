#pragma once
// The peers of sw-bench trade --peers (docs/speed-vs-accuracy.md, "peers"), on the same
// volume, transfer function and rotation frames as shear-warp, timed the same way (one pass to
// draw, then `repeats` timed passes, the median):
// - VolPack (volpack_peer.h) in luminance mode (grey TF only) and RGB mode: parallel projection
//   only, so it draws the parallel view (trade_views.h), against the parallel reference;
// - VTK's fixed-point ray caster (vtk_peer.h, under its own Xvfb) on every perspective view:
//   the peer renders exactly the rotation path of the views. VTK's window has no alpha, so a
//   pixel of its image counts as drawn (for the masked PSNR) where any channel is at least one
//   8-bit step.
// A peer that cannot run (a volume that is not uint8 for VolPack, VTK or Xvfb missing, a
// peer that fails mid-run) gives no frames and the reason, never an exception.

#include <optional>
#include <string>

#include "sw-bench/trade_shear_warp.h"
#include "sw-bench/trade_views.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::bench {

// nullopt and whyNot set when VolPack cannot draw it.
std::optional<ViewFrames> measureVolPack(const volume::Volume& volume,
                                         const volume::TransferFunction& tf, bool grey,
                                         const TradeView& view, const FrameLoop& loop,
                                         std::string& whyNot);

std::optional<ViewFrames> measureVtk(const volume::Volume& volume,
                                     const volume::TransferFunction& tf, const TradeView& view,
                                     const FrameLoop& loop, const std::string& python,
                                     std::string& whyNot);

}  // namespace sw::bench
