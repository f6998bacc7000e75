#pragma once
// sw-display --timepoint-step N: a 4-D series (docs/rendering-contract.md, "Series") shown one
// timepoint per N frames, frame f showing timepoint (f / N) mod T. Every timepoint is uploaded
// once, at start, into its own volume slot of every compositor group (net/protocol.h
// VolumeBegin::slot), and is classified once there by its own renderer, which keeps its
// classified copies; a frame only names its slot (FrameRequest::slot), so stepping costs no
// upload and no classification. Every compositor rank holds all T volumes whole, with their
// classified copies, at once: they are counted against the memory budget before anything
// starts. Without the flag the run is as before: the --timepoint volume alone, in slot 0.

#include <cstdint>
#include <string>

#include "net/compositor_client.h"
#include "volume/load_options.h"
#include "volume/volume_description.h"

namespace sw::display {

struct TimepointSeries {
  int step = 0;            // frames per timepoint; 0: off (one volume, in slot 0)
  int64_t timepoints = 1;  // volumes each group holds, slots 0 .. timepoints - 1

  // The slot (= timepoint) frame f shows; 0 when off.
  int slotOfFrame(int64_t frame) const {
    return step > 0 ? static_cast<int>((frame / step) % timepoints) : 0;
  }
  // For the start-up line: ", 3 timepoints, each for 2 frames"; empty when off.
  std::string text() const;
};

// The series the flags ask for, checked before any process starts. Throws sw::Error naming
// --timepoint-step for a step below 1, a volume that is not a 4-D series, --timepoint given
// with it, more timepoints than a group has slots, or timepoints whose volumes and classified
// copies together exceed `load`'s memory budget (one compositor rank holds all of them).
// `given`: the flag was on the command line (else off, whatever `step` holds).
TimepointSeries planTimepointSeries(bool given, int step, const std::string& spec,
                                    const volume::VolumeDescription& volume,
                                    const volume::LoadOptions& load);

// Uploads the run's volume to one group: with a series every timepoint into its own slot,
// else the --timepoint volume into slot 0. Throws sw::Error as uploadVolume does.
void uploadSeries(net::CompositorConnection& link, const std::string& spec,
                  const volume::LoadOptions& load, const TimepointSeries& series);

}  // namespace sw::display
