#pragma once
// One small, valid frame reply (a 6x4 single-part plan, one encoded window, one rank report),
// shared by the protocol unit tests and the fuzz seed generator (tests/fuzz/seed_corpus.cpp)
// so that both start from the same well-formed message. RGBA puts one pixel at (3, 2); the
// two-channel layout puts the same pixel there with a tint, as the luminance path sends it
// (docs/performance.md, "The luminance path").

#include "compositor/intermediate_image.h"
#include "net/codec.h"
#include "net/protocol.h"

namespace sw::net {

inline FrameReply sampleFrameReply(compositor::PixelLayout layout = compositor::PixelLayout::kRgba,
                                   Codec codec = Codec::kRaw) {
  FrameReply reply;
  reply.frameId = 9;
  compositor::Factorization f;
  f.imageWidth = 6;
  f.imageHeight = 4;
  f.shearI = 0.25;
  f.screenFromIntermediate = glm::dmat3(2.0);
  reply.plan.parts = {f};
  reply.plan.single = true;
  reply.plan.partOfPyramid = {0, -1, -1, -1, -1, -1};
  reply.codec = codec;
  reply.layout = layout;
  compositor::IntermediateImage image(6, 4, layout);
  if (layout == compositor::PixelLayout::kRgba) {
    image.row(2)[3] = glm::vec4(0.5f, 0.25f, 0.125f, 0.75f);
  } else {
    reply.tint = {1.0f, 0.625f, 0.0f};
    image.setTint(reply.tint);
    image.rowData(2)[3 * 2] = 0.5f;
    image.rowData(2)[3 * 2 + 1] = 0.75f;
  }
  EncodedPart part{6, 4, {1, 1, 5, 3}, {}};
  part.segments.push_back(encodeRegion(image, {1, 1, 5, 3}, codec, PixelFormat::kFloat32));
  reply.parts = {part};
  compositor::RankReport report;
  report.rows = 4;
  report.compositeMs = 1.5;
  reply.reports = {report};
  reply.groupMs = 3.0;
  return reply;
}

}  // namespace sw::net
