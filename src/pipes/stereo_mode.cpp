#include "pipes/stereo_mode.h"

#include <array>
#include <utility>

namespace sw::pipes {

namespace {
constexpr std::array<std::pair<StereoMode, const char*>, 5> kNames = {{
    {StereoMode::kMono, "mono"},
    {StereoMode::kQuadBuffer, "quad-buffer"},
    {StereoMode::kSideBySide, "side-by-side"},
    {StereoMode::kTopBottom, "top-bottom"},
    {StereoMode::kAnaglyph, "anaglyph"},
}};
}  // namespace

const char* stereoModeName(StereoMode mode) {
  for (const auto& [m, name] : kNames)
    if (m == mode) return name;
  return "?";
}

std::optional<StereoMode> stereoModeFromName(const std::string& name) {
  for (const auto& [m, n] : kNames)
    if (name == n) return m;
  return std::nullopt;
}

int eyesOf(StereoMode mode) { return mode == StereoMode::kMono ? 1 : 2; }

std::vector<EyeTarget> eyeTargets(StereoMode mode, int windowWidth, int windowHeight) {
  const EyeTarget whole{0, 0, windowWidth, windowHeight};
  switch (mode) {
    case StereoMode::kMono:
      return {whole};
    case StereoMode::kQuadBuffer: {
      EyeTarget right = whole;
      right.rightBuffer = true;
      return {whole, right};
    }
    case StereoMode::kSideBySide: {
      // An odd width gives the left eye the smaller half.
      const int left = windowWidth / 2;
      return {{0, 0, left, windowHeight}, {left, 0, windowWidth - left, windowHeight}};
    }
    case StereoMode::kTopBottom: {
      // GL rows count from the bottom: the left eye's (top) half starts at the bottom one's end.
      const int bottom = windowHeight / 2;
      return {{0, bottom, windowWidth, windowHeight - bottom}, {0, 0, windowWidth, bottom}};
    }
    case StereoMode::kAnaglyph: {
      EyeTarget left = whole, right = whole;
      left.green = left.blue = false;
      right.red = false;
      return {left, right};
    }
  }
  return {whole};
}

void naturalWindowSize(StereoMode mode, int imageWidth, int imageHeight, int& width, int& height) {
  width = mode == StereoMode::kSideBySide ? 2 * imageWidth : imageWidth;
  height = mode == StereoMode::kTopBottom ? 2 * imageHeight : imageHeight;
}

}  // namespace sw::pipes
