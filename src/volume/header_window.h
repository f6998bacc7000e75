#pragma once
// The display window a header recommends (VolumeInfo::window, DICOM Window Center / Width)
// as a range of the normalised scalar v of docs/rendering-contract.md, and as the transfer
// function that ramps over it: what `sw-volume info` offers and `sw-render --tf window` uses
// (docs/dicom.md, "Window").

#include <optional>
#include <string>

#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::volume {

// v of the window's two ends, center -+ width / 2, clamped to [0, 1]. The volume must be
// finalized (float32 normalises by its range).
struct WindowRange {
  double low = 0.0;
  double high = 1.0;
};

std::optional<WindowRange> headerWindowRange(const Volume& volume);

// "LOW:0:0:0:0,HIGH:1:1:1:1": grey, transparent below the window, opaque above it, linear in
// between (the contract's ramp, squeezed into the window), as --tf takes it.
std::string windowRampText(const WindowRange& range);

// The transfer function of windowRampText(headerWindowRange(volume)) (`--tf window`); the
// sw::Error "--tf window: SOURCE's header gives no display window" without one.
TransferFunction headerWindowRamp(const Volume& volume);

}  // namespace sw::volume
