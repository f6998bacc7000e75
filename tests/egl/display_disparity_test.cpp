// Stereo disparity on a desktop screen: a small ball at a known depth behind, on and in front
// of the screen appears in the left and right eye's images displaced horizontally by the
// disparity that the geometry predicts, and not at all vertically.
//
// Oracle (similar triangles): eyes at x = -+IOD/2 a distance d in front of the screen plane
// see a point at depth D (its distance from the eyes' plane along the screen normal) at
// screen positions x_eye = e (1 - d/D) + X d/D, so the right image shows it IOD (D - d) / D
// to the right of the left image (uncrossed behind the screen, zero on it, crossed in front)
// and at the same height. Converted to pixels with the pipe's pixels per metre; each eye's own
// position follows from docs/rendering-contract.md's pixel centres (pixel px covers x = LL + (px +
// 0.5) w/W). Measure: the alpha-weighted centroid of each pipe's PNG (8-bit alpha; the background
// has alpha 0 exactly; --png-alpha keeps it in the PNGs). Tolerance, per eye and for the disparity:
// 0.25 px for the renderer's resampling (two linear resamplings, the slices into the intermediate
// image and the warp, which keep a smooth blob's centroid up to a small fraction of a pixel), plus
// the centroid's sampling error, the worst case of every alpha's 8-bit rounding (0.5/255) pulling
// the same way,
//   sum |x - c| * 0.5/255 / sum alpha,
// plus the perspective bias: a ball's image is centred on the projection of its centre only
// to first order; its silhouette spans d tan(t - r) .. d tan(t + r) (t the angle of the
// centre from the screen normal, r the ball's angular radius), whose midpoint is computed
// and added. Half a pixel, the error of a wrong pixel-centre convention, stays above the
// tolerance for the positions (at most 0.40 px here).
// Measured (800 px/m): disparity errors -0.012, -0.030 and -0.103 px behind, on and in front
// of the screen (tolerances 0.29, 0.33, 0.43 px); the largest per-eye error, +0.096 px, is
// the left eye's in front, whose perspective bias is 0.119 px; vertical disparity 0.000 px.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

constexpr double kIod = 0.064;
constexpr double kEyeDistance = 0.6;  // d: the head at z = 0.6, the screen in z = 0
constexpr double kScreenWidth = 0.6, kScreenHeight = 0.34;
constexpr int kWidth = 480, kHeight = 272;      // 800 pixels per metre both ways
constexpr double kBallX = 0.03, kBallY = 0.02;  // off the axis: an off-axis frustum
constexpr double kVolumeSize = 0.04;            // the sphere's radius is 0.4 of it
constexpr double kResampling = 0.25;            // pixels

std::string configText(double ballZ) {
  char text[1024];
  std::snprintf(text, sizeof text, R"(# A desktop monitor and a small ball at z = %.3f m.
[observer]
position = [0.0, 0.0, %.17g]
iod = %.17g

[volume]
centre = [%.17g, %.17g, %.17g]
size = %.17g

[[screen]]
name = "monitor"
centre = [0.0, 0.0, 0.0]
size = [%.17g, %.17g]

[[pipe]]
name = "left"
screen = "monitor"
eye = "left"
size = [%d, %d]
group = 0

[[pipe]]
name = "right"
screen = "monitor"
eye = "right"
size = [%d, %d]
group = 1
)",
                ballZ, kEyeDistance, kIod, kBallX, kBallY, ballZ, kVolumeSize, kScreenWidth,
                kScreenHeight, kWidth, kHeight, kWidth, kHeight);
  return text;
}

struct Centroid {
  double x = 0.0, y = 0.0;
  double errorX = 0.0, errorY = 0.0;  // worst-case effect of the 8-bit rounding of alpha
  double alpha = 0.0;
};

Centroid centroidOf(const Image8& image) {
  Centroid c;
  double sx = 0.0, sy = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double a = image.at(x, y)[3] / 255.0;
      c.alpha += a;
      sx += a * x;
      sy += a * y;
    }
  if (c.alpha <= 0.0) return c;
  c.x = sx / c.alpha;
  c.y = sy / c.alpha;
  double ex = 0.0, ey = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y)[3] > 0) {
        ex += std::abs(x - c.x);
        ey += std::abs(y - c.y);
      }
  c.errorX = ex * 0.5 / 255.0 / c.alpha;
  c.errorY = ey * 0.5 / 255.0 / c.alpha;
  return c;
}

// Where an eye at x = eyeX sees the ball's centre, in pixels (column, row from the top), and
// the horizontal offset of its silhouette's midpoint from there (the perspective bias).
struct Projection {
  double px = 0.0, py = 0.0, biasPx = 0.0;
};

Projection project(double eyeX, double ballZ) {
  const double depth = kEyeDistance - ballZ;  // D
  const double x = eyeX + (kBallX - eyeX) * kEyeDistance / depth;
  const double y = kBallY * kEyeDistance / depth;
  const double pixelsPerMetre = kWidth / kScreenWidth;
  Projection p;
  p.px = (x + kScreenWidth / 2) * pixelsPerMetre - 0.5;
  p.py = (kScreenHeight / 2 - y) * (kHeight / kScreenHeight) - 0.5;
  // The silhouette in the horizontal plane through the eye: the cone of half-angle r about
  // the direction to the centre (ignoring the small vertical offset, which only narrows it).
  const double dx = kBallX - eyeX, dz = depth;
  const double distance = std::sqrt(dx * dx + kBallY * kBallY + dz * dz);
  const double radius = 0.4 * kVolumeSize;
  const double t = std::atan2(dx, dz), r = std::asin(radius / distance);
  const double midpoint = kEyeDistance * (std::tan(t + r) + std::tan(t - r)) / 2.0;
  p.biasPx = std::abs(midpoint - kEyeDistance * std::tan(t)) * pixelsPerMetre;
  return p;
}

class DisplayDisparity : public ::testing::TestWithParam<double> {};

TEST_P(DisplayDisparity, LeftAndRightDifferByThePredictedDisparity) {
  const double ballZ = GetParam();
  const ScratchDir scratch;
  const std::string config = scratch.file("desktop-ball.toml");
  writeText(config, configText(ballZ));
  const std::string out = scratch.file("out");
  const ToolRun display =
      runTool(scratch, "display", tool("sw-display"),
              "--config '" + config + "' --volume synthetic:sphere --tf 0:0:0:0:0,1:1:1:1:0.03" +
                  " --launch local --frames 1 --path fixed --png-alpha --out '" + out + "'",
              120);
  ASSERT_EQ(display.status, 0) << describe(display);

  const Centroid left = centroidOf(readPng8(out + "/f0000/left.png"));
  const Centroid right = centroidOf(readPng8(out + "/f0000/right.png"));
  ASSERT_GT(left.alpha, 10.0);
  ASSERT_GT(right.alpha, 10.0);
  const Projection expectedLeft = project(-kIod / 2, ballZ);
  const Projection expectedRight = project(kIod / 2, ballZ);
  const double depth = kEyeDistance - ballZ;
  const double disparityPx = kIod * (depth - kEyeDistance) / depth * (kWidth / kScreenWidth);
  // The formula and the per-eye projections agree (the same similar triangles).
  EXPECT_NEAR(expectedRight.px - expectedLeft.px, disparityPx, 1e-9);

  const double toleranceLeft = kResampling + left.errorX + expectedLeft.biasPx;
  const double toleranceRight = kResampling + right.errorX + expectedRight.biasPx;
  const double toleranceDisparity =
      kResampling + left.errorX + right.errorX + expectedLeft.biasPx + expectedRight.biasPx;
  const double toleranceVertical = kResampling + left.errorY + right.errorY;
  const double measured = right.x - left.x;
  std::printf(
      "  ball at z %+.2f m (D %.2f m): disparity predicted %+.3f px, measured %+.3f px (error "
      "%+.3f, tolerance %.3f); left eye error %+.3f px, right %+.3f px; vertical disparity "
      "%+.3f px; centroid sampling error <= %.3f px, perspective bias <= %.3f px\n",
      ballZ, depth, disparityPx, measured, measured - disparityPx, toleranceDisparity,
      left.x - expectedLeft.px, right.x - expectedRight.px, right.y - left.y,
      std::max(left.errorX, right.errorX), std::max(expectedLeft.biasPx, expectedRight.biasPx));
  EXPECT_NEAR(measured, disparityPx, toleranceDisparity);
  EXPECT_NEAR(left.x, expectedLeft.px, toleranceLeft);
  EXPECT_NEAR(right.x, expectedRight.px, toleranceRight);
  EXPECT_NEAR(left.y, expectedLeft.py, kResampling + left.errorY);
  EXPECT_NEAR(right.y, expectedRight.py, kResampling + right.errorY);
  EXPECT_NEAR(right.y - left.y, 0.0, toleranceVertical);
}

// Behind the screen (D = 0.9 m: +17.1 px), on it (0 px) and in front of it (D = 0.4 m:
// -25.6 px).
INSTANTIATE_TEST_SUITE_P(Depths, DisplayDisparity, ::testing::Values(-0.3, 0.0, 0.2),
                         [](const ::testing::TestParamInfo<double>& param) {
                           return param.param < 0.0    ? std::string("behind")
                                  : param.param == 0.0 ? std::string("on_screen")
                                                       : std::string("in_front");
                         });

}  // namespace
}  // namespace sw::test::display
