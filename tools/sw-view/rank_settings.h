#pragma once
// Which of sw-view's settings reach compositor ranks: the protocol's RenderParameters
// (net/protocol.h, protocol 4) carry every choice the View panel offers -- the transfer
// function, quality, interpolation, early termination, opacity correction (off, per frame,
// per ray), classification, slice samples, the luminance choice -- and the codec, pixel
// format and partition, so the ranks composite the image the local threads do. The background
// is this side's (the warp composites over it) and the threads are the ranks' own (one each;
// no image depends on the thread count).

#include "common/render_flags.h"
#include "net/protocol.h"

namespace sw::tools {

// The parameters of a frame at `quality` with `eyes` requests in flight (one per eye, so a
// stereo frame's two views composite back to back). Never throws.
net::RenderParameters rankParameters(const RenderChoices& render, double quality, int eyes);

}  // namespace sw::tools
