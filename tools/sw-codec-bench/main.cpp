// sw-codec-bench: the intermediate-image codecs of src/net/codec.h on real intermediate
// images, Schulze & Lang's Fig. 10 experiment (raw vs RLE of the whole image vs RLE of the
// touched window) with LZ4 and zstd over the window added. Frames are rendered by the
// shear-warp renderer exactly as sw-render and sw-bench drive it (compositor/frame_renderer.h),
// on the paper's rotation path (eye circling the volume's vertical axis at 2.8 volume
// lengths, fovy 30, 2-degree steps); every intermediate image of every frame (one per part of
// the view plan) is encoded and decoded by each codec and pixel format, as the ranks would
// send their sections. Prints, per codec and format, the median bytes per frame, the median
// ratio to the raw float32 full image (in the images' own layout: 4 floats a pixel for RGBA,
// 2 for luminance-alpha, which the renderer picks for a one-hue transfer function; the JSON
// also has the ratio to an RGBA float32 image), and the median encode and decode milliseconds
// on one thread, with the segment and scratch buffers kept across frames as a frame loop
// keeps them.
// A benchmark, not a test: it checks nothing against a threshold. It does verify that
// float32 decodes bit for bit (a failure there is a bug and exits non-zero) and reports the
// float16 error.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "bench_support.h"
#include "cli_support.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "compositor/frame_renderer.h"
#include "compositor/shear_warp_renderer.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/parse.h"
#include "core/progress.h"
#include "core/stopwatch.h"
#include "net/codec.h"
#include "volume/volume_loader.h"

namespace {

namespace swc = sw::compositor;
namespace swn = sw::net;

using sw::tools::median;

struct Settings {
  sw::tools::VolumeChoices volume;
  sw::tools::RenderChoices render;  // quality, threads (rendering only; codecs use one thread)
  int width = 1024, height = 1024;
  int frames = 90;
  double stepDeg = 2.0;
  double distance = 2.8;  // volume lengths (the volume's longest edge is 1 world unit)
  double fovyDeg = 30.0;
  int sections = 1;  // row sections per intermediate image, as that many ranks would send
  std::string json;
};

struct Variant {
  swn::Codec codec;
  swn::PixelFormat format;
  std::vector<double> bytes, ratio, rgbaRatio, encodeMs, decodeMs;
  double maxAbsError = 0.0;  // over every channel of every frame
};

// What the rendered frames were: widths and heights per part image, the rest per frame.
struct FrameSeries {
  std::vector<double> widths, heights, parts, framePixels, touchedFraction, renderMs;
  std::vector<std::string> layouts;  // every layout the frames had, in order of appearance
};

// Buffers kept across frames, as a rank's and the display's frame loops keep them, so the
// times are of the codecs and not of mapping fresh buffers (see CodecScratch in codec.h).
struct CodecBuffers {
  swc::IntermediateImage decoded;
  swn::EncodedSegment segment;
  swn::CodecScratch encodeScratch, decodeScratch;
};

int64_t pixelCount(const swc::PixelWindow& w) {
  return w.empty() ? 0 : static_cast<int64_t>(w.x1 - w.x0) * (w.y1 - w.y0);
}

std::vector<Variant> allVariants() {
  std::vector<Variant> variants;
  for (const swn::Codec codec : {swn::Codec::kRaw, swn::Codec::kRleImage, swn::Codec::kRleWindow,
                                 swn::Codec::kLz4Window, swn::Codec::kZstdWindow})
    for (const swn::PixelFormat format : {swn::PixelFormat::kFloat32, swn::PixelFormat::kFloat16})
      variants.push_back({codec, format, {}, {}, {}, {}, {}, 0.0});
  return variants;
}

// The sizes of this frame's intermediate images, added to the series. Returns the bytes of
// the images as raw float32 in their own layout and as RGBA, each at least 1 (ratio
// denominators).
std::pair<double, double> recordImages(const std::vector<swc::IntermediateImage>& images,
                                       FrameSeries& series) {
  int64_t imagePixels = 0, touchedPixels = 0;
  double rawImageBytes = 0.0, rawRgbaBytes = 0.0;
  for (const swc::IntermediateImage& image : images) {
    series.widths.push_back(image.width());
    series.heights.push_back(image.height());
    const int64_t pixels = static_cast<int64_t>(image.width()) * image.height();
    imagePixels += pixels;
    touchedPixels += pixelCount(image.touchedWindow());
    rawImageBytes += static_cast<double>(pixels) * static_cast<double>(swn::bytesPerPixel(
                                                       swn::PixelFormat::kFloat32, image.layout()));
    rawRgbaBytes +=
        static_cast<double>(pixels) * static_cast<double>(swn::bytesPerPixel(
                                          swn::PixelFormat::kFloat32, swc::PixelLayout::kRgba));
    const std::string layout = swc::pixelLayoutName(image.layout());
    if (std::find(series.layouts.begin(), series.layouts.end(), layout) == series.layouts.end())
      series.layouts.push_back(layout);
  }
  series.framePixels.push_back(static_cast<double>(imagePixels));
  series.touchedFraction.push_back(static_cast<double>(touchedPixels) /
                                   static_cast<double>(std::max<int64_t>(1, imagePixels)));
  return {std::max(rawImageBytes, 1.0), std::max(rawRgbaBytes, 1.0)};
}

// float32 must come back bit for bit (anything else is a codec bug); float16's error is
// measured.
void checkDecoded(const swc::IntermediateImage& image, const swc::IntermediateImage& decoded,
                  Variant& v, int frame) {
  if (v.format == swn::PixelFormat::kFloat32) {
    if (decoded.samples().size() != image.samples().size() ||
        std::memcmp(decoded.samples().data(), image.samples().data(),
                    image.samples().size() * sizeof(float)) != 0)
      sw::fail(swn::codecName(v.codec), "float32 did not decode bit for bit in frame " +
                                            std::to_string(frame) + " (a codec bug)");
    return;
  }
  for (size_t i = 0; i < image.samples().size(); ++i)
    v.maxAbsError = std::max(
        v.maxAbsError, std::fabs(static_cast<double>(decoded.samples()[i] - image.samples()[i])));
}

// Every image of the frame through one codec and format, section by section, as the ranks
// would send them.
void encodeFrame(const std::vector<swc::IntermediateImage>& images, const Settings& s, int frame,
                 std::pair<double, double> rawBytes, Variant& v, CodecBuffers& b) {
  double bytes = 0.0, encodeMs = 0.0, decodeMs = 0.0;
  for (const swc::IntermediateImage& image : images) {
    // The decoder writes into an image of the segment's layout, as the display sizes it
    // from the reply.
    b.decoded.resize(image.width(), image.height(), image.layout());
    b.decoded.setTint(image.tint());
    for (int section = 0; section < s.sections; ++section) {
      const swc::PixelWindow region{0, image.height() * section / s.sections, image.width(),
                                    image.height() * (section + 1) / s.sections};
      sw::Stopwatch clock;
      swn::encodeRegion(image, region, v.codec, v.format, b.segment, b.encodeScratch);
      encodeMs += clock.elapsedMs();
      bytes += static_cast<double>(b.segment.bytes.size());
      clock.restart();
      swn::decodeSegment(b.segment, v.codec, v.format, b.decoded, b.decodeScratch);
      decodeMs += clock.elapsedMs();
    }
    checkDecoded(image, b.decoded, v, frame);
  }
  v.bytes.push_back(bytes);
  v.ratio.push_back(bytes / rawBytes.first);
  v.rgbaRatio.push_back(bytes / rawBytes.second);
  v.encodeMs.push_back(encodeMs);
  v.decodeMs.push_back(decodeMs);
}

nlohmann::json minMaxJson(const std::vector<double>& values) {
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return nlohmann::json{{"min", *lo}, {"median", median(values)}, {"max", *hi}};
}

double smallest(const std::vector<double>& values) {
  return *std::min_element(values.begin(), values.end());
}
double largest(const std::vector<double>& values) {
  return *std::max_element(values.begin(), values.end());
}

void printHeader(const Settings& s, const sw::volume::TransferFunction& tf, const FrameSeries& f) {
  std::string layoutText;
  for (const std::string& layout : f.layouts)
    layoutText += (layoutText.empty() ? "" : "+") + layout;
  std::printf(
      "%s %s, screen %dx%d, quality %g, %d frames of %g degrees, %d section(s), %s pixels\n",
      s.volume.spec.c_str(), tf.text().c_str(), s.width, s.height, s.render.quality, s.frames,
      s.stepDeg, s.sections, layoutText.c_str());
  std::printf(
      "intermediate pixels per frame %.0f median (%.0f..%.0f), %g..%g part(s) per frame, part "
      "images %g..%g x %g..%g; touched window (alpha > 0) %.1f%% of them (median); render "
      "%.0f ms median\n",
      median(f.framePixels), smallest(f.framePixels), largest(f.framePixels), smallest(f.parts),
      largest(f.parts), smallest(f.widths), largest(f.widths), smallest(f.heights),
      largest(f.heights), 100.0 * median(f.touchedFraction), median(f.renderMs));
}

// The table on stdout; returns its rows as JSON.
nlohmann::json printResults(const std::vector<Variant>& variants) {
  std::printf("%-12s %-8s %12s %8s %10s %10s %12s\n", "codec", "format", "bytes", "ratio",
              "encode ms", "decode ms", "max |error|");
  nlohmann::json results = nlohmann::json::array();
  for (const Variant& v : variants) {
    std::printf("%-12s %-8s %12.0f %8.4f %10.2f %10.2f %12.3g\n", swn::codecName(v.codec),
                swn::pixelFormatName(v.format), median(v.bytes), median(v.ratio),
                median(v.encodeMs), median(v.decodeMs), v.maxAbsError);
    results.push_back({{"codec", swn::codecName(v.codec)},
                       {"format", swn::pixelFormatName(v.format)},
                       {"median_bytes", median(v.bytes)},
                       {"median_ratio_to_raw_float32_image", median(v.ratio)},
                       {"median_ratio_to_raw_float32_rgba_image", median(v.rgbaRatio)},
                       {"median_encode_ms", median(v.encodeMs)},
                       {"median_decode_ms", median(v.decodeMs)},
                       {"max_abs_error", v.maxAbsError}});
  }
  return results;
}

void writeJson(const Settings& s, const sw::volume::Volume& volume,
               const sw::volume::TransferFunction& tf, const FrameSeries& f,
               const nlohmann::json& results) {
  const nlohmann::json out = {{"volume", s.volume.spec},
                              {"dims", {volume.dims().x, volume.dims().y, volume.dims().z}},
                              {"transfer_function", tf.text()},
                              {"size", {s.width, s.height}},
                              {"quality", s.render.quality},
                              {"frames", s.frames},
                              {"step_deg", s.stepDeg},
                              {"eye_distance", s.distance},
                              {"fovy_deg", s.fovyDeg},
                              {"sections", s.sections},
                              {"pixel_layouts", f.layouts},
                              {"codec_threads", 1},
                              {"intermediate_pixels_per_frame", minMaxJson(f.framePixels)},
                              {"part_width", minMaxJson(f.widths)},
                              {"part_height", minMaxJson(f.heights)},
                              {"parts_per_frame", minMaxJson(f.parts)},
                              {"median_touched_fraction", median(f.touchedFraction)},
                              {"median_render_ms", median(f.renderMs)},
                              {"results", results}};
  const std::string text = out.dump(2) + "\n";
  sw::writeFileAtomically(s.json,
                          [&](std::FILE* file) { std::fwrite(text.data(), 1, text.size(), file); });
}

int run(const Settings& s) {
  const sw::volume::Volume volume = sw::volume::loadVolume(s.volume.spec, s.volume.load);
  const sw::volume::TransferFunction& tf = s.render.transferFunction;
  swc::ShearWarpRenderer renderer(volume, tf);
  swc::FrameBuffers buffers;
  swc::FrameSettings frameSettings;
  frameSettings.width = s.width;
  frameSettings.height = s.height;
  frameSettings.quality = s.render.quality;
  frameSettings.threads = s.render.threads;

  std::vector<Variant> variants = allVariants();
  FrameSeries series;
  CodecBuffers codecBuffers;
  // On a terminal only (core/progress.h): logs and pipes get no carriage returns.
  sw::Progress progress("sw-codec-bench frames", static_cast<uint64_t>(s.frames), stderr, 0);
  for (int frame = 0; frame < s.frames; ++frame) {
    const sw::CameraSpec camera =
        sw::tools::rotationCamera(frame, s.stepDeg, s.distance, s.fovyDeg);
    const sw::Stopwatch renderClock;
    const swc::FrameResult result = swc::renderFrame(renderer, camera, frameSettings, buffers);
    series.renderMs.push_back(renderClock.elapsedMs());
    series.parts.push_back(static_cast<double>(result.plan.parts.size()));
    const std::pair<double, double> rawBytes = recordImages(buffers.intermediate, series);
    for (Variant& v : variants)
      encodeFrame(buffers.intermediate, s, frame, rawBytes, v, codecBuffers);
    progress.update(static_cast<uint64_t>(frame) + 1);
  }
  progress.finish();

  printHeader(s, tf, series);
  const nlohmann::json results = printResults(variants);
  if (!s.json.empty()) writeJson(s, volume, tf, series, results);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "sw-codec-bench: bytes and encode/decode time of the intermediate-image codecs (raw, "
      "rle-image, rle-window, lz4-window, zstd-window; float32 and float16) on rendered "
      "frames of the paper's rotation path"};
  std::string size = "1024x1024";
  sw::tools::VolumeFlags volumeFlags;
  // 4 intermediate pixels per voxel makes the 256-voxel engine's intermediate image about
  // 1024 wide, the paper's setting (its Fig. 10 image is 1024x1024).
  sw::tools::RenderFlags renderFlags({.quality = 4.0, .threads = 0});
  volumeFlags.add(app, "synthetic:engine", false);
  renderFlags.addTransferFunction(app);
  renderFlags.addQuality(app);
  renderFlags.addThreads(app);
  app.add_option("--size", size, "screen WxH (default 1024x1024)");
  app.add_option("--frames", s.frames, "frames (default 90)");
  app.add_option("--step-deg", s.stepDeg, "degrees per frame about the vertical axis (default 2)");
  app.add_option("--distance", s.distance, "eye distance in volume lengths (default 2.8)");
  app.add_option("--fovy", s.fovyDeg, "vertical field of view (default 30)");
  app.add_option("--sections", s.sections,
                 "row sections per intermediate image, each encoded on its own (default 1)");
  app.add_option("--json", s.json, "also write the result here");
  if (const auto status = sw::tools::parseOrExit(app, argc, argv, "sw-codec-bench")) return *status;
  try {
    s.volume = volumeFlags.resolve();
    s.render = renderFlags.resolve();
    int64_t w = 0, h = 0;
    sw::parseSize2(size, "--size", 16384, w, h);
    s.width = static_cast<int>(w);
    s.height = static_cast<int>(h);
    if (s.frames < 1) sw::fail("--frames", "at least one frame");
    if (s.sections < 1) sw::fail("--sections", "at least one section");
    return run(s);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-codec-bench: %s\n", e.what());
    return 1;
  }
}
