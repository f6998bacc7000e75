#include "sw-display/timepoint_series.h"

#include "compositor/classified_volume.h"
#include "core/error.h"
#include "net/protocol.h"
#include "volume/memory_budget.h"
#include "volume/world_axes.h"

namespace sw::display {

namespace {

// The upper bound of one timepoint's classified copies: every axis a moving head may view it
// along (ClassifiedVolume::memoryBound, per axis of the volume as the compositors hold it).
uint64_t classifiedBound(const volume::VolumeDescription& volume) {
  const volume::Dims dims = volume::orderedDims(volume.dims, volume.order);
  uint64_t total = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const uint64_t bound = compositor::ClassifiedVolume::memoryBound(dims, axis);
    if (__builtin_add_overflow(total, bound, &total)) return UINT64_MAX;
  }
  return total;
}

uint64_t times(uint64_t bytes, int64_t count) {
  uint64_t total = 0;
  return __builtin_mul_overflow(bytes, static_cast<uint64_t>(count), &total) ? UINT64_MAX : total;
}

}  // namespace

TimepointSeries planTimepointSeries(bool given, int step, const std::string& spec,
                                    const volume::VolumeDescription& volume,
                                    const volume::LoadOptions& load) {
  if (!given) return {};
  const std::string flag = "--timepoint-step";
  if (step < 1)
    fail(flag, std::to_string(step) +
                   " is not a number of frames per timepoint: give 1 or more (1: a new "
                   "timepoint every frame)");
  if (volume.timepoints < 2)
    fail(flag, spec +
                   " is not a 4-D series (it holds one volume); the flag steps through the "
                   "timepoints of a 4-D NIfTI, NRRD or MetaImage file");
  if (load.timepoint != 0)
    fail(flag, "shows every timepoint in turn; --timepoint " + std::to_string(load.timepoint) +
                   " picks one: give only one of the two");
  if (volume.timepoints > net::kMaxVolumeSlots)
    fail(flag, spec + " has " + std::to_string(volume.timepoints) +
                   " timepoints; a compositor group holds at most " +
                   std::to_string(net::kMaxVolumeSlots));
  const std::string count = std::to_string(volume.timepoints);
  std::vector<volume::MemoryItem> items = {
      {count + " timepoint volumes of " + std::to_string(volume.byteSize()) + " bytes",
       times(volume.byteSize(), volume.timepoints)},
      {"their classified copies for views along x, y and z (at most)",
       times(classifiedBound(volume), volume.timepoints)}};
  // With --orientation header a group reorders each timepoint once it is in: for a moment the
  // last one is there twice.
  if (!volume.order.identity())
    items.push_back(
        {"one timepoint's copy on the header's axes (--orientation header)", volume.byteSize()});
  volume::checkMemoryTotal(
      items, load.memoryBudgetBytes,
      flag + ": every compositor rank holding all " + count + " timepoints of " + spec,
      "step through a shorter series");
  return {step, volume.timepoints};
}

std::string TimepointSeries::text() const {
  if (step == 0) return "";
  return ", " + std::to_string(timepoints) + " timepoints, each for " + std::to_string(step) +
         (step == 1 ? " frame" : " frames");
}

void uploadSeries(net::CompositorConnection& link, const std::string& spec,
                  const volume::LoadOptions& load, const TimepointSeries& series) {
  if (series.step == 0) {
    link.uploadVolume(spec, load, 0);
    return;
  }
  for (int64_t t = 0; t < series.timepoints; ++t) {
    volume::LoadOptions one = load;
    one.timepoint = t;
    link.uploadVolume(spec, one, static_cast<int>(t));
  }
}

}  // namespace sw::display
