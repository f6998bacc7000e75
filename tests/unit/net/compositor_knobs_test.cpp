// The compositing knobs that protocol 4 added to the parameters -- pre-integrated
// classification, slice samples, per-frame opacity correction, luminance off -- reach every
// rank: a group of 1 or 3 rank threads serves each setting, and every decoded intermediate
// image and the warped screen must equal the single-process renderer's (renderFrame with the
// same CompositeOptions) bit for bit. Oracle: renderFrame, itself checked against the
// reference ray caster (tests/unit/compositor); float32 rle-window is lossless and the ranks
// composite each scanline as one process does, so there is no tolerance. Not vacuous: for
// every setting the serial image differs from the one the ranks would composite if they
// ignored the new field (checked first), so a server that drops a field fails here.
//
// The memory budget counts what the frame builds for these knobs: after a post-classified
// frame has built the cell-run copy, a pre-integrated one adds the slab-run copy and the
// pre-integration table (compositor/frame_memory.h). With a budget between the two totals the
// pre-integrated frame is an error reply naming the slab copy, and the session goes on.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "compositor/frame_memory.h"
#include "compositor/frame_renderer.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "frame_compare.h"
#include "local_session.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace sw::net {
namespace {

namespace swc = sw::compositor;

constexpr const char* kVolume = "synthetic:engine:64x64x28";
// Every colour a multiple of (1, 0.5, 0.25): the renderer's luminance path applies unless
// luminance is off.
constexpr const char* kOneHueTf = "0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.5:0.25:0.3,1:0.8:0.4:0.2:0.9";
constexpr int kSize = 96;

using test::orbitCamera;
using test::sameBits;

struct Knob {
  std::string name;
  swc::CompositeOptions options;
  // What ranks that ignored the field would composite (the defaults in its place).
  std::vector<swc::CompositeOptions> ignored;
};

swc::CompositeOptions with(swc::Classification classification, int samples,
                           swc::OpacityCorrection correction, bool luminance) {
  swc::CompositeOptions o;
  o.classification = classification;
  o.sliceSamples = samples;
  o.opacityCorrection = correction;
  o.luminance = luminance;
  return o;
}

std::vector<Knob> knobs() {
  using C = swc::Classification;
  using O = swc::OpacityCorrection;
  const swc::CompositeOptions plain = with(C::kPost, 0, O::kPerRay, true);
  return {
      {"pre-integrated", with(C::kPreIntegrated, 0, O::kPerRay, true), {plain}},
      {"slice samples 3", with(C::kPost, 3, O::kPerRay, true), {plain}},
      {"pre-integrated, slice samples 3",
       with(C::kPreIntegrated, 3, O::kPerRay, true),
       {with(C::kPost, 3, O::kPerRay, true), with(C::kPreIntegrated, 0, O::kPerRay, true)}},
      {"opacity correction per frame", with(C::kPost, 0, O::kPerFrame, true), {plain}},
      {"luminance off", with(C::kPost, 0, O::kPerRay, false), {plain}},
  };
}

RenderParameters parametersOf(const swc::CompositeOptions& o) {
  RenderParameters p;
  p.transferFunction = kOneHueTf;
  p.opacityCorrection = o.opacityCorrection;
  p.classification = o.classification;
  p.sliceSamples = o.sliceSamples;
  p.luminance = o.luminance;
  return p;
}

struct Serial {
  volume::Volume volume = volume::loadVolume(kVolume, {});
  volume::TransferFunction tf = volume::TransferFunction::parse(kOneHueTf);
  swc::ShearWarpRenderer renderer{volume, tf};
  swc::FrameBuffers buffers;
  swc::FrameResult render(const CameraSpec& camera, const swc::CompositeOptions& options) {
    swc::FrameSettings settings;
    settings.width = settings.height = kSize;
    settings.options = options;
    return swc::renderFrame(renderer, camera, settings, buffers);
  }
};

// The views: from outside, and from inside the volume (a plan of several parts, each with its
// own per-frame correction).
const std::vector<CameraSpec>& views() {
  static const std::vector<CameraSpec> cameras = {orbitCamera(30.0), orbitCamera(20.0, 0.2)};
  return cameras;
}

bool sameImages(const std::vector<swc::IntermediateImage>& a,
                const std::vector<swc::IntermediateImage>& b) {
  if (a.size() != b.size()) return false;
  for (size_t p = 0; p < a.size(); ++p)
    if (!sameBits(a[p], b[p])) return false;
  return true;
}

TEST(CompositorKnobs, EveryKnobTheSerialImageDependsOnChangesIt) {
  Serial serial;
  for (const Knob& knob : knobs())
    for (const CameraSpec& camera : views()) {
      serial.render(camera, knob.options);
      const std::vector<swc::IntermediateImage> chosen = serial.buffers.intermediate;
      for (const swc::CompositeOptions& ignored : knob.ignored) {
        serial.render(camera, ignored);
        EXPECT_FALSE(sameImages(chosen, serial.buffers.intermediate))
            << knob.name << ": ignoring it must show, or the session test below cannot fail";
      }
    }
}

class CompositorKnobRanks : public testing::TestWithParam<int> {};

TEST_P(CompositorKnobRanks, RanksCompositeEveryKnobAsOneProcessDoes) {
  const int ranks = GetParam();
  Serial serial;
  test::LocalSession session(ranks);
  CompositorConnection& link = session.connection();
  link.uploadVolume(kVolume, {});
  uint64_t id = 0;
  for (const Knob& knob : knobs()) {
    link.setParameters(parametersOf(knob.options));
    for (const CameraSpec& camera : views()) {
      const swc::FrameResult expected = serial.render(camera, knob.options);
      ASSERT_GT(expected.stats.samples, 1000) << "the view must show the volume";
      ASSERT_TRUE(link.requestFrame({++id, swc::viewSpecOf(camera, kSize, kSize), {}}));
      ReceivedFrame frame;
      ASSERT_EQ(link.receiveFrame(frame, 30000), FrameStatus::kOk) << link.lastError();
      ASSERT_TRUE(frame.error.empty()) << frame.error;
      ASSERT_EQ(frame.images.size(), serial.buffers.intermediate.size()) << knob.name;
      for (size_t p = 0; p < frame.images.size(); ++p)
        EXPECT_TRUE(sameBits(frame.images[p], serial.buffers.intermediate[p]))
            << knob.name << ", ranks " << ranks << ", frame " << id << ", part " << p;
      const Image warped =
          swc::warpPlanToScreen(frame.plan, frame.images, kSize, kSize, glm::dvec3(0.0));
      EXPECT_TRUE(sameBits(warped, serial.buffers.screen)) << knob.name << ", ranks " << ranks;
    }
  }
  for (const int s : session.finish()) EXPECT_EQ(s, 0);
}

INSTANTIATE_TEST_SUITE_P(Ranks, CompositorKnobRanks, testing::Values(1, 3));

uint64_t totalOf(const std::vector<volume::MemoryItem>& items) {
  uint64_t bytes = 0;
  for (const volume::MemoryItem& item : items) bytes += item.bytes;
  return bytes;
}

TEST(CompositorKnobs, TheMemoryBudgetCountsWhatPreIntegrationBuilds) {
  const CameraSpec camera = orbitCamera(30.0);
  const swc::CompositeOptions post;
  swc::CompositeOptions pre;
  pre.classification = swc::Classification::kPreIntegrated;
  // The totals the group will check, from a renderer in the state a rank is in: before its
  // first frame (the copy counted at its bound) and after one post-classified frame (its
  // cell-run copy built and measured).
  Serial serial;
  const swc::FramePlan plan = swc::planFrame(swc::viewSpecOf(camera, kSize, kSize),
                                             serial.volume.dims(), serial.volume.spacing(), 1.0);
  const auto total = [&](const swc::CompositeOptions& options) {
    return totalOf(swc::frameMemoryItems(
        serial.renderer, plan.plan, serial.renderer.intermediateLayout(options), 0, 0, options));
  };
  const uint64_t postFirst = total(post);
  serial.render(camera, post);
  const uint64_t postBytes = std::max(postFirst, total(post)), preBytes = total(pre);
  ASSERT_GT(preBytes, postBytes) << "the slab copy and table must count";
  const uint64_t budget = (postBytes + preBytes) / 2;

  test::LocalSession session(2, test::LocalSession::Client::kConnection, stderr, budget);
  CompositorConnection& link = session.connection();
  link.uploadVolume(kVolume, {});
  ReceivedFrame frame;
  const auto frameWith = [&](uint64_t id, const swc::CompositeOptions& options) {
    link.setParameters(parametersOf(options));
    EXPECT_TRUE(link.requestFrame({id, swc::viewSpecOf(camera, kSize, kSize), {}}));
    EXPECT_EQ(link.receiveFrame(frame, 30000), FrameStatus::kOk) << link.lastError();
    EXPECT_EQ(frame.frameId, id);
  };
  frameWith(1, post);
  EXPECT_TRUE(frame.error.empty()) << frame.error;
  frameWith(2, pre);
  EXPECT_NE(frame.error.find("more than the memory budget"), std::string::npos) << frame.error;
  EXPECT_NE(frame.error.find("slab runs"), std::string::npos) << frame.error;
  // The session goes on: the post-classified view still fits.
  frameWith(3, post);
  EXPECT_TRUE(frame.error.empty()) << frame.error;
  for (const int s : session.finish()) EXPECT_EQ(s, 0);
}

}  // namespace
}  // namespace sw::net
