// The CPU warp (compositor/screen_warp.h) in single precision against the same warp in double.
//
// Oracle: oracleWarp below, the warp written the straightforward way in double: per pixel
// the part from ViewPlan::partForScreen at the pixel centre, h = inverse(screenFromIntermediate)
// (px + 0.5, py + 0.5, 1), (u, v) = h.xy / h.z, bilinear between the texel centres around
// (u - 0.5, v - 0.5) with texels outside the image reading zero, then rgb + (1 - a) background
// where a > 0, else (background, 0). It shares no code with the warp.
//
// Tolerance: the bound the warp states, warpChannelErrorBound(maxTexel, background) (2^-15
// intermediate pixels of position per coordinate, times the steepest texel step, plus 2^-20 of
// float arithmetic), which is 1.3e-4 on a white background: 1/30 of an 8-bit step. A test below
// shows that it is tight enough to catch a position error of a thousandth of a pixel.
//
// The part each pixel samples and the rows' covered runs are checked exactly: the first
// against partForScreen at every pixel centre, the second against every pixel whose centre
// the double warp maps into the sampled range. Thread counts are checked bit for bit.

#include "compositor/screen_warp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <glm/matrix.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "shear_warp_test_support.h"
#include "volume/synthetic.h"

namespace sw {
namespace {

using compositor::Factorization;
using compositor::IntermediateImage;
using compositor::ViewPlan;

struct DoubleImage {
  int width = 0, height = 0;
  std::vector<glm::dvec4> pixels;
};

glm::dvec4 oracleSample(const IntermediateImage& image, double u, double v) {
  const double gx = u - 0.5, gy = v - 0.5;
  const int w = image.width(), h = image.height();
  if (!(gx > -1.0 && gy > -1.0 && gx < w && gy < h)) return glm::dvec4(0.0);
  const double fx = std::floor(gx), fy = std::floor(gy);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const double tx = gx - fx, ty = gy - fy;
  const auto texel = [&](int x, int y) {
    return (x < 0 || y < 0 || x >= w || y >= h) ? glm::dvec4(0.0) : glm::dvec4(image.rgba(x, y));
  };
  const glm::dvec4 top = texel(x0, y0) * (1.0 - tx) + texel(x0 + 1, y0) * tx;
  const glm::dvec4 bottom = texel(x0, y0 + 1) * (1.0 - tx) + texel(x0 + 1, y0 + 1) * tx;
  return top * (1.0 - ty) + bottom * ty;
}

// shift: added to every sampled position (intermediate pixels), to show what the comparison
// can detect.
DoubleImage oracleWarp(const ViewPlan& plan, const std::vector<IntermediateImage>& images,
                       int width, int height, const glm::dvec3& background, double shift = 0.0) {
  DoubleImage out{width, height, std::vector<glm::dvec4>(static_cast<size_t>(width) * height)};
  std::vector<glm::dmat3> inverse;
  for (const Factorization& f : plan.parts)
    inverse.push_back(glm::inverse(f.screenFromIntermediate));
  for (int py = 0; py < height; ++py) {
    for (int px = 0; px < width; ++px) {
      glm::dvec4 result(background, 0.0);
      const int part = plan.partForScreen(px + 0.5, py + 0.5, width, height);
      if (part >= 0) {
        const glm::dvec3 h =
            inverse[static_cast<size_t>(part)] * glm::dvec3(px + 0.5, py + 0.5, 1.0);
        if (h.z > 0.0) {
          const glm::dvec4 s =
              oracleSample(images[static_cast<size_t>(part)], h.x / h.z + shift, h.y / h.z + shift);
          if (s.a > 0.0) result = glm::dvec4(glm::dvec3(s) + (1.0 - s.a) * background, s.a);
        }
      }
      out.pixels[static_cast<size_t>(py) * width + px] = result;
    }
  }
  return out;
}

// Deterministic pseudo-random values in [0, 1).
struct Hash {
  uint32_t state;
  double next() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return (state >> 8) * (1.0 / 16777216.0);
  }
};

// Associated colour as the compositor produces it (rgb <= a, rgb = 0 where a = 0) with the
// steepest texel steps it can have: independent random texels (neighbours differ by up to 1,
// half of them opaque), and 3x3 blocks of zero, so that samples at a = 0 occur inside too.
IntermediateImage patterned(int width, int height, uint32_t seed) {
  IntermediateImage image(width, height);
  Hash hash{seed * 2654435761u + 1u};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool hole = ((x / 3) * 7 + (y / 3) * 13) % 11 == 0;
      const double a = hole ? 0.0 : (hash.next() < 0.5 ? 1.0 : hash.next());
      image.row(y)[x] =
          glm::vec4(static_cast<float>(a * hash.next()), static_cast<float>(a * hash.next()),
                    static_cast<float>(a * hash.next()), static_cast<float>(a));
    }
  }
  return image;
}

std::vector<IntermediateImage> patternedImages(const ViewPlan& plan, uint32_t seed) {
  std::vector<IntermediateImage> images;
  for (const Factorization& f : plan.parts)
    images.push_back(patterned(f.imageWidth, f.imageHeight, seed++));
  return images;
}

double maxTexel(const std::vector<IntermediateImage>& images) {
  double largest = 0.0;
  for (const IntermediateImage& image : images)
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        for (int c = 0; c < 4; ++c)
          largest = std::max(largest, static_cast<double>(image.rgba(x, y)[c]));
  return largest;
}

struct Difference {
  double worst = 0.0;       // largest |warp - oracle| over pixels and channels
  double worstRatio = 0.0;  // largest difference over its channel's bound
};

Difference compare(const Image& warped, const DoubleImage& oracle, double texel,
                   const glm::dvec3& background) {
  Difference d;
  for (size_t i = 0; i < oracle.pixels.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      const double diff =
          std::abs(static_cast<double>(warped.pixels()[i][c]) - oracle.pixels[i][c]);
      const double bound = compositor::warpChannelErrorBound(texel, c < 3 ? background[c] : 0.0);
      d.worst = std::max(d.worst, diff);
      d.worstRatio = std::max(d.worstRatio, diff / bound);
    }
  }
  return d;
}

struct View {
  std::string name;
  volume::Dims dims;
  glm::dvec3 spacing{1.0};
  CameraSpec camera;
  int width = 160, height = 120;
};

// Every kind of view the warp serves. The volume is centred at the origin with its longest
// edge 1 (docs/performance.md): a voxel of 64x48x28 is 1/64, and the domain (the box of voxel
// centres) ends at z = 13.5 / 64 (faceZ).
std::vector<View> views() {
  const volume::Dims box{64, 48, 28};
  const double voxel = 1.0 / 64.0;
  const double faceZ = 0.5 * (28 - 1) * voxel;
  std::vector<View> v;
  v.push_back({"perspective", box, glm::dvec3(1.0), test::perspectiveCamera({0.0, 0.0, 2.8})});
  v.push_back({"oblique", box, glm::dvec3(1.0), test::perspectiveCamera({1.5, 1.0, 2.0})});
  CameraSpec parallel = test::perspectiveCamera({-2.0, 0.5, 1.0});
  parallel.projection = Projection::kParallel;
  parallel.orthoHeight = 1.2;
  v.push_back({"parallel", box, glm::dvec3(1.0), parallel});
  CameraSpec offAxis = test::perspectiveCamera({0.2, 0.1, 1.6});
  offAxis.projection = Projection::kOffAxis;
  offAxis.screenLL = {-0.6, -0.45, 0.6};
  offAxis.screenLR = {0.5, -0.45, 0.6};
  offAxis.screenUL = {-0.6, 0.4, 0.6};
  v.push_back({"off-axis", box, glm::dvec3(1.0), offAxis});
  v.push_back(
      {"anisotropic", {48, 40, 16}, {0.7, 0.7, 2.5}, test::perspectiveCamera({0.9, 0.6, 1.7})});
  v.push_back({"anisotropic inside",
               {48, 40, 16},
               {0.7, 0.7, 2.5},
               test::perspectiveCamera({0.05, 0.03, 0.02}, {0.6, 0.2, -1.0}, 110.0)});
  v.push_back(
      {"eye 1e-3 voxels from a face", box, glm::dvec3(1.0),
       test::perspectiveCamera({0.05, 0.03, faceZ + 1e-3 * voxel}, {0.05, 0.03, -1.0}, 100.0)});
  v.push_back({"eye near a corner", box, glm::dvec3(1.0),
               test::perspectiveCamera({0.45, 0.3, 0.25}, {-0.3, -0.2, -0.2}, 90.0)});
  v.push_back({"inside, fov 120", box, glm::dvec3(1.0),
               test::perspectiveCamera({0.1, 0.05, 0.1}, {1.0, 0.3, -1.0}, 120.0)});
  v.push_back({"inside, fov 150", box, glm::dvec3(1.0),
               test::perspectiveCamera({0.02, -0.03, 0.05}, {0.3, 0.2, -1.0}, 150.0)});
  v.push_back({"fov 150 from outside", box, glm::dvec3(1.0),
               test::perspectiveCamera({0.1, 0.05, 0.6}, glm::dvec3(0.0), 150.0)});
  // The eye at the centre of a cube looking along an axis: the pyramid boundaries are the
  // screen's diagonals, through pixel centres, where partForScreen decides ties by rounding.
  v.push_back({"centre of a cube",
               {32, 32, 32},
               glm::dvec3(1.0),
               test::perspectiveCamera({0.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, 90.0),
               128,
               128});
  v.push_back({"512x512 split", box, glm::dvec3(1.0),
               test::perspectiveCamera({0.1, 0.05, 0.3}, glm::dvec3(0.0), 60.0), 512, 512});
  // Random eyes around and inside the volume, random directions and fields of view.
  Hash hash{12345u};
  for (int i = 0; i < 24; ++i) {
    const double radius = i < 12 ? 0.3 : 1.5;
    const glm::dvec3 eye(radius * (2.0 * hash.next() - 1.0), radius * (2.0 * hash.next() - 1.0),
                         radius * (2.0 * hash.next() - 1.0));
    const glm::dvec3 center =
        eye +
        glm::dvec3(2.0 * hash.next() - 1.0, 2.0 * hash.next() - 1.0, 2.0 * hash.next() - 1.0) -
        0.5 * eye;
    const double fovy = 20.0 + 130.0 * hash.next();
    const glm::dvec3 spacing = i % 3 == 0 ? glm::dvec3(1.0, 0.8, 2.0) : glm::dvec3(1.0);
    v.push_back({"random " + std::to_string(i), box, spacing,
                 test::perspectiveCamera(eye, center, fovy), 96, 72});
  }
  return v;
}

ViewPlan planOf(const View& view) {
  const volume::Volume volume(volume::SampleType::kUint8, view.dims, view.spacing);
  return test::planFor(volume, view.camera, view.width, view.height);
}

TEST(ScreenWarp, MatchesTheDoubleOracleWithinTheStatedBound) {
  const double whiteBound = compositor::warpChannelErrorBound(1.0, 1.0);
  EXPECT_LT(whiteBound, 0.05 / 255.0) << "a bound this loose would not mean much";
  std::set<size_t> splitSizes;
  for (const View& view : views()) {
    const ViewPlan plan = planOf(view);
    if (plan.parts.size() > 1) splitSizes.insert(plan.parts.size());
    const std::vector<IntermediateImage> images = patternedImages(plan, 7u);
    const double texel = maxTexel(images);
    Difference worst;
    for (const glm::dvec3& background :
         {glm::dvec3(0.0), glm::dvec3(1.0), glm::dvec3(0.2, 0.5, 0.9)}) {
      const Image warped =
          compositor::warpPlanToScreen(plan, images, view.width, view.height, background);
      const Difference d = compare(
          warped, oracleWarp(plan, images, view.width, view.height, background), texel, background);
      EXPECT_LE(d.worstRatio, 1.0) << view.name << ": " << d.worst;
      worst.worst = std::max(worst.worst, d.worst);
      worst.worstRatio = std::max(worst.worstRatio, d.worstRatio);
    }
    std::printf("%-28s %zu part(s): largest difference %.2e, %.3f of the bound\n",
                view.name.c_str(), plan.parts.size(), worst.worst, worst.worstRatio);
  }
  for (size_t parts = 3; parts <= 6; ++parts)
    EXPECT_TRUE(splitSizes.count(parts)) << "no split view with " << parts << " parts";
}

// Real intermediate images as ShearWarpRenderer composites them (smooth, mostly far below
// the patterned images' steepest steps), for a single-axis, an off-axis and two split views.
TEST(ScreenWarp, MatchesTheDoubleOracleOnCompositedImages) {
  volume::LoadOptions quiet;
  quiet.progress = false;
  const volume::Volume volume = volume::makeSynthetic("engine:64x64x28", quiet);
  const volume::TransferFunction tf = volume::TransferFunction::parse(
      "0:0:0:0:0,0.5:0.9:0.5:0.2:0.05,0.7:1:0.9:0.6:0.4,1:1:1:1:0.9");
  const std::vector<View> all = views();
  for (const char* name : {"oblique", "off-axis", "inside, fov 150", "eye near a corner"}) {
    const auto view =
        std::find_if(all.begin(), all.end(), [&](const View& v) { return v.name == name; });
    ASSERT_NE(view, all.end());
    const glm::dvec3 background(0.3, 0.6, 1.0);
    test::ShearWarpSettings settings;
    settings.background = background;
    const test::ShearWarpResult r =
        test::renderShearWarp(volume, tf, view->camera, view->width, view->height, settings);
    const Difference d =
        compare(r.image, oracleWarp(r.plan, r.intermediates, view->width, view->height, background),
                maxTexel(r.intermediates), background);
    std::printf("%-28s composited: largest difference %.2e, %.3f of the bound\n", name, d.worst,
                d.worstRatio);
    EXPECT_LE(d.worstRatio, 1.0) << name;
  }
}

// The comparison is sharp enough to mean something: an oracle that samples 1/1000 of an
// intermediate pixel off (500 times less than a half-pixel slip of the pixel-centre
// convention, 33 times the stated position bound) differs from the warp by several times the
// bound on images with full-range texel steps.
TEST(ScreenWarp, TheBoundDetectsAThousandthOfAPixel) {
  for (const View& view : views()) {
    if (view.name != "oblique" && view.name != "inside, fov 120") continue;
    const ViewPlan plan = planOf(view);
    const std::vector<IntermediateImage> images = patternedImages(plan, 3u);
    const Image warped =
        compositor::warpPlanToScreen(plan, images, view.width, view.height, glm::dvec3(0.0));
    const Difference d =
        compare(warped, oracleWarp(plan, images, view.width, view.height, glm::dvec3(0.0), 1e-3),
                maxTexel(images), glm::dvec3(0.0));
    std::printf("%-28s oracle shifted by 1e-3 px: %.1f times the bound\n", view.name.c_str(),
                d.worstRatio);
    EXPECT_GT(d.worstRatio, 10.0) << view.name;
  }
}

// Exact: the warp's runs of one part per row against partForScreen at every pixel centre,
// including the centre of a cube where the pyramid boundaries run through pixel centres.
TEST(ScreenWarp, PartRunsAreExactlyPartForScreen) {
  size_t splitViews = 0;
  for (const View& view : views()) {
    const ViewPlan plan = planOf(view);
    if (plan.parts.size() < 2) continue;
    ++splitViews;
    size_t runs = 0;
    for (int py = 0; py < view.height; ++py) {
      const std::vector<compositor::PixelRun> row =
          compositor::partRunsOfRow(plan, view.width, view.height, py);
      runs += row.size();
      int next = 0;
      for (const compositor::PixelRun& run : row) {
        ASSERT_EQ(run.begin, next) << view.name << " row " << py;
        ASSERT_LT(run.begin, run.end) << view.name << " row " << py;
        for (int px = run.begin; px < run.end; ++px)
          ASSERT_EQ(run.part, plan.partForScreen(px + 0.5, py + 0.5, view.width, view.height))
              << view.name << " pixel " << px << ", " << py;
        next = run.end;
      }
      ASSERT_EQ(next, view.width) << view.name << " row " << py;
    }
    EXPECT_LE(runs, static_cast<size_t>(view.height) * 8) << view.name << ": runs per row";
  }
  EXPECT_GE(splitViews, 20u);
}

// Every pixel whose centre the double warp maps to a sampled position (h.z > 0 and
// -1 < u - 0.5 < width, the same for v) lies in its part's covered run, and the warp reports
// at least those pixels as sampled (and no more than it could).
TEST(ScreenWarp, CoveredRunsHoldEveryPixelTheDoubleWarpSamples) {
  for (const View& view : views()) {
    const ViewPlan plan = planOf(view);
    const std::vector<IntermediateImage> images = patternedImages(plan, 11u);
    int64_t sampledByOracle = 0, covered = 0;
    for (int py = 0; py < view.height; ++py) {
      for (int px = 0; px < view.width; ++px) {
        const int part = plan.partForScreen(px + 0.5, py + 0.5, view.width, view.height);
        if (part < 0) continue;
        const Factorization& f = plan.parts[static_cast<size_t>(part)];
        const glm::dvec3 h =
            glm::inverse(f.screenFromIntermediate) * glm::dvec3(px + 0.5, py + 0.5, 1.0);
        const double gx = h.x / h.z - 0.5, gy = h.y / h.z - 0.5;
        const bool sampled =
            h.z > 0.0 && gx > -1.0 && gy > -1.0 && gx < f.imageWidth && gy < f.imageHeight;
        const compositor::PixelRun run =
            compositor::coveredRunOfRow(f, f.imageWidth, f.imageHeight, view.width, py);
        const bool inRun = px >= run.begin && px < run.end;
        if (sampled) {
          ++sampledByOracle;
          ASSERT_TRUE(inRun) << view.name << " pixel " << px << ", " << py << " part " << part;
        }
        covered += inRun ? 1 : 0;
      }
    }
    Image out(view.width, view.height);
    const int64_t reported = compositor::warpPlanToScreen(plan, images, glm::dvec3(0.0), out);
    EXPECT_EQ(reported, covered) << view.name;
    EXPECT_GE(reported, sampledByOracle) << view.name;
    // A pixel of slack on each side of each run, nothing more.
    EXPECT_LE(reported,
              sampledByOracle + 2 * view.height * static_cast<int64_t>(plan.parts.size()) * 2)
        << view.name;
  }
}

bool sameBits(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(glm::vec4)) ==
             0;
}

// Oracle: the calling thread alone (nullptr). Rows are independent, so any pool must give
// the same bits and the same count.
TEST(ScreenWarp, BitIdenticalForAnyThreadCount) {
  for (const View& view : views()) {
    if (view.name != "oblique" && view.name != "512x512 split" && view.name != "parallel") continue;
    const ViewPlan plan = planOf(view);
    const std::vector<IntermediateImage> images = patternedImages(plan, 5u);
    const glm::dvec3 background(0.1, 0.2, 0.3);
    Image serial(view.width, view.height);
    const int64_t serialCount = compositor::warpPlanToScreen(plan, images, background, serial);
    for (int threads : {1, 2, 3, 4, 7}) {
      ThreadPool pool(threads);
      Image threaded(view.width, view.height);
      for (int repeat = 0; repeat < 3; ++repeat) {
        EXPECT_EQ(compositor::warpPlanToScreen(plan, images, background, threaded, &pool),
                  serialCount)
            << view.name << ", " << threads << " threads";
        EXPECT_TRUE(sameBits(threaded, serial)) << view.name << ", " << threads << " threads";
      }
    }
  }
}

// Every pixel of a reused image is rewritten: warping into an image full of NaN gives the
// bits of a freshly allocated one (the oracle), and an empty intermediate image leaves the
// background everywhere.
TEST(ScreenWarp, ReusedImagesAreRewritten) {
  const std::vector<View> all = views();
  const View& single = all[0];
  const ViewPlan plan = planOf(single);
  ASSERT_EQ(plan.parts.size(), 1u);
  const std::vector<IntermediateImage> images = patternedImages(plan, 9u);
  const glm::dvec3 background(0.5, 0.25, 0.125);
  const Image b =
      compositor::warpPlanToScreen(plan, images, single.width, single.height, background);
  Image reused(single.width, single.height);
  std::fill(reused.pixels().begin(), reused.pixels().end(), glm::vec4(NAN));
  compositor::warpPlanToScreen(plan, images, background, reused);
  EXPECT_TRUE(sameBits(reused, b));
  std::vector<IntermediateImage> empty(1);
  ViewPlan emptyPlan = plan;
  EXPECT_EQ(compositor::warpPlanToScreen(emptyPlan, empty, background, reused), 0);
  for (const glm::vec4& p : reused.pixels()) ASSERT_EQ(p, glm::vec4(glm::vec3(background), 0.0f));
}

// A footprint kept across a sequence of views into one image (as FrameBuffers keeps it):
// every frame has the bits of a fresh warp (the oracle: the plain warp into a new image),
// also when the background changes, the image is resized, or forget() follows a foreign
// write. The views alternate between eyes outside and inside the volume (single and split
// plans of one size), so the covered spans grow and shrink from frame to frame.
TEST(ScreenWarp, AFootprintGivesTheBitsOfAFreshWarp) {
  // The 96 x 72 random views: 0-11 with the eye inside (most rows wholly covered), 12-23
  // outside (partly covered), taken in turns so that the covered spans grow and shrink.
  std::vector<View> inside, outside;
  for (const View& v : views()) {
    if (v.width != 96 || v.height != 72) continue;
    (inside.size() < 12 ? inside : outside).push_back(v);
  }
  ASSERT_EQ(inside.size(), 12u);
  ASSERT_EQ(outside.size(), 12u);
  std::vector<View> sequence;
  for (size_t i = 0; i < 12; ++i) {
    sequence.push_back(outside[i]);
    sequence.push_back(inside[i]);
  }
  ThreadPool pool(2);
  Image screen(96, 72);
  compositor::WarpFootprint footprint;
  glm::dvec3 background(0.5, 0.25, 0.125);
  for (size_t i = 0; i < sequence.size(); ++i) {
    const ViewPlan plan = planOf(sequence[i]);
    const std::vector<IntermediateImage> images =
        patternedImages(plan, 11u + static_cast<uint32_t>(i));
    if (i == 8) background = glm::dvec3(0.0);
    if (i == 12) {
      std::fill(screen.pixels().begin(), screen.pixels().end(), glm::vec4(NAN));
      footprint.forget();
    }
    if (i == 16) screen = Image(96, 72);  // another image of the same size
    Image fresh(96, 72);
    const int64_t freshCount = compositor::warpPlanToScreen(plan, images, background, fresh);
    EXPECT_EQ(compositor::warpPlanToScreen(plan, images, background, screen,
                                           i % 2 ? &pool : nullptr, footprint),
              freshCount);
    EXPECT_TRUE(sameBits(screen, fresh)) << sequence[i].name << " after " << i << " frames";
  }
}

// The footprint's point: a pixel that neither the last frame nor this one covers is not
// written again. A NaN planted in a corner that the far perspective view leaves empty (and
// that the footprint says holds the background) survives the next frame of the same view;
// without the footprint it is overwritten.
TEST(ScreenWarp, AFootprintSkipsPixelsThatHoldTheBackgroundAlready) {
  const std::vector<View> all = views();
  const View& view = all[0];
  const ViewPlan plan = planOf(view);
  ASSERT_EQ(plan.parts.size(), 1u);
  const std::vector<IntermediateImage> images = patternedImages(plan, 3u);
  const compositor::PixelRun top = compositor::coveredRunOfRow(
      plan.parts[0], plan.parts[0].imageWidth, plan.parts[0].imageHeight, view.width, 0);
  ASSERT_FALSE(top.begin <= 0 && 0 < top.end)
      << "the corner pixel must lie outside the covered run";
  const glm::dvec3 background(0.5, 0.25, 0.125);
  Image screen(view.width, view.height);
  compositor::WarpFootprint footprint;
  compositor::warpPlanToScreen(plan, images, background, screen, nullptr, footprint);
  screen.at(0, 0) = glm::vec4(NAN);
  compositor::warpPlanToScreen(plan, images, background, screen, nullptr, footprint);
  EXPECT_TRUE(std::isnan(screen.at(0, 0).x));
  compositor::warpPlanToScreen(plan, images, background, screen, nullptr);
  EXPECT_EQ(screen.at(0, 0), glm::vec4(glm::vec3(background), 0.0f));
}

}  // namespace
}  // namespace sw
