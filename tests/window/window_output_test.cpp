// WindowOutput and SwapLock on a private Xvfb. Oracle: what the X server shows in the window's
// rectangle (XGetImage of the root window, independent of the GL path), against the images'
// own 8-bit bytes (quantize8, what the opaque PNG holds) composed by hand as
// pipes/stereo_mode.h defines each mode. Exact: at the natural window size glDrawPixels maps
// one image pixel to one window pixel, with no filtering.

#include "pipes/window_output.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image.h"
#include "pipes/swap_lock.h"
#include "window_test_support.h"

namespace sw::pipes {
namespace {

using test::window::PrivateX;

// Random colours, so a shifted, flipped or swapped image cannot match by chance.
Image noiseImage(int width, int height, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Image image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(x, y) = {unit(random), unit(random), unit(random), 1};
  return image;
}

uint8_t byteOf(const Image& image, int x, int y, int channel) {
  return quantize8(static_cast<double>(image.at(x, y)[channel]));
}

// The window's shown pixel (x, y), row 0 at the top, as bytes.
uint8_t shownByte(const Image& shown, int x, int y, int channel) {
  return quantize8(static_cast<double>(shown.at(x, y)[channel]));
}

// Counts the pixels of `shown` inside (ox, oy, w, h) whose channels in `mask` differ from
// `image`'s at the same offset.
int mismatches(const Image& shown, int ox, int oy, const Image& image, const bool mask[3]) {
  int bad = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < 3; ++c)
        if (mask[c] && shownByte(shown, ox + x, oy + y, c) != byteOf(image, x, y, c)) {
          ++bad;
          break;
        }
  return bad;
}

constexpr bool kRgb[3] = {true, true, true};

WindowSpec windowed(const std::string& name, StereoMode stereo, int x, int y, int imageWidth,
                    int imageHeight) {
  WindowSpec spec;
  spec.name = name;
  spec.stereo = stereo;
  spec.x = x;
  spec.y = y;
  naturalWindowSize(stereo, imageWidth, imageHeight, spec.width, spec.height);
  return spec;
}

// Draws, swaps and returns what the screen shows.
Image showAndCapture(WindowOutput& window, const std::vector<const Image*>& eyes) {
  window.draw(eyes);
  window.swap();
  return window.captureShown();
}

TEST(WindowOutput, MonoWindowShowsTheImageExactlyWhereItWasPlaced) {
  PrivateX x(1024, 768);
  const Image image = noiseImage(37, 23, 1);  // odd sizes: no row alignment hides a bug
  WindowOutput window(windowed("mono", StereoMode::kMono, 13, 29, 37, 23));
  EXPECT_EQ(window.width(), 37);
  EXPECT_EQ(window.height(), 23);
  const Image shown = showAndCapture(window, {&image});
  EXPECT_EQ(mismatches(shown, 0, 0, image, kRgb), 0);
}

TEST(WindowOutput, SideBySidePutsTheLeftEyeLeftAndTheRightEyeRight) {
  PrivateX x(1024, 768);
  const Image left = noiseImage(40, 30, 2), right = noiseImage(40, 30, 3);
  WindowOutput window(windowed("sbs", StereoMode::kSideBySide, 0, 0, 40, 30));
  ASSERT_EQ(window.width(), 80);
  const Image shown = showAndCapture(window, {&left, &right});
  EXPECT_EQ(mismatches(shown, 0, 0, left, kRgb), 0);
  EXPECT_EQ(mismatches(shown, 40, 0, right, kRgb), 0);
}

TEST(WindowOutput, TopBottomPutsTheLeftEyeOnTop) {
  PrivateX x(1024, 768);
  const Image left = noiseImage(33, 21, 4), right = noiseImage(33, 21, 5);
  WindowOutput window(windowed("tb", StereoMode::kTopBottom, 100, 50, 33, 21));
  ASSERT_EQ(window.height(), 42);
  const Image shown = showAndCapture(window, {&left, &right});
  EXPECT_EQ(mismatches(shown, 0, 0, left, kRgb), 0);
  EXPECT_EQ(mismatches(shown, 0, 21, right, kRgb), 0);
}

TEST(WindowOutput, AnaglyphTakesRedFromTheLeftAndGreenBlueFromTheRight) {
  PrivateX x(1024, 768);
  const Image left = noiseImage(31, 17, 6), right = noiseImage(31, 17, 7);
  WindowOutput window(windowed("ana", StereoMode::kAnaglyph, 5, 5, 31, 17));
  const Image shown = showAndCapture(window, {&left, &right});
  const bool red[3] = {true, false, false}, greenBlue[3] = {false, true, true};
  EXPECT_EQ(mismatches(shown, 0, 0, left, red), 0);
  EXPECT_EQ(mismatches(shown, 0, 0, right, greenBlue), 0);
}

TEST(WindowOutput, FullscreenOnMonitorNumberZeroCoversTheScreen) {
  PrivateX x(1024, 768);
  WindowSpec spec;
  spec.name = "full";
  spec.monitorNumber = 0;
  WindowOutput window(spec);
  EXPECT_EQ(window.x(), 0);
  EXPECT_EQ(window.y(), 0);
  EXPECT_EQ(window.width(), 1024);
  EXPECT_EQ(window.height(), 768);
  const Image image = noiseImage(1024, 768, 8);
  EXPECT_EQ(mismatches(showAndCapture(window, {&image}), 0, 0, image, kRgb), 0);
}

// The message of the sw::Error `open` throws; empty when it throws none.
template <typename Open>
std::string errorOf(Open open) {
  try {
    open();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(WindowOutput, QuadBufferWithoutStereoVisualNamesTheMonitor) {
  PrivateX x(1024, 768);
  // Mesa's GLX on Xvfb has no GL_STEREO visual.
  const std::string error = errorOf(
      [] { WindowOutput window(windowed("active", StereoMode::kQuadBuffer, 0, 0, 32, 32)); });
  EXPECT_NE(error.find("window 'active'"), std::string::npos) << error;
  EXPECT_NE(error.find("quad-buffer stereo needs a GL_STEREO visual"), std::string::npos) << error;
  EXPECT_NE(error.find("monitor 'screen'"), std::string::npos) << error;  // Xvfb's one output
}

TEST(WindowOutput, UnknownMonitorNameListsTheConnectedOnes) {
  PrivateX x(1024, 768);
  WindowSpec spec;
  spec.name = "wall";
  spec.monitorName = "DP-9";
  const std::string error = errorOf([&] { WindowOutput window(spec); });
  EXPECT_NE(error.find("window 'wall': monitor 'DP-9' not found"), std::string::npos) << error;
  EXPECT_NE(error.find("0 'screen' 1024x768 at 0,0"), std::string::npos) << error;
  spec.monitorName.clear();
  spec.monitorNumber = 3;
  const std::string numbered = errorOf([&] { WindowOutput window(spec); });
  EXPECT_NE(numbered.find("monitor number 3 not found"), std::string::npos) << numbered;
}

TEST(WindowOutput, NoDisplayIsOneClearError) {
  std::string dead;
  {
    PrivateX x(1024, 768);
    dead = x.display();
  }  // the server has gone: its display number names a dead server
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::unsetenv("DISPLAY");
  const WindowSpec spec = windowed("desk", StereoMode::kMono, 0, 0, 8, 8);
  const std::string unset = errorOf([&] { WindowOutput window(spec); });
  EXPECT_NE(unset.find("window 'desk': cannot open the X display (DISPLAY is not set)"),
            std::string::npos)
      << unset;
  ::setenv("DISPLAY", dead.c_str(), 1);
  const std::string gone = errorOf([&] { WindowOutput window(spec); });
  EXPECT_NE(gone.find("window 'desk': cannot open the X display '" + dead + "'"), std::string::npos)
      << gone;
  if (old)
    ::setenv("DISPLAY", saved.c_str(), 1);
  else
    ::unsetenv("DISPLAY");
}

TEST(SwapLock, SwapsEveryWindowAndReportsTheAbsentHardwareGroup) {
  PrivateX x(1024, 768);
  const Image a = noiseImage(20, 10, 9), b = noiseImage(20, 10, 10);
  WindowOutput first(windowed("a", StereoMode::kMono, 0, 0, 20, 10));
  WindowOutput second(windowed("b", StereoMode::kMono, 30, 0, 20, 10));
  SwapLock lock({&first, &second});
  // Mesa's GLX has no GLX_NV_swap_group.
  EXPECT_EQ(lock.hardwareSwapGroup(), "absent");
  first.draw({&a});
  second.draw({&b});
  // Neither shows its new image before the lock swaps both.
  const double skewMs = lock.swapAll();
  EXPECT_GE(skewMs, 0.0);
  EXPECT_EQ(mismatches(first.captureShown(), 0, 0, a, kRgb), 0);
  EXPECT_EQ(mismatches(second.captureShown(), 0, 0, b, kRgb), 0);
}

}  // namespace
}  // namespace sw::pipes
