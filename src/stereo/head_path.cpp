#include "stereo/head_path.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/check.h"
#include "core/error.h"
#include "core/parse.h"
#include "stereo/orientation.h"

namespace sw::stereo {

const char* pathKindName(PathKind kind) {
  switch (kind) {
    case PathKind::kFixed:
      return "fixed";
    case PathKind::kRotation:
      return "rotation";
    case PathKind::kOrbit:
      return "orbit";
    case PathKind::kWalk:
      return "walk";
    case PathKind::kTracker:
      return "tracker";
  }
  return "unknown";
}

HeadPath HeadPath::fixed(const HeadPose& head, const VolumePlacement& volume, int64_t frames) {
  SW_CHECK_GE(frames, int64_t{1});
  HeadPath path;
  path.mKind = PathKind::kFixed;
  path.mFrames = frames;
  path.mHead = head;
  path.mVolume = volume;
  return path;
}

HeadPath HeadPath::rotation(const HeadPose& head, const VolumePlacement& volume, int64_t frames,
                            double stepDeg) {
  HeadPath path = fixed(head, volume, frames);
  path.mKind = PathKind::kRotation;
  path.mStepDeg = stepDeg;
  return path;
}

HeadPath HeadPath::orbit(const HeadPose& head, const VolumePlacement& volume, int64_t frames,
                         double stepDeg) {
  HeadPath path = rotation(head, volume, frames, stepDeg);
  path.mKind = PathKind::kOrbit;
  if (const auto looking =
          lookAtOrientation(head.positionRoom, volume.centreRoom, glm::dvec3(0.0, 1.0, 0.0)))
    path.mHead.roomFromHead = *looking;
  return path;
}

HeadPath HeadPath::walk(const HeadPose& head, const VolumePlacement& volume, int64_t frames) {
  SW_CHECK_GE(frames, int64_t{2});
  HeadPath path = fixed(head, volume, frames);
  path.mKind = PathKind::kWalk;
  return path;
}

HeadPath HeadPath::tracked(TrackerRecording recording, const VolumePlacement& volume,
                           double frameRate, std::optional<int64_t> frames,
                           const std::string& where) {
  SW_CHECK(frameRate > 0.0);
  if (!frames) {
    // Compared as a double before any conversion: a duration of 1e300 s (or an infinite one)
    // must not reach a cast to int64, whose result would be undefined.
    const double duration = recording.endTime() - recording.startTime();
    const double covering = std::floor(duration * frameRate) + 1.0;
    if (!(covering <= static_cast<double>(kMaxPathFrames)))
      fail(where, "the recording lasts " + shortestText(duration) + " s, which at " +
                      shortestText(frameRate) + " frames per second is more than " +
                      std::to_string(kMaxPathFrames) +
                      " frames; give a frame count ([path] frames or --frames) to show part "
                      "of it");
    frames = static_cast<int64_t>(covering);
  }
  HeadPath path = fixed(recording.samples().front().head, volume, *frames);
  path.mKind = PathKind::kTracker;
  path.mFrameRate = frameRate;
  path.mRecording = std::move(recording);
  return path;
}

FrameState HeadPath::frame(int64_t index) const {
  SW_CHECK_GE(index, int64_t{0});
  FrameState state{mHead, mVolume};
  const double i = static_cast<double>(index);
  switch (mKind) {
    case PathKind::kFixed:
      break;
    case PathKind::kRotation:
      state.volume.roomFromWorldRotation =
          rotationAboutUp(i * mStepDeg) * mVolume.roomFromWorldRotation;
      break;
    case PathKind::kOrbit: {
      const glm::dmat3 turn = rotationAboutUp(i * mStepDeg);
      state.head.positionRoom =
          mVolume.centreRoom + turn * (mHead.positionRoom - mVolume.centreRoom);
      state.head.roomFromHead = glm::normalize(glm::quat_cast(turn) * mHead.roomFromHead);
      break;
    }
    case PathKind::kWalk: {
      const double f = std::min(1.0, i / static_cast<double>(mFrames - 1));
      state.head.positionRoom =
          f == 1.0 ? mVolume.centreRoom
                   : mHead.positionRoom + f * (mVolume.centreRoom - mHead.positionRoom);
      break;
    }
    case PathKind::kTracker:
      state.head = mRecording->at(mRecording->startTime() + i / mFrameRate);
      break;
  }
  return state;
}

}  // namespace sw::stereo
