#pragma once
// How the head and the volume move over the frames of a run. A path yields, for each frame
// index, the head pose and the volume's placement in the room:
// - fixed: both stay where the configuration puts them.
// - rotation (the paper's benchmark): the head stays; the volume turns by stepDeg (default 2)
//   per frame about the room's vertical axis (+y) through its centre, right-handed
//   (counter-clockwise seen from above): frame i has roomFromWorld = Ry(i stepDeg) * initial.
// - orbit: the volume stays; the head circles the volume's centre about the vertical axis
//   through it, stepDeg per frame, keeping its initial distance and height relative to the
//   centre, always looking at the centre (up +y). Frame 0 is the initial position, turned to
//   look at the centre; a head straight above or below the centre keeps its orientation,
//   turned with the circle.
// - walk: the head moves in a straight line from its initial position to the volume's centre,
//   reaching it at the last frame (frame i at fraction i / (frames - 1)), keeping its
//   orientation; later frames stay at the centre.
// - tracker: the head follows a recorded stream; frame i is at time start + i / frameRate,
//   clamped to the recording's end.
// Frame indices start at 0; any index >= 0 is allowed (frameCount is the run's length).

#include <cstdint>
#include <optional>
#include <string>

#include "stereo/observer.h"
#include "stereo/tracker_recording.h"
#include "stereo/volume_placement.h"

namespace sw::stereo {

enum class PathKind { kFixed, kRotation, kOrbit, kWalk, kTracker };

// "fixed", "rotation", "orbit", "walk", "tracker".
const char* pathKindName(PathKind kind);

inline constexpr double kDefaultStepDeg = 2.0;
// The longest run a path may have, in frames (a tracker recording longer than this at its
// frame rate is refused unless a frame count is given).
inline constexpr int64_t kMaxPathFrames = 10'000'000;

struct FrameState {
  HeadPose head;
  VolumePlacement volume;
};

class HeadPath {
 public:
  // A fixed path at the identity pose and the default placement, one frame.
  HeadPath() = default;

  static HeadPath fixed(const HeadPose& head, const VolumePlacement& volume, int64_t frames = 1);
  static HeadPath rotation(const HeadPose& head, const VolumePlacement& volume, int64_t frames,
                           double stepDeg = kDefaultStepDeg);
  static HeadPath orbit(const HeadPose& head, const VolumePlacement& volume, int64_t frames,
                        double stepDeg = kDefaultStepDeg);
  // Requires frames >= 2 (the first frame is the start, the last the centre).
  static HeadPath walk(const HeadPose& head, const VolumePlacement& volume, int64_t frames);
  // frames defaults to the frames that cover the recording: floor(duration * rate) + 1,
  // which must be at most kMaxPathFrames (else sw::Error naming `where`, the recording's file).
  static HeadPath tracked(TrackerRecording recording, const VolumePlacement& volume,
                          double frameRate, std::optional<int64_t> frames = std::nullopt,
                          const std::string& where = "the tracker recording");

  PathKind kind() const { return mKind; }
  int64_t frameCount() const { return mFrames; }
  double stepDeg() const { return mStepDeg; }
  double frameRate() const { return mFrameRate; }
  // Requires index >= 0. Never throws.
  FrameState frame(int64_t index) const;

 private:
  PathKind mKind = PathKind::kFixed;
  int64_t mFrames = 1;
  double mStepDeg = kDefaultStepDeg;
  double mFrameRate = 60.0;
  HeadPose mHead;
  VolumePlacement mVolume;
  std::optional<TrackerRecording> mRecording;
};

}  // namespace sw::stereo
