// One shear-warp setting of sw-bench trade: see trade_shear_warp.h.

#include "sw-bench/trade_shear_warp.h"

#include "bench_support.h"
#include "compositor/frame_renderer.h"
#include "core/stopwatch.h"
#include "net/codec.h"
#include "net/wire_round_trip.h"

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
  s.options.classification = knobs.classification;
  s.options.sliceSamples = knobs.sliceSamples;
  s.threads = loop.threads;
  return s;
}

}  // namespace

struct ShearWarpSetting::Loop {
  Loop(compositor::ShearWarpRenderer& r, const TradeView& v, const FrameLoop& l,
       const compositor::FrameSettings& s)
      : renderer(r), view(v), loop(l), settings(s) {}

  compositor::ShearWarpRenderer& renderer;
  TradeView view;
  FrameLoop loop;
  compositor::FrameSettings settings;
  bool wire = false;
  net::PixelFormat format = net::PixelFormat::kFloat32;
  compositor::FrameBuffers buffers;
  net::WireRoundTrip roundTrip;
  std::vector<double> ms;

  // Frame f into buffers.screen; returns its time (see the header).
  double frame(int f) {
    const compositor::FrameResult r =
        compositor::renderFrame(renderer, view.camera(f, loop.stepDeg), settings, buffers);
    if (!wire) return r.planMs + r.compositeMs + r.warpMs;
    // The display's side: the replies decoded, then warped (the warp of the undecoded images
    // above is replaced, and not counted: see the header).
    const Stopwatch clock;
    const std::vector<compositor::IntermediateImage>& decoded =
        roundTrip.run(buffers.intermediate, net::Codec::kRleWindow, format);
    const double wireMs = clock.elapsedMs();
    compositor::warpPlanToScreen(r.plan, decoded, glm::dvec3(0.0), buffers.screen,
                                 buffers.pool.get());
    buffers.footprint.forget();  // the screen was written outside renderFrame (frame_renderer.h)
    return r.planMs + r.compositeMs + r.warpMs + wireMs;
  }
};

ShearWarpSetting::ShearWarpSetting(compositor::ShearWarpRenderer& renderer, const TradeView& view,
                                   const TradeKnobs& knobs, const FrameLoop& loop)
    : mLoop(std::make_unique<Loop>(renderer, view, loop, frameSettingsOf(knobs, loop))) {
  mLoop->wire = knobs.format != WireFormat::kNone;
  if (knobs.format == WireFormat::kFloat16) mLoop->format = net::PixelFormat::kFloat16;
}

ShearWarpSetting::~ShearWarpSetting() = default;

std::vector<Image> ShearWarpSetting::draw() {
  std::vector<Image> images;
  for (int f = 0; f < mLoop->loop.frames; ++f) {
    mLoop->frame(f);
    images.push_back(mLoop->buffers.screen);
  }
  return images;
}

void ShearWarpSetting::timePass() {
  for (int f = 0; f < mLoop->loop.frames; ++f) mLoop->ms.push_back(mLoop->frame(f));
}

double ShearWarpSetting::frameMs() const { return sw::tools::median(mLoop->ms); }

ViewFrames measureShearWarp(compositor::ShearWarpRenderer& renderer, const TradeView& view,
                            const TradeKnobs& knobs, const FrameLoop& loop) {
  ShearWarpSetting setting(renderer, view, knobs, loop);
  ViewFrames out{setting.draw()};
  for (int pass = 0; pass < loop.repeats; ++pass) setting.timePass();
  out.frameMs = setting.frameMs();
  return out;
}

}  // namespace sw::bench
