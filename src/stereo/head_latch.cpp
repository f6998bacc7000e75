#include "stereo/head_latch.h"

#include <utility>

namespace sw::stereo {

LatchedHead HeadLatch::hold(std::string why) {
  ++mHeldFrames;
  ++mHeldRun;
  LatchedHead out;
  out.head = mLast;
  out.held = true;
  out.note = std::move(why) + "; holding the last pose";
  return out;
}

LatchedHead HeadLatch::latch(const std::optional<LiveSample>& newest,
                             TrackerClock::time_point now) {
  if (!newest) return hold("tracking lost: no tracker sample yet");
  const auto ageMs =
      std::chrono::duration_cast<std::chrono::milliseconds>(now - newest->receivedAt).count();
  if (ageMs > mLostAfterMs)
    return hold("tracking lost: no tracker sample for " + std::to_string(ageMs) +
                " ms (lost_after_ms = " + std::to_string(mLostAfterMs) + ")");
  if (!newest->untrackedReason.empty()) return hold("tracking lost: " + newest->untrackedReason);
  LatchedHead out;
  out.head = newest->head;
  out.frameCounter = newest->frameCounter;
  if (mHeldRun > 0)
    out.note = "tracking recovered after " + std::to_string(mHeldRun) + " held frames";
  mHeldRun = 0;
  mLast = newest->head;
  return out;
}

}  // namespace sw::stereo
