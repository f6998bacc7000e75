#pragma once
// Named transfer functions a viewer offers as starting points (sw-view's TF editor). "ramp"
// is --tf's own name; the others are written as their control points wherever they are
// saved (a session, a TF file, --tf), so nothing outside the viewer needs to know the names.

#include <string>
#include <vector>

#include "volume/transfer_function.h"

namespace sw::tools {

struct TfPreset {
  std::string name;
  volume::TransferFunction tf;
};

const std::vector<TfPreset>& tfPresets();

}  // namespace sw::tools
