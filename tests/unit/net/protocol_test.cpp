// The wire protocol. Oracles: a message decodes to exactly what was encoded (every field);
// each kind of malformed payload (truncated at every byte, trailing bytes, out-of-range and
// non-finite values) is one sw::Error naming the message and the field.

#include "net/protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "compositor/camera_matrices.h"
#include "core/error.h"
#include "net/compositor_client.h"
#include "net/sample_frame_reply.h"

namespace sw::net {
namespace {

namespace swc = sw::compositor;

// Every prefix of a valid payload is refused, and so is the payload with a byte appended.
template <class Decode>
void expectTruncationsRefused(const std::vector<uint8_t>& payload, Decode decode) {
  for (size_t n = 0; n < payload.size(); ++n) {
    const std::vector<uint8_t> prefix(payload.begin(), payload.begin() + static_cast<long>(n));
    EXPECT_THROW(decode(prefix), Error) << "prefix of " << n << " bytes";
  }
  std::vector<uint8_t> longer = payload;
  longer.push_back(0);
  EXPECT_THROW(decode(longer), Error);
}

// Where a parameters payload holds its codec byte: after the TF (u32 length and its bytes),
// interpolation (u8), quality and early termination (f64 each), opacity correction and
// classification (u8 each), slice samples (i64) and luminance (u8).
size_t codecByteOf(const RenderParameters& p) {
  return 4 + p.transferFunction.size() + 1 + 8 + 8 + 1 + 1 + 8 + 1;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Protocol, HelloRoundTripAndTruncations) {
  const Hello hello{"00112233445566778899aabbccddeeff", Role::kCompositor, 2, 3, 4, "node7"};
  const std::vector<uint8_t> bytes = encodeHello(hello);
  const Hello back = decodeHello(bytes);
  EXPECT_EQ(back.token, hello.token);
  EXPECT_EQ(back.role, hello.role);
  EXPECT_EQ(back.groupIndex, 2);
  EXPECT_EQ(back.groupCount, 3);
  EXPECT_EQ(back.groupSize, 4);
  EXPECT_EQ(back.host, "node7");
  expectTruncationsRefused(bytes, decodeHello);
  Hello bad = hello;
  bad.groupIndex = 3;  // index must be below the count
  EXPECT_NE(messageOf([&] { decodeHello(encodeHello(bad)); }).find("group index"),
            std::string::npos);
}

TEST(Protocol, ParametersRoundTripAndRanges) {
  RenderParameters p;
  p.transferFunction = "0:0:0:0:0,1:1:0.5:0.25:0.75";
  p.interpolation = swc::Interpolation::kNearest;
  p.quality = 1.75;
  p.earlyTermination = 0.95;
  p.opacityCorrection = swc::OpacityCorrection::kPerFrame;
  p.classification = swc::Classification::kPreIntegrated;
  p.sliceSamples = 3;
  p.luminance = false;
  p.codec = Codec::kZstdWindow;
  p.pixelFormat = PixelFormat::kFloat16;
  p.partition = swc::PartitionMode::kCost;
  p.encodeOnRanks = false;
  p.pipelineDepth = 3;
  const std::vector<uint8_t> bytes = encodeParameters(p);
  const RenderParameters back = decodeParameters(bytes);
  EXPECT_EQ(back.transferFunction, p.transferFunction);
  EXPECT_EQ(back.interpolation, p.interpolation);
  EXPECT_EQ(back.quality, p.quality);
  EXPECT_EQ(back.earlyTermination, p.earlyTermination);
  EXPECT_EQ(back.opacityCorrection, p.opacityCorrection);
  EXPECT_EQ(back.classification, p.classification);
  EXPECT_EQ(back.sliceSamples, 3);
  EXPECT_EQ(back.luminance, p.luminance);
  EXPECT_EQ(back.codec, p.codec);
  EXPECT_EQ(back.pixelFormat, p.pixelFormat);
  EXPECT_EQ(back.partition, p.partition);
  EXPECT_EQ(back.encodeOnRanks, p.encodeOnRanks);
  EXPECT_EQ(back.pipelineDepth, 3);
  expectTruncationsRefused(bytes, decodeParameters);
  for (double q : {0.0, -1.0, 17.0, std::nan(""), HUGE_VAL}) {
    RenderParameters bad = p;
    bad.quality = q;
    EXPECT_NE(messageOf([&] { decodeParameters(encodeParameters(bad)); }).find("quality"),
              std::string::npos)
        << q;
  }
  RenderParameters badDepth = p;
  badDepth.pipelineDepth = 9;
  EXPECT_NE(messageOf([&] { decodeParameters(encodeParameters(badDepth)); }).find("pipeline depth"),
            std::string::npos);
  std::vector<uint8_t> badCodec = bytes;
  badCodec[codecByteOf(p)] = 9;
  EXPECT_NE(messageOf([&] { decodeParameters(badCodec); }).find("codec"), std::string::npos);
}

// Protocol 4's fields, each at its bounds: every enumeration value and no value past the
// last, slice samples 0 (automatic) to the renderer's kMaxSliceSamples and nothing outside,
// luminance a strict boolean. Oracle: the decoder's contract (protocol.h); each bad byte
// must be refused with the field's name.
TEST(Protocol, ParametersCarryEveryCompositingKnobWithinItsBounds) {
  RenderParameters p;
  p.transferFunction = "ramp";
  for (const auto correction : {swc::OpacityCorrection::kOff, swc::OpacityCorrection::kPerFrame,
                                swc::OpacityCorrection::kPerRay})
    for (const auto classification :
         {swc::Classification::kPost, swc::Classification::kPreIntegrated})
      for (const int samples : {0, 1, 7, swc::kMaxSliceSamples})
        for (const bool luminance : {false, true}) {
          p.opacityCorrection = correction;
          p.classification = classification;
          p.sliceSamples = samples;
          p.luminance = luminance;
          const RenderParameters back = decodeParameters(encodeParameters(p));
          EXPECT_EQ(back.opacityCorrection, correction);
          EXPECT_EQ(back.classification, classification);
          EXPECT_EQ(back.sliceSamples, samples);
          EXPECT_EQ(back.luminance, luminance);
          const swc::CompositeOptions options = compositeOptionsOf(back);
          EXPECT_EQ(options.opacityCorrection, correction);
          EXPECT_EQ(options.classification, classification);
          EXPECT_EQ(options.sliceSamples, samples);
          EXPECT_EQ(options.luminance, luminance);
        }
  for (const int samples : {-1, swc::kMaxSliceSamples + 1, 1 << 30}) {
    RenderParameters bad = p;
    bad.sliceSamples = samples;
    EXPECT_NE(messageOf([&] { decodeParameters(encodeParameters(bad)); }).find("slice samples"),
              std::string::npos)
        << samples;
  }
  const std::vector<uint8_t> bytes = encodeParameters(p);
  const size_t correctionByte = codecByteOf(p) - 11, classificationByte = codecByteOf(p) - 10,
               luminanceByte = codecByteOf(p) - 1;
  const auto refusedWith = [&](size_t at, uint8_t value) {
    std::vector<uint8_t> bad = bytes;
    bad[at] = value;
    return messageOf([&] { decodeParameters(bad); });
  };
  EXPECT_NE(refusedWith(correctionByte, 3).find("opacity correction: 3 is unknown"),
            std::string::npos);
  EXPECT_NE(refusedWith(classificationByte, 2).find("classification: 2 is unknown"),
            std::string::npos);
  EXPECT_NE(refusedWith(luminanceByte, 2).find("luminance"), std::string::npos);
}

TEST(Protocol, FrameRequestRoundTripAndBadViews) {
  CameraSpec camera;
  camera.near = 0.5;
  FrameRequest request{77, swc::viewSpecOf(camera, 640, 480), swc::PixelWindow{10, 20, 300, 400}};
  const std::vector<uint8_t> bytes = encodeFrameRequest(request);
  const FrameRequest back = decodeFrameRequest(bytes);
  EXPECT_EQ(back.frameId, 77u);
  EXPECT_EQ(back.view.eyeWorld, request.view.eyeWorld);
  EXPECT_EQ(back.view.clipFromRelative, request.view.clipFromRelative);
  ASSERT_TRUE(back.view.halfSpaceRelative.has_value());
  EXPECT_EQ(*back.view.halfSpaceRelative, *request.view.halfSpaceRelative);
  EXPECT_EQ(back.view.width, 640);
  EXPECT_EQ(back.view.height, 480);
  ASSERT_TRUE(back.screenWindow.has_value());
  EXPECT_EQ(back.screenWindow->x1, 300);
  expectTruncationsRefused(bytes, decodeFrameRequest);

  FrameRequest nonFinite = request;
  nonFinite.view.clipFromRelative[1][2] = NAN;
  EXPECT_NE(messageOf([&] {
              decodeFrameRequest(encodeFrameRequest(nonFinite));
            }).find("clip from relative"),
            std::string::npos);
  FrameRequest outside = request;
  outside.screenWindow = swc::PixelWindow{0, 0, 641, 10};
  EXPECT_NE(
      messageOf([&] { decodeFrameRequest(encodeFrameRequest(outside)); }).find("screen window"),
      std::string::npos);
  FrameRequest huge = request;
  huge.view.width = kMaxImageExtent + 1;
  EXPECT_NE(messageOf([&] { decodeFrameRequest(encodeFrameRequest(huge)); }).find("width"),
            std::string::npos);
}

// A request's own quality (adaptive quality): absent and present round trip; out of (0, 16], or a
// value without its flag, is refused naming the quality. Oracle: the protocol's stated range.
TEST(Protocol, FrameRequestQualityRoundTripAndRange) {
  FrameRequest request{3, swc::viewSpecOf(CameraSpec{}, 64, 48), std::nullopt};
  EXPECT_FALSE(decodeFrameRequest(encodeFrameRequest(request)).quality.has_value());
  request.quality = 0.625;
  const std::vector<uint8_t> bytes = encodeFrameRequest(request);
  EXPECT_EQ(decodeFrameRequest(bytes).quality, 0.625);
  expectTruncationsRefused(bytes, decodeFrameRequest);
  for (const double bad : {0.0, -1.0, 16.5, double(NAN), double(INFINITY)}) {
    request.quality = bad;
    EXPECT_NE(messageOf([&] { decodeFrameRequest(encodeFrameRequest(request)); }).find("quality"),
              std::string::npos)
        << bad;
  }
  // The flag byte cleared under a value: the value must then be 0 (nothing hides in it).
  request.quality = 2.0;
  std::vector<uint8_t> flagless = encodeFrameRequest(request);
  flagless[flagless.size() - 17] = 0;  // the flag, then the value (8 bytes) and the slot (8)
  EXPECT_NE(messageOf([&] { decodeFrameRequest(flagless); }).find("quality"), std::string::npos);
}

// The volume slot of an upload and of a frame (sw-display --timepoint-step): 0 .. 255 round
// trip; -1 and kMaxVolumeSlots are refused naming the slot. Oracle: the protocol's stated limit.
TEST(Protocol, VolumeSlotRoundTripAndRange) {
  FrameRequest request{3, swc::viewSpecOf(CameraSpec{}, 64, 48), std::nullopt};
  VolumeBegin begin;
  begin.dims = {2, 2, 2};
  begin.byteSize = 8;
  for (const int slot : {0, 1, kMaxVolumeSlots - 1}) {
    request.slot = slot;
    begin.slot = slot;
    EXPECT_EQ(decodeFrameRequest(encodeFrameRequest(request)).slot, slot);
    EXPECT_EQ(decodeVolumeBegin(encodeVolumeBegin(begin)).slot, slot);
  }
  expectTruncationsRefused(encodeFrameRequest(request), decodeFrameRequest);
  expectTruncationsRefused(encodeVolumeBegin(begin), decodeVolumeBegin);
  for (const int bad : {-1, kMaxVolumeSlots}) {
    request.slot = bad;
    begin.slot = bad;
    EXPECT_NE(messageOf([&] { decodeFrameRequest(encodeFrameRequest(request)); }).find("slot"),
              std::string::npos)
        << bad;
    EXPECT_NE(messageOf([&] { decodeVolumeBegin(encodeVolumeBegin(begin)); }).find("slot"),
              std::string::npos)
        << bad;
  }
}

TEST(Protocol, VolumeBeginChecksSizes) {
  VolumeBegin begin;
  begin.spec = "/data/ct.nrrd";
  begin.type = volume::SampleType::kUint16;
  begin.dims = {10, 20, 30};
  begin.spacing = {1.0, 0.5, 2.0};
  begin.info.source = "/data/ct.nrrd";
  begin.info.format = "nrrd";
  begin.byteSize = 10 * 20 * 30 * 2;
  const std::vector<uint8_t> bytes = encodeVolumeBegin(begin);
  const VolumeBegin back = decodeVolumeBegin(bytes);
  EXPECT_EQ(back.dims, begin.dims);
  EXPECT_EQ(back.spacing, begin.spacing);
  EXPECT_EQ(back.type, begin.type);
  EXPECT_EQ(back.info.format, "nrrd");
  EXPECT_TRUE(back.order.identity());
  expectTruncationsRefused(bytes, decodeVolumeBegin);
  // --orientation header's axis order travels as sent; a repeated axis is refused.
  VolumeBegin ordered = begin;
  ordered.order.fileAxis = {2, 0, 1};
  ordered.order.flip = {false, true, false};
  const VolumeBegin orderedBack = decodeVolumeBegin(encodeVolumeBegin(ordered));
  EXPECT_EQ(orderedBack.order.fileAxis, ordered.order.fileAxis);
  EXPECT_EQ(orderedBack.order.flip, ordered.order.flip);
  VolumeBegin repeated = begin;
  repeated.order.fileAxis = {0, 0, 1};
  EXPECT_NE(messageOf([&] { decodeVolumeBegin(encodeVolumeBegin(repeated)); }).find("twice"),
            std::string::npos);
  VolumeBegin wrongSize = begin;
  wrongSize.byteSize += 1;
  EXPECT_NE(messageOf([&] { decodeVolumeBegin(encodeVolumeBegin(wrongSize)); }).find("byte size"),
            std::string::npos);
  VolumeBegin overflow = begin;
  overflow.dims = {int64_t{1} << 31, int64_t{1} << 31, int64_t{1} << 31};
  EXPECT_THROW(decodeVolumeBegin(encodeVolumeBegin(overflow)), Error);
  VolumeBegin badSpacing = begin;
  badSpacing.spacing.y = 0.0;
  EXPECT_NE(messageOf([&] { decodeVolumeBegin(encodeVolumeBegin(badSpacing)); }).find("spacing"),
            std::string::npos);
}

TEST(Protocol, FrameReplyRoundTripAndBounds) {
  const FrameReply reply = sampleFrameReply();
  const std::vector<uint8_t> bytes = encodeFrameReply(reply);
  const FrameReply back = decodeFrameReply(bytes);
  EXPECT_EQ(back.frameId, 9u);
  ASSERT_EQ(back.plan.parts.size(), 1u);
  EXPECT_EQ(back.plan.parts[0].shearI, 0.25);
  EXPECT_EQ(back.plan.parts[0].screenFromIntermediate, glm::dmat3(2.0));
  ASSERT_EQ(back.parts.size(), 1u);
  ASSERT_EQ(back.parts[0].segments.size(), 1u);
  EXPECT_EQ(back.parts[0].segments[0].bytes, reply.parts[0].segments[0].bytes);
  ASSERT_EQ(back.reports.size(), 1u);
  EXPECT_EQ(back.reports[0].compositeMs, 1.5);
  EXPECT_EQ(back.groupMs, 3.0);
  expectTruncationsRefused(bytes,
                           [](const std::vector<uint8_t>& b) { return decodeFrameReply(b); });

  FrameReply outside = reply;
  outside.parts[0].segments[0].window = {0, 0, 4, 2};  // starts outside the region
  EXPECT_NE(messageOf([&] { decodeFrameReply(encodeFrameReply(outside)); }).find("segment window"),
            std::string::npos);
  FrameReply tooManyBytes = reply;
  tooManyBytes.parts[0].segments[0].bytes.resize(8 * 16 + 1);  // a raw 4x2 window holds 128
  EXPECT_NE(
      messageOf([&] { decodeFrameReply(encodeFrameReply(tooManyBytes)); }).find("segment bytes"),
      std::string::npos);
  FrameReply hugeImage = reply;
  hugeImage.plan.parts[0].imageWidth = kMaxImageExtent;
  hugeImage.plan.parts[0].imageHeight = kMaxImageExtent;
  EXPECT_NE(
      messageOf([&] { decodeFrameReply(encodeFrameReply(hugeImage)); }).find("over the limit"),
      std::string::npos);
  FrameReply error;
  error.frameId = 4;
  error.error = "view matrix is not finite";
  EXPECT_EQ(decodeFrameReply(encodeFrameReply(error)).error, error.error);
}

TEST(Protocol, LuminanceAlphaReplyRoundTripsWithItsTint) {
  // Oracle: the reply as encoded; its segments come back marked with the reply's layout
  // (EncodedSegment::layout is not on the wire), and the byte limit is the layout's: a raw
  // 4x2 luminance-alpha window holds 8 x 8 = 64 bytes.
  const FrameReply reply = sampleFrameReply(swc::PixelLayout::kLuminanceAlpha);
  ASSERT_EQ(reply.parts[0].segments[0].bytes.size(), 64u);
  const std::vector<uint8_t> bytes = encodeFrameReply(reply);
  const FrameReply back = decodeFrameReply(bytes);
  EXPECT_EQ(back.layout, swc::PixelLayout::kLuminanceAlpha);
  EXPECT_EQ(back.tint, glm::vec3(1.0f, 0.625f, 0.0f));
  ASSERT_EQ(back.parts.size(), 1u);
  ASSERT_EQ(back.parts[0].segments.size(), 1u);
  EXPECT_EQ(back.parts[0].segments[0].layout, swc::PixelLayout::kLuminanceAlpha);
  EXPECT_EQ(back.parts[0].segments[0].bytes, reply.parts[0].segments[0].bytes);
  expectTruncationsRefused(bytes,
                           [](const std::vector<uint8_t>& b) { return decodeFrameReply(b); });
  // An RGBA reply decodes with RGBA segments and a white tint, into a reused reply too.
  FrameReply reused = back;
  decodeFrameReply(encodeFrameReply(sampleFrameReply()), reused);
  EXPECT_EQ(reused.layout, swc::PixelLayout::kRgba);
  EXPECT_EQ(reused.tint, glm::vec3(1.0f));
  EXPECT_EQ(reused.parts[0].segments[0].layout, swc::PixelLayout::kRgba);

  FrameReply tooManyBytes = reply;
  tooManyBytes.parts[0].segments[0].bytes.resize(64 + 1);
  EXPECT_NE(messageOf([&] {
              decodeFrameReply(encodeFrameReply(tooManyBytes));
            }).find("segment bytes: length 65 over the limit of 64"),
            std::string::npos);
}

TEST(Protocol, FrameReplyRefusesBadLayoutOrTint) {
  // Oracle: the layout byte must name a PixelLayout; each tint channel must be finite and in
  // [0, 1]; the error names the field.
  FrameReply badLayout = sampleFrameReply(swc::PixelLayout::kLuminanceAlpha);
  badLayout.layout = static_cast<swc::PixelLayout>(2);
  EXPECT_NE(messageOf([&] {
              decodeFrameReply(encodeFrameReply(badLayout));
            }).find("frame reply: pixel layout: 2 is unknown"),
            std::string::npos);
  badLayout.layout = static_cast<swc::PixelLayout>(255);
  EXPECT_NE(messageOf([&] {
              decodeFrameReply(encodeFrameReply(badLayout));
            }).find("pixel layout: 255 is unknown"),
            std::string::npos);
  for (const glm::vec3 tint : {glm::vec3(1.5f, 0.0f, 0.0f), glm::vec3(0.0f, -0.25f, 1.0f),
                               glm::vec3(1.0f, 1.0f, 1.0001f), glm::vec3(NAN, 1.0f, 1.0f),
                               glm::vec3(1.0f, INFINITY, 1.0f), glm::vec3(0.5f, 0.5f, -INFINITY)}) {
    FrameReply bad = sampleFrameReply(swc::PixelLayout::kLuminanceAlpha);
    bad.tint = tint;
    const std::string message = messageOf([&] { decodeFrameReply(encodeFrameReply(bad)); });
    EXPECT_NE(message.find("frame reply"), std::string::npos) << message;
    EXPECT_NE(message.find("tint"), std::string::npos)
        << tint.x << " " << tint.y << " " << tint.z << ": " << message;
  }
  FrameReply edges = sampleFrameReply(swc::PixelLayout::kLuminanceAlpha);
  edges.tint = {0.0f, 1.0f, 0.0f};
  EXPECT_EQ(decodeFrameReply(encodeFrameReply(edges)).tint, edges.tint);
}

TEST(Protocol, DecodedImagesTakeTheReplysLayoutAndTint) {
  // Oracle: the source images. One ReceivedFrame goes through RGBA, RGBA again (reused: only
  // the last windows cleared), luminance-alpha (same size), luminance-alpha twice more (reused)
  // and RGBA again, the touched pixels moving each time; each decode must equal its source
  // exactly (a stale pixel from the other layout, or a window not cleared, would show), with
  // the reply's layout and tint.
  const auto source = [](swc::PixelLayout layout, int shift) {
    swc::IntermediateImage image(6, 4, layout);
    const int c = image.channels();
    for (int x = 1 + shift; x < 4 + shift; ++x)
      for (int k = 0; k < c; ++k)
        image.rowData(1 + shift)[x * c + k] = 0.125f * static_cast<float>(k + 1);
    if (layout == swc::PixelLayout::kLuminanceAlpha) image.setTint({0.5f, 1.0f, 0.25f});
    return image;
  };
  const auto replyOf = [](const swc::IntermediateImage& image, Codec codec) {
    FrameReply reply = sampleFrameReply(image.layout());
    reply.codec = codec;
    reply.tint = image.layout() == swc::PixelLayout::kRgba ? glm::vec3(1.0f) : image.tint();
    reply.parts[0].region = {0, 0, 6, 4};
    reply.parts[0].segments = {encodeRegion(image, {0, 0, 6, 4}, codec, PixelFormat::kFloat32)};
    return decodeFrameReply(encodeFrameReply(reply));
  };
  for (const Codec codec : {Codec::kRaw, Codec::kRleWindow, Codec::kZstdWindow}) {
    ReceivedFrame frame;
    CodecScratch scratch;
    for (const auto& [layout, shift] :
         {std::pair{swc::PixelLayout::kRgba, 0}, std::pair{swc::PixelLayout::kRgba, 2},
          std::pair{swc::PixelLayout::kLuminanceAlpha, 1},
          std::pair{swc::PixelLayout::kLuminanceAlpha, 2},
          std::pair{swc::PixelLayout::kLuminanceAlpha, 0}, std::pair{swc::PixelLayout::kRgba, 1}}) {
      const swc::IntermediateImage image = source(layout, shift);
      decodeFrameImages(replyOf(image, codec), frame, scratch);
      ASSERT_EQ(frame.images.size(), 1u);
      const swc::IntermediateImage& got = frame.images[0];
      EXPECT_EQ(got.layout(), layout) << codecName(codec);
      if (layout == swc::PixelLayout::kLuminanceAlpha) {
        EXPECT_EQ(got.tint(), image.tint()) << codecName(codec);
      }
      EXPECT_EQ(got.samples(), image.samples()) << codecName(codec) << " shift " << shift;
    }
  }
}

}  // namespace
}  // namespace sw::net
