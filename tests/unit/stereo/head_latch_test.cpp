// The per-frame head latch: fresh samples pass through, lost tracking (no sample yet, a
// sample older than lost_after_ms, an untracked body) holds the last tracked pose, and the
// next tracked sample recovers. Oracle: made-up times and poses, so every case is exact.

#include "stereo/head_latch.h"

#include <gtest/gtest.h>

namespace sw::stereo {
namespace {

using std::chrono::milliseconds;

LiveSample at(double x, TrackerClock::time_point when, std::string untracked = "") {
  LiveSample s;
  s.head.positionRoom = glm::dvec3(x, 1.7, 0.0);
  s.untrackedReason = std::move(untracked);
  s.receivedAt = when;
  s.frameCounter = static_cast<uint64_t>(x);
  return s;
}

TEST(HeadLatch, HoldsTheConfiguredPoseUntilTheFirstSample) {
  HeadPose initial;
  initial.positionRoom = glm::dvec3(0, 1.6, 1);
  HeadLatch latch(initial, 100);
  const LatchedHead h = latch.latch(std::nullopt, TrackerClock::now());
  EXPECT_TRUE(h.held);
  EXPECT_EQ(h.head.positionRoom, initial.positionRoom);
  EXPECT_NE(h.note.find("no tracker sample yet"), std::string::npos) << h.note;
}

TEST(HeadLatch, HoldsTheLastPoseWhenLostAndRecovers) {
  const TrackerClock::time_point t0 = TrackerClock::now();
  HeadLatch latch(HeadPose{}, 100);
  LatchedHead h = latch.latch(at(1, t0), t0 + milliseconds(10));
  EXPECT_FALSE(h.held);
  EXPECT_EQ(h.head.positionRoom.x, 1.0);
  EXPECT_EQ(h.frameCounter, 1u);
  EXPECT_TRUE(h.note.empty());

  // The same sample 150 ms later: older than lost_after_ms.
  h = latch.latch(at(1, t0), t0 + milliseconds(150));
  EXPECT_TRUE(h.held);
  EXPECT_EQ(h.head.positionRoom.x, 1.0);
  EXPECT_NE(h.note.find("no tracker sample for 150 ms (lost_after_ms = 100)"), std::string::npos)
      << h.note;

  // A fresh sample of an untracked body: still held at the last tracked pose.
  h = latch.latch(at(5, t0 + milliseconds(160), "body 0 is not tracked"), t0 + milliseconds(170));
  EXPECT_TRUE(h.held);
  EXPECT_EQ(h.head.positionRoom.x, 1.0);
  EXPECT_NE(h.note.find("body 0 is not tracked"), std::string::npos) << h.note;
  EXPECT_EQ(latch.heldFrames(), 2);

  h = latch.latch(at(2, t0 + milliseconds(180)), t0 + milliseconds(190));
  EXPECT_FALSE(h.held);
  EXPECT_EQ(h.head.positionRoom.x, 2.0);
  EXPECT_NE(h.note.find("recovered after 2 held frames"), std::string::npos) << h.note;
  h = latch.latch(at(3, t0 + milliseconds(200)), t0 + milliseconds(200));
  EXPECT_TRUE(h.note.empty());
  EXPECT_EQ(latch.heldFrames(), 2);
}

}  // namespace
}  // namespace sw::stereo
