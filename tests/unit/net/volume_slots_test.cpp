// A compositor group holding several volumes at once, one per slot (net/protocol.h
// VolumeBegin::slot and FrameRequest::slot: the timepoints of sw-display --timepoint-step).
// Oracle for the images: a frame of slot s is the frame a group holding that volume alone (in
// slot 0) renders for the same view, float for float: the same renderer code on the same
// samples, lossless codec and pixels, so no tolerance. Two slots hold different volumes (their
// images differ, checked), so a group that rendered the wrong slot fails. Oracle for the
// refusals: the protocol's stated behaviour (a frame of an empty slot is a protocol error that
// closes the session; the slots together are counted against the rank's memory budget).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/camera_spec.h"
#include "core/error.h"
#include "net/local_session.h"
#include "net/protocol.h"

namespace sw::net {
namespace {

constexpr const char* kSphere = "synthetic:sphere:16x16x16";
constexpr const char* kFog = "synthetic:fog:16x16x16";

std::vector<float> frameOf(CompositorConnection& link, uint64_t id, int slot) {
  FrameRequest request{id, compositor::viewSpecOf(CameraSpec{}, 32, 32), {}};
  request.slot = slot;
  EXPECT_TRUE(link.requestFrame(request));
  ReceivedFrame frame;
  EXPECT_EQ(link.receiveFrame(frame, 10000), FrameStatus::kOk) << link.lastError();
  EXPECT_TRUE(frame.error.empty()) << frame.error;
  std::vector<float> samples;
  for (const compositor::IntermediateImage& image : frame.images)
    samples.insert(samples.end(), image.samples().begin(), image.samples().end());
  return samples;
}

// The frame of `spec` alone, in slot 0 of its own group.
std::vector<float> aloneFrame(const std::string& spec) {
  test::LocalSession session(2);
  session.connection().uploadVolume(spec, {});
  session.connection().setParameters(RenderParameters{});
  std::vector<float> samples = frameOf(session.connection(), 1, 0);
  for (int s : session.finish()) EXPECT_EQ(s, 0);
  return samples;
}

TEST(VolumeSlots, EachSlotRendersItsOwnVolume) {
  const std::vector<float> sphere = aloneFrame(kSphere);
  const std::vector<float> fog = aloneFrame(kFog);
  ASSERT_NE(sphere, fog);
  test::LocalSession session(2);
  CompositorConnection& link = session.connection();
  link.uploadVolume(kSphere, {}, 0);
  link.uploadVolume(kFog, {}, 1);
  link.setParameters(RenderParameters{});
  // In turn, as a series steps: each slot keeps its volume (and its classified copies).
  EXPECT_EQ(frameOf(link, 1, 1), fog);
  EXPECT_EQ(frameOf(link, 2, 0), sphere);
  EXPECT_EQ(frameOf(link, 3, 1), fog);
  // Replacing slot 0 leaves slot 1 as it was.
  link.uploadVolume(kFog, {}, 0);
  EXPECT_EQ(frameOf(link, 4, 0), fog);
  EXPECT_EQ(frameOf(link, 5, 1), fog);
  for (int s : session.finish()) EXPECT_EQ(s, 0);
}

TEST(VolumeSlots, AFrameOfAnEmptySlotClosesTheSession) {
  test::LocalSession session(2);
  CompositorConnection& link = session.connection();
  link.uploadVolume(kSphere, {}, 0);
  link.setParameters(RenderParameters{});
  FrameRequest request{1, compositor::viewSpecOf(CameraSpec{}, 32, 32), {}};
  request.slot = 3;
  ASSERT_TRUE(link.requestFrame(request));
  ReceivedFrame frame;
  EXPECT_EQ(link.receiveFrame(frame, 10000), FrameStatus::kLost);
  EXPECT_NE(link.lastError().find("volume slot 3 holds no volume"), std::string::npos)
      << link.lastError();
  for (int s : session.finish()) EXPECT_EQ(s, 1);
}

// 256x256x64 uint8 is 4 MiB: one fits a 6 MiB budget, two do not. The refusal names the
// budget and the volume already held.
TEST(VolumeSlots, TheSlotsTogetherAreCountedAgainstTheBudget) {
  test::LocalSession session(2, test::LocalSession::Client::kConnection, stderr, uint64_t{6} << 20);
  CompositorConnection& link = session.connection();
  link.uploadVolume("synthetic:fog:256x256x64", {}, 0);
  std::string error;
  try {
    link.uploadVolume("synthetic:fog:256x256x64", {}, 1);
  } catch (const Error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("more than the memory budget of 6.0 MiB"), std::string::npos) << error;
  EXPECT_NE(error.find("the volume of slot 0"), std::string::npos) << error;
  for (int s : session.finish()) EXPECT_EQ(s, 1);
}

}  // namespace
}  // namespace sw::net
