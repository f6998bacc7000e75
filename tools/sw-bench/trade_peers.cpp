// The peers of sw-bench trade: see trade_peers.h.

#include "sw-bench/trade_peers.h"

#include <algorithm>
#include <vector>

#include "bench_support.h"
#include "core/error.h"
#include "sw-bench/volpack_peer.h"
#include "sw-bench/vtk_peer.h"

namespace sw::bench {
namespace {

// One 8-bit step: VTK's image is 8-bit, so anything drawn is at least this bright somewhere.
constexpr float kDrawnLevel = 1.0f / 255.0f;

void markDrawnPixels(Image& image) {
  for (glm::vec4& p : image.pixels()) p.a = std::max({p.r, p.g, p.b}) >= kDrawnLevel ? 1.0f : 0.0f;
}

}  // namespace

std::optional<ViewFrames> measureVolPack(const volume::Volume& volume,
                                         const volume::TransferFunction& tf, bool grey,
                                         const TradeView& view, const FrameLoop& loop,
                                         std::string& whyNot) {
  if (grey && !isGreyTransferFunction(tf)) {
    whyNot = "the transfer function is coloured";
    return std::nullopt;
  }
  VolPackOptions options;
  options.orthoHeight = view.orthoHeight;
  options.grey = grey;
  try {
    VolPackPeer peer(volume, tf, options);
    ViewFrames out;
    std::vector<double> ms;
    for (int pass = 0; pass <= loop.repeats; ++pass)
      for (int f = 0; f < loop.frames; ++f) {
        VolPackFrame frame = peer.renderRotation((view.firstFrame(loop.stepDeg) + f) * loop.stepDeg,
                                                 loop.width, loop.height);
        if (pass == 0)
          out.images.push_back(std::move(frame.image));
        else
          ms.push_back(frame.renderMs);
      }
    out.frameMs = sw::tools::median(ms);
    return out;
  } catch (const Error& e) {
    whyNot = e.what();
    return std::nullopt;
  }
}

std::optional<ViewFrames> measureVtk(const volume::Volume& volume,
                                     const volume::TransferFunction& tf, const TradeView& view,
                                     const FrameLoop& loop, const std::string& python,
                                     std::string& whyNot) {
  VtkPeerOptions options;
  options.python = python;
  options.threads = loop.threads;
  options.width = loop.width;
  options.height = loop.height;
  options.fovyDeg = view.fovyDeg;
  options.distance = view.distance;
  options.stepDeg = loop.stepDeg;
  const std::unique_ptr<VtkPeer> peer = VtkPeer::start(volume, tf, options, whyNot);
  if (!peer) return std::nullopt;
  ViewFrames out;
  std::vector<double> ms;
  const int first = view.firstFrame(loop.stepDeg);
  for (int f = 0; f < loop.frames; ++f) {
    std::optional<Image> image = peer->capture(first + f);
    if (!image) break;
    markDrawnPixels(*image);
    out.images.push_back(std::move(*image));
  }
  for (int pass = 1; pass <= loop.repeats; ++pass)
    for (int f = 0; f < loop.frames; ++f)
      if (const std::optional<double> t = peer->renderFrame(first + f)) ms.push_back(*t);
  if (!peer->failure().empty() || static_cast<int>(out.images.size()) < loop.frames) {
    whyNot = "failed mid-run: " + peer->failure();
    return std::nullopt;
  }
  out.frameMs = sw::tools::median(ms);
  return out;
}

}  // namespace sw::bench
