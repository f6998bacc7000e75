#include "common/render_flags.h"

#include "common/flag_grammar.h"
#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

namespace {

constexpr int64_t kMaxThreads = 1024;

}  // namespace

compositor::CompositeOptions RenderChoices::compositeOptions() const {
  compositor::CompositeOptions options;
  options.interpolation = interpolation;
  options.earlyTermination = static_cast<float>(earlyTermination);
  options.opacityCorrection = opacityCorrection;
  options.classification = classification;
  options.sliceSamples = sliceSamples;
  options.luminance = luminance;
  return options;
}

compositor::FrameSettings RenderChoices::frameSettings(int width, int height) const {
  compositor::FrameSettings settings;
  settings.width = width;
  settings.height = height;
  settings.quality = quality;
  settings.options = compositeOptions();
  settings.background = background;
  settings.threads = threads;
  return settings;
}

net::RenderParameters RenderChoices::renderParameters() const {
  net::RenderParameters parameters;
  parameters.transferFunction = transferFunction.text();
  parameters.interpolation = interpolation;
  parameters.quality = quality;
  parameters.earlyTermination = earlyTermination;
  parameters.opacityCorrection = opacityCorrection;
  parameters.classification = classification;
  parameters.sliceSamples = sliceSamples;
  parameters.luminance = luminance;
  parameters.codec = codec;
  parameters.pixelFormat = pixelFormat;
  parameters.partition = partition;
  return parameters;
}

compositor::PartitionMode parsePartition(const std::string& text, const std::string& flag) {
  return oneOf(text, flag, {"equal", "cost"}) == 0 ? compositor::PartitionMode::kEqual
                                                   : compositor::PartitionMode::kCost;
}

const char* interpolationName(compositor::Interpolation interpolation) {
  return interpolation == compositor::Interpolation::kNearest ? "nearest" : "bilinear";
}

const char* opacityCorrectionName(compositor::OpacityCorrection correction) {
  switch (correction) {
    case compositor::OpacityCorrection::kOff:
      return "off";
    case compositor::OpacityCorrection::kPerFrame:
      return "frame";
    case compositor::OpacityCorrection::kPerRay:
      break;
  }
  return "ray";
}

compositor::OpacityCorrection parseOpacityCorrection(const std::string& text,
                                                     const std::string& flag) {
  switch (oneOf(text, flag, {"off", "frame", "ray", "on"})) {
    case 0:
      return compositor::OpacityCorrection::kOff;
    case 1:
      return compositor::OpacityCorrection::kPerFrame;
    default:
      return compositor::OpacityCorrection::kPerRay;
  }
}

RenderFlags::RenderFlags(const RenderDefaults& defaults)
    : mQuality(shortestText(defaults.quality)),
      mThreads(std::to_string(defaults.threads)),
      mPartition(compositor::partitionModeName(defaults.partition)) {}

void RenderFlags::addTransferFunction(CLI::App& app, bool headerWindow) {
  mHeaderWindow = headerWindow;
  mTfOption = app.add_option("--tf", mTf, "transfer function: ramp or v:r:g:b:a,...")
                  ->capture_default_str();
  mTfFileOption = app.add_option("--tf-file", mTfFile,
                                 "transfer function file, one v:r:g:b:a per line (not with --tf)");
}

void RenderFlags::addQuality(CLI::App& app) {
  app.add_option("--quality", mQuality, "shear-warp intermediate pixels per voxel, in (0, 16]")
      ->capture_default_str();
}

void RenderFlags::addShading(CLI::App& app) {
  app.add_option("--interp", mInterp, "shear-warp in-slice resampling: nearest | bilinear")
      ->capture_default_str();
  app.add_option("--early-termination", mEarlyTermination,
                 "opacity at which a pixel is finished, in (0, 1]")
      ->capture_default_str();
  app.add_option("--opacity-correction", mOpacityCorrection,
                 "opacity correction for the ray's length: off | frame (one per view) | ray "
                 "(each ray's own; on is the same)")
      ->capture_default_str();
}

void RenderFlags::addClassification(CLI::App& app) {
  app.add_option("--classification", mClassification,
                 "shear-warp classification: post (one sample per slice) | preintegrated (the "
                 "slab between slices, docs/shear-warp.md)")
      ->capture_default_str();
  app.add_option("--slice-samples", mSliceSamples,
                 "samples (post) or sub-slabs (preintegrated) per slab between slices, in [1, " +
                     std::to_string(compositor::kMaxSliceSamples) +
                     "], or auto: one per slice spacing of min(spacing), post: one per slice")
      ->capture_default_str();
}

void RenderFlags::addLuminance(CLI::App& app) {
  app.add_option("--luminance", mLuminance,
                 "composite luminance + opacity when the TF has one hue: auto | off (always RGBA)")
      ->capture_default_str();
}

void RenderFlags::addThreads(CLI::App& app) {
  app.add_option("--threads", mThreads, "shear-warp threads in [0, 1024], 0: all cores")
      ->capture_default_str();
}

void RenderFlags::addBackground(CLI::App& app) {
  app.add_option("--background", mBackground, "background colour R,G,B, each in [0, 1]")
      ->capture_default_str();
}

void RenderFlags::addCodec(CLI::App& app) {
  app.add_option("--codec", mCodec,
                 "intermediate images on the wire: raw | rle-image | rle-window | lz4-window | "
                 "zstd-window")
      ->capture_default_str();
  addFormat(app);
}

void RenderFlags::addFormat(CLI::App& app) {
  app.add_option("--format", mFormat, "pixels on the wire: float32 | float16 (lossy)")
      ->capture_default_str();
}

void RenderFlags::addPartition(CLI::App& app) {
  app.add_option("--partition", mPartition,
                 "intermediate rows over the ranks: equal | cost (by the rows' work)")
      ->capture_default_str();
}

RenderChoices RenderFlags::resolve() const {
  RenderChoices c;
  if (mTfOption && mTfFileOption && mTfOption->count() > 0 && mTfFileOption->count() > 0)
    fail("--tf-file", "give either --tf or --tf-file, not both");
  if (mTfFile.empty() && mTf == "window") {
    if (!mHeaderWindow)
      fail("--tf",
           "window (the header's display window) is known only to sw-render, which loads "
           "the volume; give the ramp `sw-volume info` prints for it");
    c.headerWindow = true;
  } else {
    c.transferFunction = mTfFile.empty() ? volume::TransferFunction::parse(mTf, "--tf")
                                         : volume::TransferFunction::fromFile(mTfFile);
  }
  c.quality = numberIn(mQuality, "--quality", "intermediate pixels per voxel", kQualityRange);
  c.interpolation = oneOf(mInterp, "--interp", {"nearest", "bilinear"}) == 0
                        ? compositor::Interpolation::kNearest
                        : compositor::Interpolation::kBilinear;
  c.earlyTermination =
      numberIn(mEarlyTermination, "--early-termination", "an opacity", kOpacityRange);
  c.opacityCorrection = parseOpacityCorrection(mOpacityCorrection, "--opacity-correction");
  c.classification = oneOf(mClassification, "--classification", {"post", "preintegrated"}) == 0
                         ? compositor::Classification::kPost
                         : compositor::Classification::kPreIntegrated;
  c.sliceSamples =
      mSliceSamples == "auto"
          ? 0
          : static_cast<int>(integerIn(mSliceSamples, "--slice-samples", "a sample count or auto",
                                       1, compositor::kMaxSliceSamples, "auto"));
  c.luminance = oneOf(mLuminance, "--luminance", {"auto", "off"}) == 0;
  c.threads = static_cast<int>(
      integerIn(mThreads, "--threads", "a thread count", 0, kMaxThreads, "0: all cores"));
  c.background = colourIn01(mBackground, "--background");
  const std::optional<net::Codec> codec = net::parseCodec(mCodec);
  if (!codec) badValue("--codec", "raw, rle-image, rle-window, lz4-window or zstd-window", mCodec);
  c.codec = *codec;
  const std::optional<net::PixelFormat> format = net::parsePixelFormat(mFormat);
  if (!format) badValue("--format", "float32 or float16", mFormat);
  c.pixelFormat = *format;
  c.partition = parsePartition(mPartition, "--partition");
  return c;
}

}  // namespace sw::tools
