#include "common/tf_presets.h"

namespace sw::tools {

const std::vector<TfPreset>& tfPresets() {
  using volume::TransferFunction;
  static const std::vector<TfPreset> presets = {
      {"ramp", TransferFunction::ramp()},
      // The engine test TF (tests/egl): air and partial-volume edges clear, metal at 0.3 per
      // voxel, the densest parts nearly opaque.
      {"engine", TransferFunction::parse("0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.6:0.3:0.3,1:1:1:1:0.9")},
      // A soft tissue / bone split for CT and MRI: low values clear, a faint warm middle,
      // bright high values.
      {"tissue-bone",
       TransferFunction::parse("0:0:0:0:0,0.2:0:0:0:0,0.35:0.9:0.5:0.4:0.05,0.6:1:0.9:0.8:0.3,"
                               "1:1:1:1:0.9")},
  };
  return presets;
}

}  // namespace sw::tools
