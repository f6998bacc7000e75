#pragma once
// Reading and writing images: 8-bit RGBA PNG (libpng) and float PFM. Writes go to a
// temporary file in the same folder that is renamed into place only when complete, so a
// failed write never leaves a partial output.

#include <string>

#include "core/image.h"

namespace sw {

// RGBA 8-bit, rgb = final pixel, alpha = accumulated opacity.
void writePng(const Image& image, const std::string& path);
// Reads any PNG as 8-bit RGBA (libpng's simplified API: grey and palette images expand,
// 16-bit channels reduce to 8 bits) into [0, 1] floats; a missing alpha channel reads as 1.
Image readPng(const std::string& path);
// Colour PFM ("PF", little-endian, bottom row first as the format requires); alpha dropped.
void writePfm(const Image& image, const std::string& path);

}  // namespace sw
