#pragma once
// The window's framebuffer as an image (the screenshot of --screenshot): the back buffer of
// the current GL context as drawn this frame, read before the swap with glReadPixels, rows
// flipped so that row 0 is the top (PNG order, docs/rendering-contract.md), rgb = byte / 255
// and alpha 1 (a window has no transparency), so writePng gives back the very bytes shown.

#include "core/image.h"

namespace sw::tools {

Image readBackBuffer(int width, int height);

}  // namespace sw::tools
