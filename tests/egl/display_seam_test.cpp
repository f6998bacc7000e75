// Continuity across CAVE seams: a volume standing in the front-left-bottom corner of the 3 m
// CAVE is cut by two seams, front | left wall (a vertical edge) and front wall | floor (a
// horizontal one, where the floor's rows must run away from the front wall), and the walls'
// images must join there without a jump, for each eye.
//
// Oracle: the walls share their edges exactly (the config's corners; the test checks it in
// the check report), so at every position i along a seam the two pixels next to it, one on
// each wall, are sampled by rays from the same eye through points half a pixel either side of
// the same edge point. Their angular separation ts is about one pixel's footprint: computed
// per position from the check report's world-frame eye and corners, it lies between the two
// walls' footprints there (the front wall is seen more face-on than the left wall or the
// floor), so in a continuous image the two pixels differ by the image's gradient times ts.
// The gradient across the seam is measured on both walls from the pixel next to the seam and
// the one behind it (angular separations ta and tb), per radian, and the bound at i is
//   |A(i, 0) - B(i, 0)| <= 1.25 * ts * G(i) + ts / min(ta, tb) + 1   (8-bit steps)
// with G(i) the largest of those gradients over positions i-1 .. i+1: the seam pair lies
// between the two neighbour pairs, so by the mean value theorem its difference quotient is
// bounded by theirs where the gradient is monotone over the four pixels, and 1.25 with the
// neighbouring positions covers its change within them. The last two terms are the 8-bit
// quantisation: each measured difference is within one step of the true one, and a
// gradient's step of error carries over scaled by ts / t.
// The argument needs an image that is smooth over two pixels: the Marschner-Lobb signal
// (smooth, with gradients everywhere) and a TF that keeps it semi-transparent, sampled at
// 128^3 so that a voxel, and with it an intermediate pixel, is about one screen pixel here:
// the renderer's bilinear reconstruction has a gradient that jumps at every intermediate
// pixel, and at the default 41^3 those pieces span ~3 screen pixels (the margin then drops
// to 0.7 steps). (The engine phantom has metal edges sharper than a pixel, where neighbouring
// pixels do not predict the seam at all.) The CPU warp is used, so the images are those of
// the double-precision reference warp (display_cave_test pins the GL warp to it).
// The bound discriminates: the test requires it to fail at some positions for the two
// mistakes a display could make at a seam, the second wall's image shifted by two pixels
// away from the seam, and the second wall rendered for the other eye (one to two pixels of
// disparity at this depth).
// The pipe PNGs are written with --png-alpha (alpha = accumulated opacity; by default they
// are opaque): positions where neither wall drew anything (alpha 0 on both sides) are left
// out, and the test checks that some are, so an opaque PNG cannot pass unnoticed.
// Measured: seam differences up to 29 and 36 steps (front | left, left and right eye) and 19
// and 22 (front | floor) where the image is steep, every position at least 2.0 steps under
// its bound; the controls break the bound at 8 to 26 positions of some 40.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

constexpr int kSize = 128;

// The shipped CAVE's front and left walls and floor (config/cave-4wall-stereo.toml) with the
// volume's centre at the midpoint of the line from the head to the corner where they meet,
// so the 0.8 m cube shows on all three for both eyes and both seams cut it.
constexpr const char* kConfig = R"(# The front-left-bottom corner of a 3 m CAVE, the volume in it.
units = "m"

[observer]
position = [0.0, 1.7, 1.2]
iod = 0.064

[volume]
centre = [-0.75, 0.85, -0.15]
size = 0.8

[[screen]]
name = "front"
lower_left = [-1.5, 0.0, -1.5]
lower_right = [1.5, 0.0, -1.5]
upper_left = [-1.5, 3.0, -1.5]

[[screen]]
name = "left"
lower_left = [-1.5, 0.0, 1.5]
lower_right = [-1.5, 0.0, -1.5]
upper_left = [-1.5, 3.0, 1.5]

[[screen]]
name = "floor"
lower_left = [-1.5, 0.0, 1.5]
lower_right = [1.5, 0.0, 1.5]
upper_left = [-1.5, 0.0, -1.5]

[[pipe]]
name = "front-left"
screen = "front"
eye = "left"
size = [1024, 1024]
group = 0

[[pipe]]
name = "front-right"
screen = "front"
eye = "right"
size = [1024, 1024]
group = 1

[[pipe]]
name = "left-left"
screen = "left"
eye = "left"
size = [1024, 1024]
group = 2

[[pipe]]
name = "left-right"
screen = "left"
eye = "right"
size = [1024, 1024]
group = 3

[[pipe]]
name = "floor-left"
screen = "floor"
eye = "left"
size = [1024, 1024]
group = 4

[[pipe]]
name = "floor-right"
screen = "floor"
eye = "right"
size = [1024, 1024]
group = 5
)";

constexpr const char* kVolume = "synthetic:marschner-lobb:128x128x128";
constexpr const char* kTf = "0:0:0:0:0,0.4:0:0:0:0,1:1:0.9:0.7:0.2";

glm::dvec3 vec3(const nlohmann::json& a) {
  return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()};
}

struct View {
  glm::dvec3 eye, ll, lr, ul;
  // The world-frame point pixel (px, py) is sampled through (docs/rendering-contract.md, off-axis).
  glm::dvec3 pixelPoint(double px, double py) const {
    return ll + (px + 0.5) / kSize * (lr - ll) + (1.0 - (py + 0.5) / kSize) * (ul - ll);
  }
};

View viewOf(const nlohmann::json& pipe) {
  return {vec3(pipe.at("eye")), vec3(pipe.at("screen_ll")), vec3(pipe.at("screen_lr")),
          vec3(pipe.at("screen_ul"))};
}

double angle(const glm::dvec3& eye, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = glm::normalize(a - eye), v = glm::normalize(b - eye);
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

// A wall's side of a seam: the pixel at position i along it (0 .. kSize-1) and depth j from
// it (0 next to the seam; -0.5 is the edge itself).
struct SeamSide {
  const char* screen;
  glm::dvec2 (*pixel)(double i, double j);
};

struct Seam {
  const char* name;
  SeamSide a, b;
};

constexpr double kLast = kSize - 1;
const Seam kSeams[] = {
    {"front | left",
     {"front", [](double i, double j) { return glm::dvec2(j, i); }},
     {"left", [](double i, double j) { return glm::dvec2(kLast - j, i); }}},
    {"front | floor",
     {"front", [](double i, double j) { return glm::dvec2(i, kLast - j); }},
     {"floor", [](double i, double j) { return glm::dvec2(i, j); }}},
};

const uint8_t* pixelOf(const Image8& image, const SeamSide& side, int i, int j) {
  const glm::dvec2 p = side.pixel(i, j);
  return image.at(static_cast<int>(p.x), static_cast<int>(p.y));
}

int channelDifference(const uint8_t* a, const uint8_t* b) {
  int worst = 0;
  for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(a[c] - b[c]));
  return worst;
}

std::string rgba(const uint8_t* p) {
  return std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + "," +
         std::to_string(p[3]);
}

const nlohmann::json& pipeNamed(const nlohmann::json& check, const std::string& name) {
  for (const nlohmann::json& p : check.at("pipes"))
    if (p.at("pipe") == name) return p;
  throw std::runtime_error("no pipe " + name);
}

TEST(DisplaySeam, CaveWallsJoinContinuously) {
  const ScratchDir scratch;
  const std::string config = scratch.file("cave-corner.toml");
  writeText(config, kConfig);
  const nlohmann::json check = checkJson(scratch, config);
  const std::string out = scratch.file("out");
  const ToolRun display =
      runTool(scratch, "display", tool("sw-display"),
              "--config '" + config + "' --volume " + kVolume + " --tf '" + kTf +
                  "' --launch local --warp cpu --frames 1 --path fixed --png-alpha --pipe-size " +
                  std::to_string(kSize) + "x" + std::to_string(kSize) + " --out '" + out + "'",
              120);
  ASSERT_EQ(display.status, 0) << describe(display);
  std::printf("  sw-display: %.1f s\n", display.seconds);
  const auto image = [&](const std::string& pipe) {
    return readPng8(out + "/" + pipeNamed(check, pipe).at("file").get<std::string>());
  };

  for (const Seam& seam : kSeams)
    for (const std::string eye : {"left", "right"}) {
      SCOPED_TRACE(std::string(seam.name) + ", eye " + eye);
      const std::string otherEye = eye == "left" ? "right" : "left";
      const View va = viewOf(pipeNamed(check, std::string(seam.a.screen) + "-" + eye));
      const View vb = viewOf(pipeNamed(check, std::string(seam.b.screen) + "-" + eye));
      const Image8 a = image(std::string(seam.a.screen) + "-" + eye);
      const Image8 b = image(std::string(seam.b.screen) + "-" + eye);
      const Image8 bOtherEye = image(std::string(seam.b.screen) + "-" + otherEye);
      ASSERT_EQ(a.width, kSize);
      ASSERT_EQ(b.width, kSize);
      ASSERT_EQ(va.eye, vb.eye);

      // Per position: the shared edge point, the angular separations, and the gradients per
      // radian on both sides.
      std::vector<double> ts(kSize), ta(kSize), tb(kSize), gradient(kSize);
      for (int n = 0; n < kSize; ++n) {
        const size_t k = static_cast<size_t>(n);
        const double i = n;
        const auto point = [&](const View& v, const SeamSide& side, double j) {
          const glm::dvec2 p = side.pixel(i, j);
          return v.pixelPoint(p.x, p.y);
        };
        ASSERT_LT(glm::length(point(va, seam.a, -0.5) - point(vb, seam.b, -0.5)), 1e-9)
            << "the walls do not share the edge at position " << n;
        ts[k] = angle(va.eye, point(va, seam.a, 0), point(vb, seam.b, 0));
        ta[k] = angle(va.eye, point(va, seam.a, 0), point(va, seam.a, 1));
        tb[k] = angle(vb.eye, point(vb, seam.b, 0), point(vb, seam.b, 1));
        gradient[k] =
            std::max(channelDifference(pixelOf(a, seam.a, n, 0), pixelOf(a, seam.a, n, 1)) / ta[k],
                     channelDifference(pixelOf(b, seam.b, n, 0), pixelOf(b, seam.b, n, 1)) / tb[k]);
      }
      const auto bound = [&](int n) {
        const size_t k = static_cast<size_t>(n);
        double g = 0.0;
        for (int m = std::max(0, n - 1); m <= std::min(kSize - 1, n + 1); ++m)
          g = std::max(g, gradient[static_cast<size_t>(m)]);
        return 1.25 * ts[k] * g + ts[k] / std::min(ta[k], tb[k]) + 1.0;
      };

      int positions = 0, over = 0, shiftedOver = 0, otherEyeOver = 0, maxSeam = 0;
      double worstMargin = -1e9, ofA = 0.0, ofB = 0.0;
      for (int n = 0; n < kSize; ++n) {
        const size_t k = static_cast<size_t>(n);
        const uint8_t* pa = pixelOf(a, seam.a, n, 0);
        const uint8_t* pb = pixelOf(b, seam.b, n, 0);
        if (pa[3] == 0 && pb[3] == 0) continue;
        ++positions;
        const int difference = channelDifference(pa, pb);
        maxSeam = std::max(maxSeam, difference);
        ofA = std::max(ofA, ts[k] / ta[k]);
        ofB = std::max(ofB, ts[k] / tb[k]);
        worstMargin = std::max(worstMargin, difference - bound(n));
        if (difference > bound(n)) {
          ++over;
          ADD_FAILURE() << "position " << n << ": RGBA " << rgba(pa) << " | " << rgba(pb)
                        << ": difference " << difference << " > bound " << bound(n);
        }
        shiftedOver += channelDifference(pa, pixelOf(b, seam.b, n, 2)) > bound(n) ? 1 : 0;
        otherEyeOver += channelDifference(pa, pixelOf(bOtherEye, seam.b, n, 0)) > bound(n) ? 1 : 0;
      }
      std::printf(
          "  %-13s eye %-5s: %3d px along the seam; difference max %d steps, worst difference - "
          "bound %.1f steps; seam angle <= %.2f / %.2f of a pixel on either side; the bound "
          "fails at %d px for a two-pixel shift, at %d for the other eye\n",
          seam.name, eye.c_str(), positions, maxSeam, worstMargin, ofA, ofB, shiftedOver,
          otherEyeOver);
      EXPECT_GE(positions, 20) << "the volume does not cross the seam";
      EXPECT_LT(positions, kSize) << "no position along the seam is empty: is alpha in the PNGs?";
      EXPECT_EQ(over, 0);
      // The seam rays are no farther apart than the larger of the two walls' pixels.
      EXPECT_LE(std::min(ofA, ofB), 1.0);
      EXPECT_GT(shiftedOver, 0) << "the bound does not tell a two-pixel shift from the seam";
      EXPECT_GT(otherEyeOver, 0) << "the bound does not tell the other eye's wall from the seam";
    }
}

}  // namespace
}  // namespace sw::test::display
