#pragma once
// The once-per-frame latch of a live tracker's head pose, and what happens when tracking is
// lost. The display calls latch() once per frame, before the frame-sync point, and hands the
// one pose it returns to every pipe of that frame, so both eyes and every wall see the same
// instant. Tracking is lost when there is no sample yet, when the newest is older than
// lostAfterMs, or when it says the body is not tracked (quality below 0, or the body absent
// from the datagram); the latch then holds the last tracked pose (the configured observer's
// before the first one), marks the frame held and says why; it recovers with the next
// tracked sample. Pure: the caller passes the newest sample and the time, so the tests run
// it with made-up times. Never throws.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "stereo/observer.h"

namespace sw::stereo {

using TrackerClock = std::chrono::steady_clock;

// One datagram's head, as the receiver keeps it.
struct LiveSample {
  HeadPose head;                         // room frame; meaningful when tracked
  std::string untrackedReason;           // empty: tracked
  std::optional<uint64_t> frameCounter;  // DTrack `fr`, when the datagram had one
  TrackerClock::time_point receivedAt;
  uint64_t sequence = 0;  // 1 for the first sample received, then counting up
};

struct LatchedHead {
  HeadPose head;
  bool held = false;  // this frame shows the last tracked pose, not a fresh one
  std::string note;   // why it is held, or that tracking recovered; empty otherwise
  std::optional<uint64_t> frameCounter;  // of the sample shown (fresh frames)
};

class HeadLatch {
 public:
  HeadLatch(const HeadPose& initial, int lostAfterMs) : mLast(initial), mLostAfterMs(lostAfterMs) {}

  LatchedHead latch(const std::optional<LiveSample>& newest, TrackerClock::time_point now);
  int64_t heldFrames() const { return mHeldFrames; }

 private:
  LatchedHead hold(std::string why);

  HeadPose mLast;
  int mLostAfterMs;
  int64_t mHeldFrames = 0;
  int64_t mHeldRun = 0;  // consecutive held frames up to now
};

}  // namespace sw::stereo
