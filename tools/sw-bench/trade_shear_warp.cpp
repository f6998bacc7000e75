// One shear-warp setting of sw-bench trade: see trade_shear_warp.h.

#include "sw-bench/trade_shear_warp.h"

#include "bench_support.h"
#include "compositor/frame_renderer.h"
#include "core/stopwatch.h"
#include "net/codec.h"

namespace sw::bench {
namespace {

compositor::FrameSettings frameSettingsOf(const TradeKnobs& knobs, const FrameLoop& loop) {
  compositor::FrameSettings s;
  s.width = loop.width;
  s.height = loop.height;
  s.quality = knobs.quality;
  s.options.interpolation = knobs.interpolation;
  s.options.earlyTermination = static_cast<float>(knobs.earlyTermination);
  s.options.opacityCorrection = knobs.opacityCorrection;
  s.options.luminance = knobs.luminance;
  s.threads = loop.threads;
  return s;
}

// The display side of a compositor reply, kept across frames as a display keeps it.
struct WireRoundTrip {
  std::vector<compositor::IntermediateImage> decoded;
  net::EncodedSegment segment;
  net::CodecScratch scratch;

  // Encodes and decodes every part's image, then warps the decoded ones into buffers.screen.
  // Returns the encode and decode milliseconds (not the warp's: see the header).
  double run(const compositor::FrameResult& frame, compositor::FrameBuffers& buffers,
             net::PixelFormat format) {
    const Stopwatch clock;
    decoded.resize(buffers.intermediate.size());
    for (size_t p = 0; p < buffers.intermediate.size(); ++p) {
      const compositor::IntermediateImage& image = buffers.intermediate[p];
      const compositor::PixelWindow whole{0, 0, image.width(), image.height()};
      net::encodeRegion(image, whole, net::Codec::kRleWindow, format, segment, scratch);
      decoded[p].resize(image.width(), image.height(), image.layout());
      decoded[p].setTint(image.tint());
      net::decodeSegment(segment, net::Codec::kRleWindow, format, decoded[p], scratch);
    }
    const double ms = clock.elapsedMs();
    compositor::warpPlanToScreen(frame.plan, decoded, glm::dvec3(0.0), buffers.screen,
                                 buffers.pool.get());
    return ms;
  }
};

}  // namespace

ViewFrames measureShearWarp(compositor::ShearWarpRenderer& renderer, const TradeView& view,
                            const TradeKnobs& knobs, const FrameLoop& loop) {
  const compositor::FrameSettings settings = frameSettingsOf(knobs, loop);
  const bool wire = knobs.format != WireFormat::kNone;
  const net::PixelFormat format =
      knobs.format == WireFormat::kFloat16 ? net::PixelFormat::kFloat16 : net::PixelFormat::kFloat32;
  compositor::FrameBuffers buffers;
  WireRoundTrip roundTrip;
  ViewFrames out;
  std::vector<double> ms;
  for (int pass = 0; pass <= loop.repeats; ++pass)
    for (int f = 0; f < loop.frames; ++f) {
      const compositor::FrameResult r =
          compositor::renderFrame(renderer, view.camera(f, loop.stepDeg), settings, buffers);
      const double wireMs = wire ? roundTrip.run(r, buffers, format) : 0.0;
      if (pass == 0)
        out.images.push_back(buffers.screen);
      else
        ms.push_back(r.planMs + r.compositeMs + r.warpMs + wireMs);
    }
  out.frameMs = sw::tools::median(ms);
  return out;
}

}  // namespace sw::bench
