#pragma once
// A recorded head-tracker stream: samples (time, position, orientation) read from a CSV file
//   time,x,y,z,qw,qx,qy,qz
// one sample a line: time in seconds, strictly increasing; position in the room frame (in
// the configuration's length unit, scaled to metres by metresPerUnit); orientation the head's
// roomFromHead as a unit quaternion (length within 1e-3 of 1; it is renormalised). An
// optional header line naming exactly those columns may come first; '#' starts a comment
// that runs to the end of the line; blank lines are ignored. Every error names file:line
// and quotes at most a short printable excerpt of the file's text.
// Between samples the pose is interpolated (position linearly, orientation by slerp along the
// shorter arc); before the first and after the last sample it is clamped to that sample.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "stereo/observer.h"

namespace sw::stereo {

struct TrackerSample {
  double time = 0.0;  // seconds
  HeadPose head;
};

class TrackerRecording {
 public:
  // Requires at least one sample, strictly increasing times, unit quaternions.
  explicit TrackerRecording(std::vector<TrackerSample> samples);

  HeadPose at(double time) const;
  double startTime() const { return mSamples.front().time; }
  double endTime() const { return mSamples.back().time; }
  const std::vector<TrackerSample>& samples() const { return mSamples; }

 private:
  std::vector<TrackerSample> mSamples;
};

// Quaternions whose length differs from 1 by more than this are rejected.
inline constexpr double kUnitQuaternionTolerance = 1e-3;
// Times must be finite and within +-kMaxTrackerTime seconds (1e10 s: Unix times fit, and
// duration * frame rate stays an exact integer far below int64's range).
inline constexpr double kMaxTrackerTime = 1e10;
// A tracker file is read only when it holds at most this many bytes (64 MiB: an hour at
// 120 Hz takes about 35 MiB); it must be a regular file (a FIFO is refused, not waited on).
inline constexpr uint64_t kMaxTrackerFileBytes = uint64_t{64} << 20;

// `fileName` is used in error messages only.
TrackerRecording parseTrackerCsv(std::string_view text, const std::string& fileName,
                                 double metresPerUnit = 1.0);
TrackerRecording loadTrackerCsv(const std::string& path, double metresPerUnit = 1.0);

}  // namespace sw::stereo
