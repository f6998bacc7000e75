#pragma once
// The "Transfer function" panel of sw-view: the control-point editor (tf_editor.h), the
// colour and opacity of the selected point, the presets (common/tf_presets.h) and loading
// and saving a TF file (the format of volume/transfer_function.h). Every change goes
// through TransferFunction's own checks; a list of points it refuses (three at one v) is
// not taken, and its message is shown in the panel.

#include <cstdint>
#include <string>
#include <vector>

#include "sw-view/tf_editor.h"
#include "volume/transfer_function.h"

namespace sw::tools {

class TfPanel {
 public:
  // Draws the panel's widgets in the current ImGui window; true when `tf` was replaced.
  bool draw(volume::TransferFunction& tf, const std::vector<int64_t>& histogram);

 private:
  bool drawSelectedPoint(std::vector<volume::TfPoint>& points);
  bool drawPresets(std::vector<volume::TfPoint>& points);
  bool drawFile(std::vector<volume::TfPoint>& points);

  TfEditor mEditor;
  std::string mPath = "tf.txt";
  std::string mMessage;  // the last error or file action, shown under the panel
};

}  // namespace sw::tools
