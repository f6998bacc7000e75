// Distributed equals serial, without mpirun: a group of 1 to 4 rank threads serves frames
// over loopback, and every decoded intermediate image and the warped screen image must equal
// the single-process renderer's (renderFrame) bit for bit, for every partition mode, codec
// and encoding place. Oracle: renderFrame, itself checked against the reference ray caster
// (tests/unit/compositor); float32 codecs are lossless, so any difference is a bug.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "compositor/frame_renderer.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "frame_compare.h"
#include "local_session.h"
#include "test_support.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace sw::net {
namespace {

namespace swc = sw::compositor;

constexpr const char* kVolume = "synthetic:engine:64x64x28";
constexpr const char* kTf = test::kSessionTf;

using test::orbitCamera;
using test::sameBits;

struct Serial {
  volume::Volume volume = volume::loadVolume(kVolume, {});
  volume::TransferFunction tf = volume::TransferFunction::parse(kTf);
  swc::ShearWarpRenderer renderer{volume, tf};
  swc::FrameBuffers buffers;
  swc::FrameResult render(const CameraSpec& camera, int size) {
    swc::FrameSettings settings;
    settings.width = settings.height = size;
    return swc::renderFrame(renderer, camera, settings, buffers);
  }
};

RenderParameters parametersFor(Codec codec, swc::PartitionMode partition, bool encodeOnRanks) {
  RenderParameters p;
  p.transferFunction = kTf;
  p.codec = codec;
  p.partition = partition;
  p.encodeOnRanks = encodeOnRanks;
  return p;
}

class SessionMatrix : public testing::TestWithParam<int> {};

TEST_P(SessionMatrix, EveryCodecAndPartitionReproducesTheSerialImage) {
  const int ranks = GetParam();
  Serial serial;
  test::LocalSession session(ranks);
  CompositorConnection& link = session.connection();
  const VolumeReady ready = link.uploadVolume(kVolume, {});
  EXPECT_EQ(ready.dims, serial.volume.dims());
  EXPECT_EQ(ready.note, serial.volume.info.note);
  uint64_t id = 0;
  for (Codec codec :
       {Codec::kRaw, Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window, Codec::kZstdWindow}) {
    for (swc::PartitionMode partition : {swc::PartitionMode::kEqual, swc::PartitionMode::kCost}) {
      for (bool onRanks : {false, true}) {
        link.setParameters(parametersFor(codec, partition, onRanks));
        // Three frames: the cost partition only differs from the equal one from frame 2 on.
        // The third view puts the eye inside the volume (a split view with several parts).
        for (int f = 0; f < 3; ++f) {
          const CameraSpec camera = f < 2 ? orbitCamera(37.0 * f + 10.0) : orbitCamera(20.0, 0.2);
          const int size = 96;
          const swc::FrameResult expected = serial.render(camera, size);
          // The oracle is not trivial: content on screen, and the inside view is split.
          ASSERT_GT(expected.stats.samples, 1000);
          if (f == 2) {
            ASSERT_GT(expected.plan.parts.size(), 1u);
          }
          ASSERT_TRUE(link.requestFrame({++id, swc::viewSpecOf(camera, size, size), {}}));
          ReceivedFrame frame;
          ASSERT_EQ(link.receiveFrame(frame, 20000), FrameStatus::kOk) << link.lastError();
          ASSERT_TRUE(frame.error.empty()) << frame.error;
          EXPECT_EQ(frame.frameId, id);
          ASSERT_EQ(frame.images.size(), serial.buffers.intermediate.size());
          for (size_t p = 0; p < frame.images.size(); ++p)
            EXPECT_TRUE(sameBits(frame.images[p], serial.buffers.intermediate[p]))
                << codecName(codec) << " " << swc::partitionModeName(partition) << " ranks "
                << ranks << " on ranks " << onRanks << " frame " << f << " part " << p;
          const Image warped =
              swc::warpPlanToScreen(frame.plan, frame.images, size, size, glm::dvec3(0.0));
          EXPECT_TRUE(sameBits(warped, serial.buffers.screen));
          ASSERT_EQ(frame.reports.size(), static_cast<size_t>(ranks));
          int64_t rows = 0;
          for (const swc::RankReport& r : frame.reports) rows += r.rows;
          int64_t expectedRows = 0;
          for (const swc::Factorization& part : expected.plan.parts)
            expectedRows += part.imageHeight;
          EXPECT_EQ(rows, expectedRows);
        }
      }
    }
  }
  const std::vector<int> status = session.finish();
  for (int s : status) EXPECT_EQ(s, 0);
}

INSTANTIATE_TEST_SUITE_P(Ranks, SessionMatrix, testing::Values(1, 2, 3, 4));

// A one-hue transfer function (every colour a multiple of (1, 0.5, 0.25)): the renderer
// composites luminance-alpha images, and they must cross the protocol as they are, layout
// and tint included, for every codec, both encoding places and both pixel formats. Oracle:
// renderFrame; float32 bit for bit, float16 within the half rounding of each sample.
TEST(Session, LuminanceAlphaFramesArriveWithTheirLayoutAndTint) {
  constexpr const char* kOneHueTf = "0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.5:0.25:0.3,1:0.8:0.4:0.2:0.9";
  struct {
    volume::Volume volume = volume::loadVolume(kVolume, {});
    volume::TransferFunction tf = volume::TransferFunction::parse(kOneHueTf);
  } data;
  swc::ShearWarpRenderer renderer(data.volume, data.tf);
  swc::FrameBuffers buffers;
  const int size = 80;
  const CameraSpec camera = orbitCamera(30.0);
  swc::FrameSettings settings;
  settings.width = settings.height = size;
  swc::renderFrame(renderer, camera, settings, buffers);
  ASSERT_FALSE(buffers.intermediate.empty());
  ASSERT_EQ(buffers.intermediate[0].layout(), swc::PixelLayout::kLuminanceAlpha)
      << "the premise: a one-hue TF composites luminance-alpha";
  EXPECT_EQ(buffers.intermediate[0].tint(), glm::vec3(1.0f, 0.5f, 0.25f));
  for (const int ranks : {1, 3}) {
    test::LocalSession session(ranks);
    CompositorConnection& link = session.connection();
    link.uploadVolume(kVolume, {});
    uint64_t id = 0;
    for (const PixelFormat format : {PixelFormat::kFloat32, PixelFormat::kFloat16})
      for (const Codec codec : {Codec::kRaw, Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window,
                                Codec::kZstdWindow})
        for (const bool onRanks : {false, true}) {
          RenderParameters p = parametersFor(codec, swc::PartitionMode::kEqual, onRanks);
          p.transferFunction = kOneHueTf;
          p.pixelFormat = format;
          link.setParameters(p);
          ASSERT_TRUE(link.requestFrame({++id, swc::viewSpecOf(camera, size, size), {}}));
          ReceivedFrame frame;
          ASSERT_EQ(link.receiveFrame(frame, 20000), FrameStatus::kOk) << link.lastError();
          ASSERT_TRUE(frame.error.empty()) << frame.error;
          const std::string name = std::string(codecName(codec)) + " " + pixelFormatName(format) +
                                   " ranks " + std::to_string(ranks) + " on ranks " +
                                   std::to_string(onRanks);
          ASSERT_EQ(frame.images.size(), buffers.intermediate.size()) << name;
          for (size_t i = 0; i < frame.images.size(); ++i) {
            const swc::IntermediateImage& got = frame.images[i];
            const swc::IntermediateImage& want = buffers.intermediate[i];
            if (format == PixelFormat::kFloat32) {
              EXPECT_TRUE(sameBits(got, want)) << name << " part " << i;
              continue;
            }
            ASSERT_EQ(got.layout(), want.layout()) << name;
            EXPECT_EQ(got.tint(), want.tint()) << name;
            ASSERT_EQ(got.samples().size(), want.samples().size()) << name;
            int bad = 0;
            for (size_t k = 0; k < want.samples().size(); ++k) {
              const double w = want.samples()[k], g = got.samples()[k];
              if (std::fabs(g - w) > std::ldexp(std::fabs(w), -11) + std::ldexp(1.0, -24)) ++bad;
            }
            EXPECT_EQ(bad, 0) << name << " part " << i;
          }
          if (format == PixelFormat::kFloat32) {
            const Image warped =
                swc::warpPlanToScreen(frame.plan, frame.images, size, size, glm::dvec3(0.0));
            EXPECT_TRUE(sameBits(warped, buffers.screen)) << name;
          }
        }
    for (const int s : session.finish()) EXPECT_EQ(s, 0);
  }
}

// A file volume that converts on loading (float64 with overflow and NaN) arrives as loading
// it here would make it: same note, same pixels. Oracle: loadVolume + renderFrame.
TEST(Session, StreamedConversionsArriveAsLoadingWouldMakeThem) {
  test::ScratchDir scratch;
  const std::string path = scratch.file("values.nrrd");
  std::string bytes =
      "NRRD0004\ntype: double\ndimension: 3\nsizes: 8 7 6\nencoding: raw\nendian: little\n\n";
  for (int i = 0; i < 8 * 7 * 6; ++i) {
    double v = std::sin(i * 0.37) * 100.0;
    if (i == 5) v = 1e300;  // beyond float32: +Inf
    if (i == 77) v = std::nan("");
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  test::writeText(path, bytes);
  const volume::Volume local = volume::loadVolume(path, {});
  ASSERT_FALSE(local.info.note.empty());
  test::LocalSession session(2);
  CompositorConnection& link = session.connection();
  const VolumeReady ready = link.uploadVolume(path, {});
  EXPECT_EQ(ready.note, local.info.note);
  EXPECT_EQ(ready.type, volume::SampleType::kFloat32);
  RenderParameters p;
  p.transferFunction = kTf;
  link.setParameters(p);
  const CameraSpec camera = orbitCamera(25.0);
  swc::ShearWarpRenderer renderer(local, volume::TransferFunction::parse(kTf));
  swc::FrameBuffers buffers;
  swc::FrameSettings settings;
  settings.width = settings.height = 64;
  swc::renderFrame(renderer, camera, settings, buffers);
  ASSERT_TRUE(link.requestFrame({1, swc::viewSpecOf(camera, 64, 64), {}}));
  ReceivedFrame frame;
  ASSERT_EQ(link.receiveFrame(frame, 20000), FrameStatus::kOk) << link.lastError();
  ASSERT_EQ(frame.images.size(), buffers.intermediate.size());
  for (size_t i = 0; i < frame.images.size(); ++i)
    EXPECT_TRUE(sameBits(frame.images[i], buffers.intermediate[i]));
}

}  // namespace
}  // namespace sw::net
