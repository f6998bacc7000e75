#include "sw-render/render_options.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

namespace {

void requireFolderExists(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty() && !std::filesystem::is_directory(parent, error))
    fail(flag, "the folder '" + parent.string() + "' of '" + path + "' does not exist");
}

volume::SampleType parseSampleType(const std::string& text) {
  if (text == "uint8") return volume::SampleType::kUint8;
  if (text == "uint16") return volume::SampleType::kUint16;
  if (text == "float32" || text == "float") return volume::SampleType::kFloat32;
  fail("--raw-type", "expected uint8, uint16 or float32, got '" + text + "'");
}

}  // namespace

std::optional<RenderSettings> parseRenderArguments(int argc, char** argv) {
  RenderSettings settings;
  CLI::App app{
      "sw-render: render one image of a volume as docs/rendering-contract.md specifies.\n"
      "Example: sw-render --volume synthetic:engine --eye 1.6,1.2,1.9 --out engine.png"};
  std::string eye, center, up, screen, size, background, renderer = "shearwarp";
  std::string rawDims, rawType, rawSpacing, rawEndian = "little";
  double fovy = 30.0, ortho = 0.0, near = -1.0, memoryBudgetGib = 0.0;
  uint64_t rawOffset = 0;

  app.add_option("--volume", settings.volume,
                 "PATH (.nrrd .nhdr .nii .nii.gz .den .raw) or synthetic:NAME[:NXxNYxNZ], NAME "
                 "one of engine, marschner-lobb, sphere, fog, shepp-logan")
      ->required();
  app.add_option("--tf", settings.tfSpec,
                 "transfer function: ramp or v:r:g:b:a,... (default ramp)");
  app.add_option("--tf-file", settings.tfFile, "transfer function file, one v:r:g:b:a per line");
  app.add_option("--eye", eye, "eye position X,Y,Z in world units (default 0,0,2.8)");
  app.add_option("--center", center, "point looked at X,Y,Z (default 0,0,0)");
  app.add_option("--up", up, "up vector X,Y,Z (default 0,1,0)");
  app.add_option("--fovy", fovy, "vertical field of view in degrees (default 30)");
  app.add_option("--ortho", ortho, "parallel projection with this world-space view height");
  app.add_option("--screen", screen, "off-axis screen corners LL:LR:UL, each X,Y,Z");
  app.add_option("--near", near, "near plane distance from the eye along the view direction");
  app.add_option("--size", size, "output image WxH (default 512x512)");
  app.add_option("--renderer", renderer, "shearwarp (default) | raycast (the reference)");
  app.add_option("--threads", settings.threads, "threads to use (default: all cores)");
  app.add_option("--quality", settings.quality, "shear-warp intermediate pixels per voxel");
  app.add_option("--interp", settings.interp, "shear-warp in-slice resampling: nearest | bilinear");
  app.add_option("--early-termination", settings.earlyTermination,
                 "shear-warp: opacity at which a pixel is finished (default 0.99)");
  std::string opacityCorrection = "on";
  app.add_option("--opacity-correction", opacityCorrection,
                 "shear-warp: per-ray opacity correction on | off (default on)");
  std::string luminance = "auto";
  app.add_option("--luminance", luminance,
                 "shear-warp: composite luminance + opacity when the TF has one hue: auto "
                 "(default) | off (always RGBA)");
  app.add_option("--background", background, "background colour R,G,B in [0,1] (default 0,0,0)");
  app.add_option("--step", settings.rayCast.step,
                 "raycast: fixed step in voxels (default 0: per ray, halved until 8-bit stable)");
  app.add_option("--min-step", settings.rayCast.minStep,
                 "raycast: finest automatic step in voxels (default 1/64)");
  app.add_option("--memory-budget", memoryBudgetGib, "largest volume to load, GiB");
  app.add_option("--raw-dims", rawDims, "raw volume size NXxNYxNZ");
  app.add_option("--raw-type", rawType, "raw sample type uint8 | uint16 | float32");
  app.add_option("--raw-spacing", rawSpacing, "raw voxel spacing X,Y,Z (default 1,1,1)");
  app.add_option("--raw-endian", rawEndian, "raw byte order little | big (default little)");
  app.add_option("--raw-offset", rawOffset, "raw header bytes to skip (default 0)");
  app.add_option("--out", settings.out,
                 "output PNG (RGBA 8-bit; rgb over the background, "
                 "alpha = accumulated opacity)")
      ->required();
  app.add_option("--out-float", settings.outFloat, "also write the float RGB image as PFM");
  app.add_option("--stats", settings.stats, "write statistics as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    fail("sw-render", std::string(e.what()) + " (see --help)");
  }

  if (renderer == "raycast") {
    settings.renderer = Renderer::kRaycast;
  } else if (renderer == "shearwarp") {
    settings.renderer = Renderer::kShearWarp;
  } else {
    fail("--renderer", "expected shearwarp or raycast, got '" + renderer + "'");
  }
  if (!settings.tfFile.empty() && app.count("--tf"))
    fail("--tf-file", "give either --tf or --tf-file, not both");

  CameraSpec& camera = settings.camera;
  if (!eye.empty()) camera.eye = parseVec3(eye, "--eye");
  if (!screen.empty()) {
    if (app.count("--center") || app.count("--up") || app.count("--fovy") || app.count("--ortho"))
      fail("--screen",
           "an off-axis screen fixes the frustum: drop --center, --up, --fovy, --ortho");
    const auto corners = split(screen, ':');
    if (corners.size() != 3) fail("--screen", "expected LL:LR:UL, three X,Y,Z corners");
    camera.projection = Projection::kOffAxis;
    camera.screenLL = parseVec3(corners[0], "--screen LL");
    camera.screenLR = parseVec3(corners[1], "--screen LR");
    camera.screenUL = parseVec3(corners[2], "--screen UL");
  } else {
    if (!center.empty()) camera.center = parseVec3(center, "--center");
    if (!up.empty()) camera.up = parseVec3(up, "--up");
    if (app.count("--ortho")) {
      if (app.count("--fovy")) fail("--ortho", "give either --ortho or --fovy, not both");
      camera.projection = Projection::kParallel;
      camera.orthoHeight = ortho;
    } else {
      camera.projection = Projection::kPerspective;
      camera.fovyDeg = fovy;
    }
  }
  if (app.count("--near")) camera.near = near;
  validateCamera(camera);

  if (!size.empty()) {
    int64_t w = 0, h = 0;
    parseSize2(size, "--size", 16384, w, h);
    settings.width = static_cast<int>(w);
    settings.height = static_cast<int>(h);
  }
  if (settings.threads < 0 || settings.threads > 1024)
    fail("--threads", "expected a thread count in [1, 1024] (0: all cores)");
  if (!(std::isfinite(settings.quality) && settings.quality > 0.0 && settings.quality <= 16.0))
    fail("--quality", "expected a number of pixels per voxel in (0, 16]");
  if (!(settings.earlyTermination > 0.0 && settings.earlyTermination <= 1.0))
    fail("--early-termination", "expected an opacity in (0, 1]");
  if (opacityCorrection != "on" && opacityCorrection != "off")
    fail("--opacity-correction", "expected on or off, got '" + opacityCorrection + "'");
  settings.opacityCorrection = opacityCorrection == "on";
  if (luminance != "auto" && luminance != "off")
    fail("--luminance", "expected auto or off, got '" + luminance + "'");
  settings.luminance = luminance == "auto";
  if (settings.interp != "nearest" && settings.interp != "bilinear")
    fail("--interp", "expected nearest or bilinear, got '" + settings.interp + "'");
  if (!background.empty()) {
    settings.rayCast.background = parseVec3(background, "--background");
    for (int c = 0; c < 3; ++c)
      if (settings.rayCast.background[c] < 0.0 || settings.rayCast.background[c] > 1.0)
        fail("--background", "each channel must lie in [0, 1]");
  }
  settings.rayCast.threads = settings.threads;

  if (app.count("--memory-budget")) {
    if (!(std::isfinite(memoryBudgetGib) && memoryBudgetGib > 0.0 && memoryBudgetGib < 1e6))
      fail("--memory-budget", "expected a positive number of GiB");
    settings.load.memoryBudgetBytes = static_cast<uint64_t>(memoryBudgetGib * 1073741824.0);
  }
  volume::RawOptions& raw = settings.load.raw;
  if (!rawDims.empty()) {
    volume::Dims dims;
    parseSize3(rawDims, "--raw-dims", int64_t{1} << 31, dims.x, dims.y, dims.z);
    raw.dims = dims;
  }
  if (!rawType.empty()) raw.type = parseSampleType(rawType);
  if (!rawSpacing.empty()) {
    raw.spacing = parseVec3(rawSpacing, "--raw-spacing");
    if (!(raw.spacing.x > 0 && raw.spacing.y > 0 && raw.spacing.z > 0))
      fail("--raw-spacing", "every spacing must be > 0");
  }
  if (rawEndian == "little") {
    raw.byteOrder = volume::ByteOrder::kLittle;
  } else if (rawEndian == "big") {
    raw.byteOrder = volume::ByteOrder::kBig;
  } else {
    fail("--raw-endian", "expected little or big, got '" + rawEndian + "'");
  }
  raw.headerBytes = rawOffset;

  requireFolderExists(settings.out, "--out");
  requireFolderExists(settings.outFloat, "--out-float");
  requireFolderExists(settings.stats, "--stats");
  return settings;
}

}  // namespace sw::tools
