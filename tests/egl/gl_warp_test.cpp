// The GL warp against the CPU warp. Oracle: compositor::warpPlanToScreen on the same
// intermediate images (rendered by the real renderer through renderFrame), which the unit
// tests pin against the factorization and the reference ray caster. The GL warp ports its
// arithmetic to a float shader, so the two agree to float rounding, by a bound computed per
// view from its own plan and images (WarpBound below) rather than one 8-bit step:
//
// Position. Per screen pixel the shader evaluates h = M (p - centre, 1) in float, M the
// double inverse warp rounded to float (scaled so h.z = 1 at the centre), then
// g = h.xy * (1 / h.z) - 0.5. With u = 2^-24 (float's unit roundoff), S_i = sum_j |M_ij o_j|
// and q = h.x / h.z: rounding M's entries, the three products and the two sums moves h_i by
// at most 4 u S_i; the reciprocal is within 2.5 ULP = 5 u relative (GLSL ES 3.00 section
// 4.5.1; +, - and * are correctly rounded), the product and the -0.5 one rounding each, so
//   |error of g.x| <= u (4 S_x / h.z + |q| (4 S_z / h.z + 7) + 0.5)  intermediate pixels,
// likewise for y (first order in u). The test evaluates this in double at every screen pixel
// whose sample lands in the image, per part, and takes the largest sum over the two axes:
// dGl (1e-4 to 6e-4 px for the 100-300 px images here, 1.8e-3 px for the 1009 px one).
// Channels. The bilinear filter changes by at most G per intermediate pixel along each axis,
// G the largest difference of a channel between neighbouring texels (zero outside the
// image), measured on the view's own intermediate images; compositing over a background
// channel b scales a change by at most 1 + b. The filter and the compositing in float add
// 12 u (1 + b) (seven roundings of values in [0, 1] in the filter, a tint, three in the
// compositing, one in the weight). So the GL image is within (1 + b) (G dGl + 12 u) of the
// warp in double, and the CPU warp within compositor::warpChannelErrorBound(G, b) of it
// (screen_warp.h: its position is stepped in float, 2^-15 px). The tolerance is their sum
// times kMargin = 1.5, which covers the second-order terms the analysis drops (u^2 S) many
// times over. The tolerances come to 2.3e-4 to 9.4e-4 (an 8-bit step is 3.9e-3); measured
// with Mesa llvmpipe, every view lies 20 to 200 times under its own (max |GL - CPU| 1.2e-6
// to 2.3e-5, printed per view: the bound allows for the worst rounding at the steepest texel,
// and no pixel has both).
// GL against GL (luminance-alpha against RGBA uploads of one view): both GL bounds.
// The RGBA8 fallback adds the conversion of the colour buffer to 8 bits, within half a
// step (GLES 3.0 section 2.1.6.2: float to normalized fixed point rounds to nearest); measured
// 1.96e-3 = 0.5 / 255 against tolerances of 2.2e-3 and 2.6e-3.
//
// Seams. A ray within float rounding of a pyramid boundary may pick the neighbouring part in
// the shader, which holds the same ray resampled along another axis, and differ from the CPU
// there by more than the tolerance. Such a pixel is allowed only when the CPU's own part
// choice changes within 1e-3 px of its centre (float rounding of the ray direction moves the
// boundary by ~3e-5 px), and then it must match, to the same tolerance, the CPU warp of one of
// the parts seen within that distance (that part alone warped as a single-part plan): its
// magnitude is bounded exactly, by the other part's own image. At most kSeamBudgetPixels
// such pixels per view: a boundary line passes within 1e-3 px of about one pixel centre per
// 350 px of its length, and these views have a few hundred px of boundary; 16 leaves room for
// a boundary that runs along a pixel row for a stretch. Measured with llvmpipe: none.
//
// EGL: the tests open the surfaceless platform explicitly (the device platform in its own
// test); without EGL they skip with the reason, unless SW_REQUIRE_EGL=1, where they fail.

#include "pipes/gl_warp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "compositor/frame_renderer.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "core/camera_spec.h"
#include "core/error.h"
#include "core/image.h"
#include "core/image_io.h"
#include "pipes/egl_context.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace sw::pipes {
namespace {

using compositor::FrameBuffers;
using compositor::FrameResult;
using compositor::FrameSettings;
using compositor::IntermediateImage;
using compositor::PixelWindow;
using compositor::ViewPlan;

constexpr double kUnitRoundoff = 1.0 / 16777216.0;  // 2^-24: float's unit roundoff
constexpr double kMargin = 1.5;
constexpr double kRgba8Quantisation = 0.5 / 255.0;
constexpr int kSeamBudgetPixels = 16;  // per view (see the top)
constexpr double kSeamEpsilon = 1e-3;  // pixels

bool requireEgl() {
  const char* value = std::getenv("SW_REQUIRE_EGL");
  return value != nullptr && std::strcmp(value, "1") == 0;
}

EglOptions surfacelessOptions() {
  EglOptions options;
  options.platform = EglPlatform::kSurfaceless;
  return options;
}

volume::Volume withSpacing(const volume::Volume& v, const glm::dvec3& spacing) {
  volume::Volume copy(v.type(), v.dims(), spacing);
  std::memcpy(copy.data(), v.data(), v.byteSize());
  copy.finalize();
  return copy;
}

// The engine phantom at a small size, with a TF that makes its metal semi-transparent, so
// the intermediate images have soft edges and real gradients; and an anisotropic copy
// (slices 2.5 times thicker), where the pyramid choice must weigh the spacing.
struct Scene {
  volume::Volume volume;
  volume::Volume anisotropic;
  volume::TransferFunction tf;
  compositor::ShearWarpRenderer renderer;
  compositor::ShearWarpRenderer anisotropicRenderer;
  // One-hue transfer functions, composited as luminance-alpha (grey, and orange).
  volume::TransferFunction greyTf, tintedTf;
  compositor::ShearWarpRenderer greyRenderer, tintedRenderer;
  Scene()
      : volume(volume::loadVolume("synthetic:engine:64x64x28", {})),
        anisotropic(withSpacing(volume, {1.0, 1.0, 2.5})),
        tf(volume::TransferFunction::parse("0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.6:0.3:0.3,1:1:1:1:0.9")),
        renderer(volume, tf),
        anisotropicRenderer(anisotropic, tf),
        greyTf(volume::TransferFunction::parse(
            "0:0:0:0:0,0.3:0:0:0:0,0.5:0.7:0.7:0.7:0.3,1:1:1:1:0.9")),
        tintedTf(volume::TransferFunction::parse(
            "0:0:0:0:0,0.3:0:0:0:0,0.5:0.6:0.3:0.06:0.3,1:1:0.5:0.1:0.9")),
        greyRenderer(volume, greyTf),
        tintedRenderer(volume, tintedTf) {}
};

Scene& scene() {
  static Scene s;
  return s;
}

struct Frame {
  FrameResult result;
  FrameBuffers buffers;  // intermediate images, and screen = the CPU warp
  glm::dvec3 background{0.0};
  int width = 0, height = 0;
};

Frame renderWith(compositor::ShearWarpRenderer& renderer, const CameraSpec& camera, int width,
                 int height, double quality, const glm::dvec3& background, bool luminance = true) {
  FrameSettings settings;
  settings.width = width;
  settings.height = height;
  settings.quality = quality;
  settings.background = background;
  settings.threads = 0;
  settings.options.luminance = luminance;
  Frame frame;
  frame.result = compositor::renderFrame(renderer, camera, settings, frame.buffers);
  frame.background = background;
  frame.width = width;
  frame.height = height;
  return frame;
}

Frame render(const CameraSpec& camera, int width, int height, double quality,
             const glm::dvec3& background, bool anisotropic = false) {
  return renderWith(anisotropic ? scene().anisotropicRenderer : scene().renderer, camera, width,
                    height, quality, background);
}

// The largest difference of a channel between neighbouring texels of any part, with the
// texels outside the image (which the shader and the CPU read as zero) included.
double texelSlope(const std::vector<IntermediateImage>& images) {
  double slope = 0.0;
  for (const IntermediateImage& image : images) {
    const int c = image.channels();
    const auto at = [&](int x, int y, int k) -> double {
      if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) return 0.0;
      return image.rowData(y)[static_cast<size_t>(x * c + k)];
    };
    for (int y = -1; y < image.height(); ++y)
      for (int x = -1; x < image.width(); ++x)
        for (int k = 0; k < c; ++k) {
          slope = std::max(slope, std::abs(at(x + 1, y, k) - at(x, y, k)));
          slope = std::max(slope, std::abs(at(x, y + 1, k) - at(x, y, k)));
        }
  }
  return slope;
}

// The largest sum over x and y of the shader's position error (the formula at the top), over
// the screen pixels whose sample lies in their part's image, in intermediate pixels. The
// matrix is the one gl_warp.cpp passes: inverse(screenFromIntermediate) relative to the
// screen centre, scaled so that h.z = 1 there.
double glPositionError(const ViewPlan& plan, int width, int height) {
  const double u = kUnitRoundoff;
  const glm::dvec2 centre(width / 2.0, height / 2.0);
  double worst = 0.0;
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    const compositor::Factorization& f = plan.parts[p];
    glm::dmat3 fromOffset(1.0);
    fromOffset[2] = glm::dvec3(centre, 1.0);
    glm::dmat3 m = glm::inverse(f.screenFromIntermediate) * fromOffset;
    double scale = m[2].z;
    if (!(scale > 0.0)) {
      scale = 0.0;
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) scale = std::max(scale, std::abs(m[c][r]));
    }
    m = m * (1.0 / scale);
    for (int py = 0; py < height; ++py)
      for (int px = 0; px < width; ++px) {
        if (plan.parts.size() > 1 &&
            plan.partForScreen(px + 0.5, py + 0.5, width, height) != static_cast<int>(p))
          continue;
        const glm::dvec3 o(px + 0.5 - centre.x, py + 0.5 - centre.y, 1.0);
        const glm::dvec3 h = m * o;
        if (!(h.z > 0.0)) continue;
        const glm::dvec3 sum = glm::abs(m[0] * o.x) + glm::abs(m[1] * o.y) + glm::abs(m[2]);
        const double qx = h.x / h.z, qy = h.y / h.z;
        if (!(qx > -0.5 && qy > -0.5 && qx < f.imageWidth + 0.5 && qy < f.imageHeight + 0.5))
          continue;  // samples nothing: background on both sides
        const auto error = [&](double q, double s) {
          return u * (4.0 * s / h.z + std::abs(q) * (4.0 * sum.z / h.z + 7.0) + 0.5);
        };
        worst = std::max(worst, error(qx, sum.x) + error(qy, sum.y));
      }
  }
  return worst;
}

// What a view's GL and CPU warps may differ by (the derivation at the top).
struct WarpBound {
  double position = 0.0;    // dGl: the shader's position error, x + y, intermediate pixels
  double slope = 0.0;       // G
  double background = 0.0;  // the largest background channel
  double gl() const { return (1.0 + background) * (slope * position + 12.0 * kUnitRoundoff); }
  double cpu() const { return compositor::warpChannelErrorBound(slope, background); }
  double glAgainstCpu() const { return kMargin * (gl() + cpu()); }
  double glAgainstGl() const { return kMargin * 2.0 * gl(); }
};

WarpBound boundFor(const Frame& frame) {
  WarpBound b;
  b.position = glPositionError(frame.result.plan, frame.width, frame.height);
  b.slope = texelSlope(frame.buffers.intermediate);
  b.background = std::max(
      {std::abs(frame.background.r), std::abs(frame.background.g), std::abs(frame.background.b)});
  return b;
}

// The parts whose pyramids hold some point within kSeamEpsilon of the pixel centre, when
// there are two or more (a seam pixel); empty otherwise.
std::vector<int> seamParts(const ViewPlan& plan, int px, int py, int width, int height) {
  if (plan.parts.size() < 2) return {};
  const double x = px + 0.5, y = py + 0.5;
  std::vector<int> parts{plan.partForScreen(x, y, width, height)};
  for (const double dx : {-kSeamEpsilon, kSeamEpsilon})
    for (const double dy : {-kSeamEpsilon, kSeamEpsilon}) {
      const int part = plan.partForScreen(x + dx, y + dy, width, height);
      if (std::find(parts.begin(), parts.end(), part) == parts.end()) parts.push_back(part);
    }
  if (parts.size() < 2) return {};
  return parts;
}

float channelDifference(const glm::vec4& a, const glm::vec4& b) {
  const glm::vec4 d = glm::abs(a - b);
  const float difference = std::max({d.r, d.g, d.b, d.a});
  return std::isnan(difference) ? INFINITY : difference;
}

struct Comparison {
  float maxDifference = 0.0f;      // over the pixels that are not seam mismatches
  float maxSeamDifference = 0.0f;  // over the seam mismatches, against the plan's image
  float maxSeamToPart = 0.0f;      // over the seam mismatches, against the nearest part's image
  int over = 0;                    // pixels over the tolerance that no seam explains: must be 0
  int seamMismatches = 0;          // seam pixels over the tolerance against the plan's image
};

// gl against reference, pixel by pixel. With parts (the view's own intermediate images), a
// pixel over the tolerance at a seam is checked against each seam part's own CPU warp;
// without, every pixel must be within the tolerance.
Comparison compare(const Frame& frame, const Image& gl, const Image& reference, double tolerance,
                   bool allowSeams) {
  Comparison c;
  EXPECT_EQ(gl.width(), reference.width());
  EXPECT_EQ(gl.height(), reference.height());
  const ViewPlan& plan = frame.result.plan;
  std::vector<std::optional<Image>> partImages(plan.parts.size());
  const auto partImage = [&](int part) -> const Image& {
    std::optional<Image>& image = partImages.at(static_cast<size_t>(part));
    if (!image) {
      // That part alone, as a single-part plan: its image warped to every pixel.
      ViewPlan alone = plan;
      alone.parts = {plan.parts[static_cast<size_t>(part)]};
      alone.single = true;
      image = compositor::warpPlanToScreen(
          alone, {frame.buffers.intermediate.at(static_cast<size_t>(part))}, reference.width(),
          reference.height(), frame.background);
    }
    return *image;
  };
  for (int py = 0; py < reference.height(); ++py) {
    for (int px = 0; px < reference.width(); ++px) {
      const float difference = channelDifference(gl.at(px, py), reference.at(px, py));
      if (static_cast<double>(difference) <= tolerance) {
        c.maxDifference = std::max(c.maxDifference, difference);
        continue;
      }
      const std::vector<int> parts =
          allowSeams ? seamParts(plan, px, py, reference.width(), reference.height())
                     : std::vector<int>{};
      float toPart = INFINITY;
      for (const int part : parts)
        if (part >= 0)
          toPart = std::min(toPart, channelDifference(gl.at(px, py), partImage(part).at(px, py)));
      if (static_cast<double>(toPart) <= tolerance) {
        ++c.seamMismatches;
        c.maxSeamDifference = std::max(c.maxSeamDifference, difference);
        c.maxSeamToPart = std::max(c.maxSeamToPart, toPart);
      } else {
        ++c.over;
        c.maxDifference = std::max(c.maxDifference, difference);
      }
    }
  }
  return c;
}

// On failure: the GL and CPU images and their difference (x 10) next to the test's temp files.
void writeFailureImages(const std::string& name, const Image& gl, const Image& cpu) {
  const std::string base = ::testing::TempDir() + "gl_warp_" + name;
  Image diff(cpu.width(), cpu.height());
  for (int y = 0; y < cpu.height(); ++y)
    for (int x = 0; x < cpu.width(); ++x)
      diff.at(x, y) = glm::vec4(glm::vec3(glm::abs(gl.at(x, y) - cpu.at(x, y))) * 10.0f, 1.0f);
  writePng(gl, base + "_gl.png");
  writePng(cpu, base + "_cpu.png");
  writePng(diff, base + "_diff.png");
  std::printf("  wrote %s_{gl,cpu,diff}.png\n", base.c_str());
}

// What is compared with what: the GL warp with the CPU's (float or RGBA8 target), or two GL
// warps of one view.
enum class Against { kCpu, kCpuRgba8, kGl };

void expectMatches(const std::string& name, const Frame& frame, const Image& gl,
                   const Image& reference, Against against = Against::kCpu) {
  const WarpBound bound = boundFor(frame);
  double tolerance = against == Against::kGl ? bound.glAgainstGl() : bound.glAgainstCpu();
  if (against == Against::kCpuRgba8) tolerance += kRgba8Quantisation;
  // Two GL warps of one view choose parts by the same float arithmetic: no seam allowance.
  const Comparison c = compare(frame, gl, reference, tolerance, against != Against::kGl);
  std::printf(
      "  %-22s parts %zu, %dx%d: max |GL - reference| %.3g, tolerance %.3g (G %.3g, dGl "
      "%.2g px), measured/tolerance %.3f; over: %d; seam mismatches: %d (max %.3g, against "
      "their part %.3g)\n",
      name.c_str(), frame.result.plan.parts.size(), reference.width(), reference.height(),
      static_cast<double>(c.maxDifference), tolerance, bound.slope, bound.position,
      static_cast<double>(c.maxDifference) / tolerance, c.over, c.seamMismatches,
      static_cast<double>(c.maxSeamDifference), static_cast<double>(c.maxSeamToPart));
  EXPECT_EQ(c.over, 0) << name;
  EXPECT_LE(c.seamMismatches, kSeamBudgetPixels) << name;
  if (c.over > 0 || c.seamMismatches > kSeamBudgetPixels) writeFailureImages(name, gl, reference);
}

bool identical(const Image& a, const Image& b) {
  return a.width() == b.width() && a.height() == b.height() &&
         std::memcmp(a.pixels().data(), b.pixels().data(), a.pixels().size() * sizeof(glm::vec4)) ==
             0;
}

struct ViewCase {
  const char* name;
  CameraSpec camera;
  int width, height;
  double quality;
  glm::dvec3 background;
  bool multiPart;
  bool anisotropic = false;
};

CameraSpec perspective(const glm::dvec3& eye, const glm::dvec3& center, double fovyDeg) {
  CameraSpec c;
  c.projection = Projection::kPerspective;
  c.eye = eye;
  c.center = center;
  c.fovyDeg = fovyDeg;
  return c;
}

std::vector<ViewCase> viewCases() {
  std::vector<ViewCase> cases;
  cases.push_back({"perspective", perspective({0.3, 0.4, 2.6}, {0.0, 0.0, 0.0}, 30.0), 320, 240,
                   2.0, glm::dvec3(0.0), false});
  cases.push_back({"tilted", perspective({1.0, 0.7, 2.3}, {0.0, 0.0, 0.0}, 35.0), 300, 260, 2.0,
                   glm::dvec3(0.0), false});
  // Diagonal from outside: the domain's corners lie in three pyramids of the eye, so the
  // plan splits even though the eye is outside.
  cases.push_back({"oblique", perspective({1.7, 1.2, 1.5}, {0.0, 0.0, 0.0}, 35.0), 300, 300, 2.0,
                   glm::dvec3(0.0), true});
  CameraSpec parallel;
  parallel.projection = Projection::kParallel;
  parallel.eye = {0.5, 2.0, 1.5};
  parallel.orthoHeight = 1.6;
  cases.push_back({"parallel", parallel, 256, 200, 2.0, glm::dvec3(0.0), false});
  CameraSpec offAxis;
  offAxis.projection = Projection::kOffAxis;
  offAxis.eye = {0.25, 0.15, 1.6};
  offAxis.screenLL = {-0.6, -0.45, 0.6};
  offAxis.screenLR = {0.6, -0.45, 0.6};
  offAxis.screenUL = {-0.6, 0.45, 0.6};
  cases.push_back({"off-axis", offAxis, 320, 240, 2.0, glm::dvec3(0.0), false});
  cases.push_back({"inside", perspective({0.05, 0.03, 0.02}, {0.4, 0.2, -1.0}, 100.0), 256, 256,
                   2.0, glm::dvec3(0.0), true});
  cases.push_back({"inside-aniso", perspective({0.05, 0.03, 0.02}, {0.4, 0.2, -1.0}, 100.0), 256,
                   256, 2.0, glm::dvec3(0.0), true, true});
  cases.push_back({"oblique-aniso", perspective({1.7, 1.2, 1.5}, {0.0, 0.0, 0.0}, 35.0), 300, 300,
                   2.0, glm::dvec3(0.0), true, true});
  cases.push_back({"near-face", perspective({0.1, 0.05, 0.3}, {0.0, 0.0, 0.0}, 90.0), 256, 256, 2.0,
                   glm::dvec3(0.1, 0.2, 0.3), true});
  cases.push_back({"background", perspective({0.3, 0.4, 2.6}, {0.0, 0.0, 0.0}, 30.0), 320, 240, 2.0,
                   glm::dvec3(0.25, 0.4, 0.6), false});
  // A screen that sees only part of the intermediate image (a CAVE wall's case): only the
  // region its inverse warp covers is uploaded.
  cases.push_back({"zoomed", perspective({0.3, 0.4, 2.6}, {0.25, 0.15, 0.0}, 9.0), 256, 256, 2.0,
                   glm::dvec3(0.0), false});
  cases.push_back({"minified", perspective({-1.2, 0.8, 2.0}, {0.0, 0.0, 0.0}, 40.0), 97, 61, 3.0,
                   glm::dvec3(1.0, 1.0, 1.0), false});
  return cases;
}

class GlWarpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string reason;
    mContext = EglContext::tryCreate(surfacelessOptions(), &reason);
    if (!mContext) {
      if (requireEgl()) FAIL() << "SW_REQUIRE_EGL=1 but " << reason;
      GTEST_SKIP() << reason;
    }
    std::printf("  %s\n", mContext->description().c_str());
  }
  std::unique_ptr<EglContext> mContext;
};

TEST_F(GlWarpTest, MatchesCpuWarpForEveryKindOfView) {
  GlWarp warp(*mContext);
  std::printf("  %s\n", warp.description().c_str());
  for (const ViewCase& v : viewCases()) {
    const Frame frame = render(v.camera, v.width, v.height, v.quality, v.background, v.anisotropic);
    const ViewPlan& plan = frame.result.plan;
    if (v.multiPart) {
      EXPECT_GT(plan.parts.size(), 1u) << v.name;
    } else {
      EXPECT_EQ(plan.parts.size(), 1u) << v.name;
    }
    Image out(v.width, v.height);
    ASSERT_TRUE(warp.warp(plan, frame.buffers.intermediate, v.background, out)) << warp.error();
    EXPECT_TRUE(warp.error().empty());
    expectMatches(v.name, frame, out, frame.buffers.screen);
    // A view with content on screen: the comparison is not of two empty images.
    float alpha = 0.0f;
    for (const glm::vec4& p : out.pixels()) alpha = std::max(alpha, p.a);
    EXPECT_GT(alpha, 0.2f) << v.name;
  }
}

// A one-hue transfer function gives luminance-alpha images (intermediate_image.h): uploaded
// as RG32F, half the bytes of the same frame in RGBA, and expanded with the tint by the
// shader as by the CPU warp, to the same tolerance.
TEST_F(GlWarpTest, LuminanceAlphaImagesMatchTheCpuWarpWithHalfTheUpload) {
  GlWarp warp(*mContext);
  for (compositor::ShearWarpRenderer* renderer : {&scene().greyRenderer, &scene().tintedRenderer}) {
    const bool grey = renderer == &scene().greyRenderer;
    for (const ViewCase& v : viewCases()) {
      if (v.anisotropic) continue;
      const std::string name = std::string(v.name) + (grey ? "/grey" : "/tinted");
      const Frame frame =
          renderWith(*renderer, v.camera, v.width, v.height, v.quality, v.background);
      for (const IntermediateImage& image : frame.buffers.intermediate) {
        ASSERT_EQ(image.layout(), compositor::PixelLayout::kLuminanceAlpha) << name;
        EXPECT_EQ(image.tint(), grey ? glm::vec3(1.0f) : glm::vec3(1.0f, 0.5f, 0.1f)) << name;
      }
      Image out(v.width, v.height);
      ASSERT_TRUE(warp.warp(frame.result.plan, frame.buffers.intermediate, v.background, out))
          << warp.error();
      const int64_t luminanceBytes = warp.timings().uploadedBytes;
      expectMatches(name, frame, out, frame.buffers.screen);
      // A picture, and (on black) in its hue.
      float red = 0.0f, blue = 0.0f, alpha = 0.0f;
      for (const glm::vec4& p : out.pixels()) {
        red = std::max(red, p.r);
        blue = std::max(blue, p.b);
        alpha = std::max(alpha, p.a);
      }
      EXPECT_GT(alpha, 0.2f) << name;
      if (!grey && v.background == glm::dvec3(0.0)) {
        EXPECT_LT(blue, 0.25f * red) << name;
      }

      const Frame rgba =
          renderWith(*renderer, v.camera, v.width, v.height, v.quality, v.background, false);
      ASSERT_EQ(rgba.buffers.intermediate.at(0).layout(), compositor::PixelLayout::kRgba);
      Image outRgba(v.width, v.height);
      ASSERT_TRUE(warp.warp(rgba.result.plan, rgba.buffers.intermediate, v.background, outRgba));
      EXPECT_EQ(2 * luminanceBytes, warp.timings().uploadedBytes) << name;
      expectMatches(name + " vs rgba", frame, out, outRgba, Against::kGl);
    }
  }
}

TEST_F(GlWarpTest, Rgba8FallbackMatchesWithinQuantisation) {
  GlWarpOptions options;
  options.floatTarget = false;
  GlWarp warp(*mContext, options);
  EXPECT_FALSE(warp.floatTarget());
  std::printf("  %s\n", warp.description().c_str());
  for (const ViewCase& v : viewCases()) {
    if (std::string(v.name) != "background" && std::string(v.name) != "inside") continue;
    const Frame frame = render(v.camera, v.width, v.height, v.quality, v.background, v.anisotropic);
    Image out(v.width, v.height);
    ASSERT_TRUE(warp.warp(frame.result.plan, frame.buffers.intermediate, v.background, out))
        << warp.error();
    expectMatches(std::string(v.name) + "/rgba8", frame, out, frame.buffers.screen,
                  Against::kCpuRgba8);
  }
}

TEST_F(GlWarpTest, ValidWindowsUploadLessAndGiveTheSameImage) {
  GlWarp warp(*mContext);
  for (const ViewCase& v : viewCases()) {
    const Frame frame = render(v.camera, v.width, v.height, v.quality, v.background, v.anisotropic);
    const ViewPlan& plan = frame.result.plan;
    Image whole(v.width, v.height), windowed(v.width, v.height);
    ASSERT_TRUE(warp.warp(plan, frame.buffers.intermediate, v.background, whole));
    const int64_t wholeBytes = warp.timings().uploadedBytes;
    std::vector<PixelWindow> touched;
    for (const IntermediateImage& image : frame.buffers.intermediate)
      touched.push_back(image.touchedWindow());
    ASSERT_TRUE(warp.warp(plan, frame.buffers.intermediate, v.background, windowed, touched));
    // Texels outside the touched windows are zero, and the shader reads them as zero.
    EXPECT_TRUE(identical(whole, windowed)) << v.name;
    EXPECT_LE(warp.timings().uploadedBytes, wholeBytes) << v.name;
    if (std::string(v.name) == "zoomed") {
      const IntermediateImage& image = frame.buffers.intermediate.at(0);
      EXPECT_LT(wholeBytes, int64_t{16} * image.width() * image.height() / 2)
          << "the screen sees less than half of the image";
    }
    std::printf("  %-14s uploaded %lld bytes whole, %lld touched\n", v.name,
                static_cast<long long>(wholeBytes),
                static_cast<long long>(warp.timings().uploadedBytes));
  }
}

TEST_F(GlWarpTest, TexturesAreKeptAcrossFramesOfChangingSize) {
  GlWarp warp(*mContext);
  const glm::dvec3 background(0.1, 0.1, 0.1);
  const Frame a =
      render(perspective({0.3, 0.4, 2.6}, {0.0, 0.0, 0.0}, 30.0), 200, 150, 2.0, background);
  const Frame b =
      render(perspective({0.32, 0.41, 2.55}, {0.0, 0.0, 0.0}, 30.0), 200, 150, 2.0, background);
  const Frame big =
      render(perspective({0.3, 0.4, 2.6}, {0.0, 0.0, 0.0}, 30.0), 200, 150, 5.0, background);
  Image first(200, 150), again(200, 150), other(200, 150);
  ASSERT_TRUE(warp.warp(a.result.plan, a.buffers.intermediate, background, first));
  EXPECT_EQ(warp.timings().texturesAllocated, 1);
  ASSERT_TRUE(warp.warp(b.result.plan, b.buffers.intermediate, background, other));
  EXPECT_EQ(warp.timings().texturesAllocated, 0) << "a slightly different size fits";
  expectMatches("changed-view", b, other, b.buffers.screen);
  ASSERT_TRUE(warp.warp(big.result.plan, big.buffers.intermediate, background, other));
  EXPECT_EQ(warp.timings().texturesAllocated, 1) << "a larger image grows the texture";
  expectMatches("grown", big, other, big.buffers.screen);
  Image resized(123, 77);
  const Frame small =
      render(perspective({0.3, 0.4, 2.6}, {0.0, 0.0, 0.0}, 30.0), 123, 77, 2.0, background);
  ASSERT_TRUE(warp.warp(small.result.plan, small.buffers.intermediate, background, resized));
  expectMatches("resized-out", small, resized, small.buffers.screen);
  ASSERT_TRUE(warp.warp(a.result.plan, a.buffers.intermediate, background, again));
  EXPECT_EQ(warp.timings().texturesAllocated, 0);
  EXPECT_TRUE(identical(first, again)) << "stale texels of a larger frame must not show";
}

TEST_F(GlWarpTest, FailureIsAStatusWithTheCallAndTheError) {
  GlWarp warp(*mContext);
  // A hand-made plan whose intermediate image is wider than any texture can be.
  ViewPlan plan;
  compositor::Factorization f;
  f.imageWidth = mContext->maxTextureSize() + 1;
  f.imageHeight = 2;
  plan.parts.push_back(f);
  plan.single = true;
  const std::vector<IntermediateImage> images{IntermediateImage(f.imageWidth, f.imageHeight)};
  const glm::dvec3 background(0.5, 0.25, 0.125);
  Image out(32, 16);
  EXPECT_FALSE(warp.warp(plan, images, background, out));
  EXPECT_NE(warp.error().find("GL_MAX_TEXTURE_SIZE"), std::string::npos) << warp.error();
  std::printf("  error: %s\n", warp.error().c_str());
  for (const glm::vec4& p : out.pixels()) ASSERT_EQ(p, glm::vec4(0.5f, 0.25f, 0.125f, 0.0f));
  // The next frame works again.
  const Frame frame =
      render(perspective({0.3, 0.4, 2.6}, {0.0, 0.0, 0.0}, 30.0), 64, 48, 1.0, background);
  Image ok(64, 48);
  EXPECT_TRUE(warp.warp(frame.result.plan, frame.buffers.intermediate, background, ok));
  EXPECT_TRUE(warp.error().empty());
}

TEST_F(GlWarpTest, EightContextsUsedOneAfterAnotherInOneThread) {
  mContext.reset();
  const glm::dvec3 background(0.0, 0.1, 0.2);
  const Frame frame =
      render(perspective({1.7, 1.2, 1.5}, {0.0, 0.0, 0.0}, 35.0), 160, 120, 2.0, background);
  std::vector<std::unique_ptr<EglContext>> contexts;
  std::vector<std::unique_ptr<GlWarp>> warps;
  for (int pipe = 0; pipe < 8; ++pipe) {
    contexts.push_back(EglContext::create(surfacelessOptions()));
    warps.push_back(std::make_unique<GlWarp>(*contexts.back()));
  }
  std::vector<Image> first;
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 8; ++i) {
      const int pipe = round == 0 ? i : 7 - i;  // the second round in reverse order
      Image out(160, 120);
      ASSERT_TRUE(warps[static_cast<size_t>(pipe)]->warp(
          frame.result.plan, frame.buffers.intermediate, background, out))
          << "pipe " << pipe << ": " << warps[static_cast<size_t>(pipe)]->error();
      EXPECT_TRUE(contexts[static_cast<size_t>(pipe)]->isCurrent());
      if (round == 0) {
        first.push_back(out);
        expectMatches("pipe " + std::to_string(pipe), frame, out, frame.buffers.screen);
      } else {
        EXPECT_TRUE(identical(out, first[static_cast<size_t>(pipe)])) << "pipe " << pipe;
        EXPECT_TRUE(identical(out, first[0])) << "pipe " << pipe;
      }
    }
  }
  // Destroying some pipes leaves the others working (the display is shared).
  warps.resize(3);
  contexts.resize(3);
  Image out(160, 120);
  ASSERT_TRUE(warps[1]->warp(frame.result.plan, frame.buffers.intermediate, background, out));
  EXPECT_TRUE(identical(out, first[1]));
}

TEST_F(GlWarpTest, TwoThreadsEachWithItsOwnContext) {
  const glm::dvec3 background(0.2, 0.2, 0.2);
  const Frame frame =
      render(perspective({0.05, 0.03, 0.02}, {0.4, 0.2, -1.0}, 100.0), 128, 128, 2.0, background);
  // One pipe's context is created here and handed to its thread (GlWarp's constructor
  // leaves nothing current here); the other thread creates its own.
  auto handed = std::make_unique<GlWarp>(*mContext);
  ASSERT_FALSE(mContext->isCurrent());
  Image outA(128, 128), outB(128, 128);
  bool okA = true, okB = true;
  std::string errorA, errorB;
  std::thread a([&] {
    for (int i = 0; i < 10 && okA; ++i)
      okA = handed->warp(frame.result.plan, frame.buffers.intermediate, background, outA);
    errorA = handed->error();
    mContext->releaseCurrent();
  });
  std::thread b([&] {
    std::string reason;
    std::unique_ptr<EglContext> own = EglContext::tryCreate(surfacelessOptions(), &reason);
    if (!own) {
      okB = false;
      errorB = reason;
      return;
    }
    GlWarp warp(*own);
    for (int i = 0; i < 10 && okB; ++i)
      okB = warp.warp(frame.result.plan, frame.buffers.intermediate, background, outB);
    errorB = warp.error();
  });
  a.join();
  b.join();
  ASSERT_TRUE(okA) << errorA;
  ASSERT_TRUE(okB) << errorB;
  expectMatches("thread A", frame, outA, frame.buffers.screen);
  EXPECT_TRUE(identical(outA, outB));
  handed.reset();
}

TEST_F(GlWarpTest, ContextCurrentInAnotherThreadIsReportedByName) {
  mContext->makeCurrent();
  std::string error;
  bool made = true;
  std::thread other([&] { made = mContext->tryMakeCurrent(&error); });
  other.join();
  EXPECT_FALSE(made);
  EXPECT_NE(error.find("eglMakeCurrent: EGL_BAD_ACCESS"), std::string::npos) << error;
  std::printf("  error: %s\n", error.c_str());
  mContext->releaseCurrent();
  EXPECT_FALSE(mContext->isCurrent());
}

TEST_F(GlWarpTest, TimingsFor512From1024) {
  // q = 16 on the 64-voxel faces: a ~1024 x 1024 intermediate image, warped to 512 x 512.
  const glm::dvec3 background(0.0);
  const Frame frame =
      render(perspective({0.0, 0.0, 2.8}, {0.0, 0.0, 0.0}, 30.0), 512, 512, 16.0, background);
  const IntermediateImage& image = frame.buffers.intermediate.at(0);
  GlWarp warp(*mContext);
  Image out(512, 512);
  std::vector<GlWarpTimings> runs;
  for (int i = 0; i < 7; ++i) {
    ASSERT_TRUE(warp.warp(frame.result.plan, frame.buffers.intermediate, background, out));
    if (i > 0) runs.push_back(warp.timings());  // the first allocates the texture
  }
  expectMatches("512-from-1024", frame, out, frame.buffers.screen);
  const auto median = [&](double GlWarpTimings::*field) {
    std::vector<double> values;
    for (const GlWarpTimings& t : runs) values.push_back(t.*field);
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
  };
  std::printf(
      "  %s\n  intermediate %dx%d (uploaded %.1f MiB) -> 512x512: upload %.2f ms, draw %.2f "
      "ms, readback %.2f ms (median of %zu); CPU warp %.2f ms\n",
      mContext->description().c_str(), image.width(), image.height(),
      static_cast<double>(runs.back().uploadedBytes) / (1024.0 * 1024.0),
      median(&GlWarpTimings::uploadMs), median(&GlWarpTimings::drawMs),
      median(&GlWarpTimings::readbackMs), runs.size(), frame.result.warpMs);
  EXPECT_GE(image.width(), 1000);
  EXPECT_GE(image.height(), 1000);
}

TEST(EglContextTest, DevicePlatformWhereOffered) {
  EglOptions options;
  options.platform = EglPlatform::kDevice;
  std::string reason;
  std::unique_ptr<EglContext> context = EglContext::tryCreate(options, &reason);
  // Only the surfaceless platform is required (SW_REQUIRE_EGL); Mesa without devices or an
  // EGL without EGL_EXT_platform_device has no device platform.
  if (!context) GTEST_SKIP() << reason;
  std::printf("  %s\n", context->description().c_str());
  EXPECT_EQ(context->platform(), EglPlatform::kDevice);
  EXPECT_GE(context->deviceIndex(), 0);
  EXPECT_EQ(context->description().rfind("EGL device", 0), 0u) << context->description();
  GlWarp warp(*context);
  const glm::dvec3 background(0.0);
  const Frame frame =
      render(perspective({1.7, 1.2, 1.5}, {0.0, 0.0, 0.0}, 35.0), 160, 120, 2.0, background);
  Image out(160, 120);
  ASSERT_TRUE(warp.warp(frame.result.plan, frame.buffers.intermediate, background, out))
      << warp.error();
  expectMatches("device", frame, out, frame.buffers.screen);
}

TEST(EglContextTest, PbufferSurfaceWhereAskedFor) {
  EglOptions options = surfacelessOptions();
  options.pbuffer = true;
  options.width = 160;
  options.height = 120;
  std::string reason;
  std::unique_ptr<EglContext> context = EglContext::tryCreate(options, &reason);
  if (!context) {
    if (requireEgl()) FAIL() << "SW_REQUIRE_EGL=1 but " << reason;
    GTEST_SKIP() << reason;
  }
  EXPECT_FALSE(context->surfaceless());
  GlWarp warp(*context);
  const glm::dvec3 background(0.3, 0.2, 0.1);
  const Frame frame =
      render(perspective({1.0, 0.7, 2.3}, {0.0, 0.0, 0.0}, 35.0), 160, 120, 2.0, background);
  Image out(160, 120);
  ASSERT_TRUE(warp.warp(frame.result.plan, frame.buffers.intermediate, background, out))
      << warp.error();
  expectMatches("pbuffer", frame, out, frame.buffers.screen);
}

TEST(EglContextTest, AutoPlatformReportsWhatItGot) {
  std::string reason;
  std::unique_ptr<EglContext> context = EglContext::tryCreate({}, &reason);
  if (!context) {
    if (requireEgl()) FAIL() << "SW_REQUIRE_EGL=1 but " << reason;
    GTEST_SKIP() << reason;
  }
  std::printf("  auto: %s; %s; surfaceless context: %s\n", context->description().c_str(),
              context->eglVersion().c_str(), context->surfaceless() ? "yes" : "no (pbuffer)");
  EXPECT_FALSE(context->glRenderer().empty());
  EXPECT_EQ(context->glVersion().rfind("OpenGL ES 3", 0), 0u) << context->glVersion();
  EXPECT_GE(context->maxTextureSize(), 2048);  // the GLES 3.0 minimum
  EXPECT_FALSE(context->isCurrent()) << "creation leaves the thread as it was";
}

// Sets an environment variable for the scope, restoring the previous value.
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : mName(name) {
    if (const char* old = std::getenv(name)) mOld = old;
    setenv(name, value, 1);
  }
  ~ScopedEnvironment() {
    if (mOld)
      setenv(mName.c_str(), mOld->c_str(), 1);
    else
      unsetenv(mName.c_str());
  }

 private:
  std::string mName;
  std::optional<std::string> mOld;
};

TEST(EglContextTest, DisabledByEnvironmentGivesTheReasonInsteadOfThrowing) {
  const ScopedEnvironment disable(EglContext::kDisableEnvironment, "1");
  std::string reason;
  EXPECT_EQ(EglContext::tryCreate({}, &reason), nullptr);
  EXPECT_NE(reason.find("SW_EGL_DISABLE"), std::string::npos) << reason;
  std::printf("  reason: %s\n", reason.c_str());
  try {
    EglContext::create(surfacelessOptions());
    ADD_FAILURE() << "create() did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("CPU warp"), std::string::npos) << e.what();
  }
}

TEST(EglContextTest, ErrorNames) {
  EXPECT_EQ(eglErrorName(0x3009), "EGL_BAD_MATCH");
  EXPECT_EQ(eglErrorName(0x3002), "EGL_BAD_ACCESS");
  EXPECT_EQ(eglErrorName(0x1234), "EGL error 0x1234");
  EXPECT_EQ(glErrorName(0x0502), "GL_INVALID_OPERATION");
  EXPECT_EQ(glErrorName(0x8CDD), "GL_FRAMEBUFFER_UNSUPPORTED");
  EXPECT_EQ(glErrorName(0x0507), "GL_CONTEXT_LOST");
}

}  // namespace
}  // namespace sw::pipes
