// Head paths. Oracles: the definitions in head_path.h checked on their invariants -- the
// rotation path turns the volume by exactly 2 degrees per frame about the vertical axis
// through its centre (frame-to-frame rotation = Ry(2 deg)), orbit keeps the head's distance
// to the centre and looks at it, walk reaches the centre at the last frame on a straight
// line, the tracker path samples the recording at start + i / rate. Tolerances 1e-12 (a few
// roundings of products of rotation matrices with entries up to 1 and lengths up to 2 m).

#include "stereo/head_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "stereo/orientation.h"

namespace sw::stereo {
namespace {

HeadPose head() {
  HeadPose h;
  h.positionRoom = {0.3, 1.7, 1.2};
  return h;
}

VolumePlacement volume() {
  VolumePlacement v;
  v.centreRoom = {0.0, 1.2, 0.0};
  v.size = 0.8;
  v.roomFromWorldRotation = rotationFromHeadingPitchRoll(10.0, 20.0, 30.0);
  return v;
}

void expectMatrixNear(const glm::dmat3& a, const glm::dmat3& b, double tolerance) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a[c][r], b[c][r], tolerance) << c << "," << r;
}

TEST(HeadPath, FixedNeverMoves) {
  const HeadPath p = HeadPath::fixed(head(), volume());
  EXPECT_EQ(p.kind(), PathKind::kFixed);
  EXPECT_EQ(p.frameCount(), 1);
  const FrameState s = p.frame(57);
  EXPECT_EQ(s.head.positionRoom, head().positionRoom);
  EXPECT_EQ(s.volume.centreRoom, volume().centreRoom);
}

TEST(HeadPath, RotationTurnsTheVolumeTwoDegreesPerFrameAboutTheVertical) {
  const HeadPath p = HeadPath::rotation(head(), volume(), 180);
  EXPECT_EQ(p.frameCount(), 180);
  EXPECT_EQ(p.stepDeg(), 2.0);
  const glm::dmat3 step = rotationAboutUp(2.0);
  for (int64_t i = 0; i < 180; ++i) {
    const FrameState a = p.frame(i);
    const FrameState b = p.frame(i + 1);
    // The head stays; the centre stays; frame i+1 = Ry(2) * frame i.
    EXPECT_EQ(a.head.positionRoom, head().positionRoom);
    EXPECT_EQ(b.volume.centreRoom, volume().centreRoom);
    expectMatrixNear(b.volume.roomFromWorldRotation, step * a.volume.roomFromWorldRotation, 1e-12);
  }
  expectMatrixNear(p.frame(0).volume.roomFromWorldRotation, volume().roomFromWorldRotation, 0.0);
  // 180 frames of 2 degrees are a full turn; 45 frames a quarter turn, counter-clockwise
  // seen from above: a world axis along room +z turns to room +x.
  expectMatrixNear(p.frame(180).volume.roomFromWorldRotation, volume().roomFromWorldRotation,
                   1e-12);
  VolumePlacement plain;
  const glm::dmat3 quarter =
      HeadPath::rotation(head(), plain, 180).frame(45).volume.roomFromWorldRotation;
  EXPECT_NEAR(quarter[2].x, 1.0, 1e-12);
  EXPECT_NEAR(quarter[2].z, 0.0, 1e-12);
}

TEST(HeadPath, OrbitKeepsTheDistanceAndLooksAtTheCentre) {
  const HeadPath p = HeadPath::orbit(head(), volume(), 180);
  const glm::dvec3 c = volume().centreRoom;
  const double distance = glm::length(head().positionRoom - c);
  for (int64_t i = 0; i < 200; i += 7) {
    const FrameState s = p.frame(i);
    EXPECT_NEAR(glm::length(s.head.positionRoom - c), distance, 1e-12);
    EXPECT_NEAR(s.head.positionRoom.y, head().positionRoom.y, 1e-12);  // a horizontal circle
    const glm::dvec3 sight = s.head.roomFromHead * glm::dvec3(0.0, 0.0, -1.0);
    const glm::dvec3 toCentre = glm::normalize(c - s.head.positionRoom);
    EXPECT_NEAR(glm::dot(sight, toCentre), 1.0, 1e-12);
    // The volume does not move.
    expectMatrixNear(s.volume.roomFromWorldRotation, volume().roomFromWorldRotation, 0.0);
  }
  EXPECT_NEAR(glm::length(p.frame(0).head.positionRoom - head().positionRoom), 0.0, 1e-15);
  // Two degrees per frame around the vertical axis.
  const glm::dvec3 a = p.frame(10).head.positionRoom - c;
  const glm::dvec3 b = p.frame(11).head.positionRoom - c;
  const double angle = std::acos(
      glm::dot(glm::normalize(glm::dvec3(a.x, 0, a.z)), glm::normalize(glm::dvec3(b.x, 0, b.z))));
  EXPECT_NEAR(angle * 180.0 / std::numbers::pi, 2.0, 1e-6);  // acos near 1 loses digits
}

TEST(HeadPath, WalkMovesStraightIntoTheCentre) {
  const int64_t frames = 50;
  const HeadPath p = HeadPath::walk(head(), volume(), frames);
  const glm::dvec3 start = head().positionRoom;
  const glm::dvec3 c = volume().centreRoom;
  EXPECT_EQ(p.frame(0).head.positionRoom, start);
  EXPECT_EQ(p.frame(frames - 1).head.positionRoom, c);
  EXPECT_EQ(p.frame(frames + 10).head.positionRoom, c);
  for (int64_t i = 1; i < frames - 1; ++i) {
    const glm::dvec3 at = p.frame(i).head.positionRoom;
    const double f = double(i) / double(frames - 1);
    // On the segment, at the fraction i / (frames - 1) of the way.
    EXPECT_NEAR(glm::length(at - (start + f * (c - start))), 0.0, 1e-12);
  }
  // The orientation is kept.
  EXPECT_EQ(p.frame(20).head.roomFromHead, head().roomFromHead);
}

TEST(HeadPath, TrackerSamplesTheRecordingAtFrameTimes) {
  std::vector<TrackerSample> samples(2);
  samples[0].time = 10.0;
  samples[0].head.positionRoom = {0.0, 1.7, 0.0};
  samples[1].time = 11.0;
  samples[1].head.positionRoom = {1.0, 1.7, 0.0};
  const HeadPath p = HeadPath::tracked(TrackerRecording(samples), volume(), 60.0);
  EXPECT_EQ(p.frameCount(), 61);  // 1 s at 60 Hz, both ends
  EXPECT_NEAR(p.frame(15).head.positionRoom.x, 0.25, 1e-12);
  EXPECT_EQ(p.frame(60).head.positionRoom.x, 1.0);
  EXPECT_EQ(p.frame(1000).head.positionRoom.x, 1.0);
  EXPECT_EQ(HeadPath::tracked(TrackerRecording(samples), volume(), 30.0, 5).frameCount(), 5);
}

}  // namespace
}  // namespace sw::stereo
