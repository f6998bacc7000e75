// Fuzz target: a head-tracker recording (CSV time,x,y,z,qw,qx,qy,qz), parsed, sampled
// before, at, between and after its samples, and made into the head path sw-display plays
// (60 Hz, frames covering the recording), whose first, middle and last frames are taken.
#include "core/error.h"
#include "fuzz_support.h"
#include "stereo/head_path.h"
#include "stereo/tracker_recording.h"

namespace {

void sampleRecording(const sw::stereo::TrackerRecording& recording) {
  const double start = recording.startTime(), end = recording.endTime();
  for (double time : {start - 1.0, start, 0.5 * (start + end), end, end + 1.0})
    (void)recording.at(time);
}

void playPath(sw::stereo::TrackerRecording recording) {
  const sw::stereo::HeadPath path = sw::stereo::HeadPath::tracked(
      std::move(recording), sw::stereo::VolumePlacement{}, 60.0, std::nullopt, "input.csv");
  for (int64_t frame : {int64_t{0}, path.frameCount() / 2, path.frameCount() - 1})
    (void)path.frame(frame);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    sw::stereo::TrackerRecording recording =
        sw::stereo::parseTrackerCsv(sw::fuzz::asText(data, size), "input.csv", 0.001);
    sampleRecording(recording);
    playPath(std::move(recording));
  } catch (const sw::Error&) {
  }
  return 0;
}
