#pragma once
// How one window shows its pipes' images (docs/architecture.md, "Windows"): one eye (mono),
// or a left and a right eye
//   quad-buffer   the left image into GL_BACK_LEFT, the right into GL_BACK_RIGHT (active
//                 stereo: shutter glasses, a GL_STEREO visual);
//   side-by-side  left image in the left half, right image in the right half (passive
//                 stereo: one output feeding two projectors, or a 3D TV's SBS input);
//   top-bottom    left image in the top half, right image in the bottom half;
//   anaglyph      red from the left image, green and blue from the right (red-cyan glasses).
// Each eye's viewport is where its image goes, scaled to fill it: pixel for pixel when the
// viewport has the image's size, as a window sized from its pipes has.

#include <optional>
#include <string>
#include <vector>

namespace sw::pipes {

enum class StereoMode { kMono, kQuadBuffer, kSideBySide, kTopBottom, kAnaglyph };

const char* stereoModeName(StereoMode mode);  // "mono", "quad-buffer", ...
std::optional<StereoMode> stereoModeFromName(const std::string& name);
// 1 for mono, 2 (left, right) for every stereo mode.
int eyesOf(StereoMode mode);

// Where one eye's image goes in a window: a rectangle in GL window coordinates (origin at the
// bottom left, pixels), the buffer, and the colour channels it writes.
struct EyeTarget {
  int x = 0, y = 0, width = 0, height = 0;
  bool rightBuffer = false;                    // GL_BACK_RIGHT (quad-buffer right eye)
  bool red = true, green = true, blue = true;  // colour mask (anaglyph)
};

// The targets of eye 0 (mono or left) and eye 1 (right) in a window of the given size.
std::vector<EyeTarget> eyeTargets(StereoMode mode, int windowWidth, int windowHeight);

// The window size that shows eyes of imageWidth x imageHeight pixel for pixel.
void naturalWindowSize(StereoMode mode, int imageWidth, int imageHeight, int& width, int& height);

}  // namespace sw::pipes
