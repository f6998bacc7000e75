#pragma once
// Which of sw-view's settings reach compositor ranks: the protocol's RenderParameters
// (net/protocol.h) carry the transfer function, quality, interpolation, early termination,
// opacity correction on (per ray) or off, the codec, pixel format and partition; the
// background is this side's (the warp composites over it). What the protocol cannot carry --
// pre-integrated classification, slice samples, per-frame opacity correction, a forced RGBA
// layout (--luminance off), a thread count -- is composited the ranks' way instead, and the
// settings panel lists each such difference (rankSettingNotes) rather than dropping it
// silently.

#include <string>
#include <vector>

#include "common/render_flags.h"
#include "net/protocol.h"

namespace sw::tools {

// The parameters of a frame at `quality` with `eyes` requests in flight (one per eye, so a
// stereo frame's two views composite back to back). Per-frame opacity correction travels as
// per ray (on), the nearest the protocol has. Never throws.
net::RenderParameters rankParameters(const RenderChoices& render, double quality, int eyes);

// One line per setting of `render` that the ranks do not composite as chosen, saying what
// they do instead; empty when everything travels.
std::vector<std::string> rankSettingNotes(const RenderChoices& render);

}  // namespace sw::tools
