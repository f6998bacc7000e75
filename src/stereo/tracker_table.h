#pragma once
// Internal to sw_stereo: the [tracker] section of a display configuration, read and checked
// (keys and defaults: config/README.md). Lengths of the transform are in the file's `units`;
// the tracker's own positions in the section's `units`.

#include <string>

#include "stereo/config_table.h"
#include "stereo/head_path.h"
#include "stereo/tracker_settings.h"
#include "stereo/volume_placement.h"

namespace sw::stereo::detail {

TrackerSettings readTrackerTable(const ConfigTable& table, const std::string& sourcePath);

// source = "replay": the recording, mapped into the room, as the run's head path.
HeadPath replayPath(const TrackerSettings& settings, const VolumePlacement& volume);

}  // namespace sw::stereo::detail
