// sw-volpack-bench: VolPack (Lacroute's shear-warp library) on the paper's benchmark path, a
// parallel view turned about the vertical axis in --frames steps of --step-deg (default 90 x 2
// degrees: 0 to 178), one thread. Prints one JSON object on stdout: per-frame times of the
// vpRenderClassifiedVolume call alone, their median, and the one-off classification apart.
// See volpack_peer.h for how VolPack is configured to draw docs/rendering-contract.md's picture.

#include <volpack.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_support.h"
#include "cli_support.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/parse.h"
#include "core/stopwatch.h"
#include "sw-bench/volpack_peer.h"
#include "volume/volume_loader.h"

namespace {

using sw::tools::median;

struct BenchSettings {
  sw::tools::VolumeChoices volume;
  sw::tools::RenderChoices render;  // the transfer function alone
  std::string size = "512x512";
  int frames = 90;
  double stepDeg = 2.0;
  sw::bench::VolPackOptions peer;
  std::string outFrame0;
  std::string outFrame45;
};

int run(const BenchSettings& settings) {
  int64_t width = 0, height = 0;
  sw::parseSize2(settings.size, "--size", 1 << 15, width, height);
  if (settings.frames < 1) sw::fail("--frames", "needs at least one frame");
  if (!settings.outFrame45.empty() && settings.frames <= 45) {
    sw::fail("--out-frame45", "the path has only " + std::to_string(settings.frames) +
                                  " frames (use --frames 46 or more)");
  }

  const sw::Stopwatch loadClock;
  const sw::volume::TransferFunction& tf = settings.render.transferFunction;
  sw::volume::LoadOptions loadOptions = settings.volume.load;
  loadOptions.progress = false;
  const sw::volume::Volume volume = sw::volume::loadVolume(settings.volume.spec, loadOptions);
  const double loadMs = loadClock.elapsedMs();

  sw::bench::VolPackPeer peer(volume, tf, settings.peer);

  const int w = static_cast<int>(width), h = static_cast<int>(height);
  std::vector<double> times;
  nlohmann::json frames = nlohmann::json::array();
  for (int f = 0; f < settings.frames; ++f) {
    const double angleDeg = f * settings.stepDeg;
    const sw::bench::VolPackFrame frame = peer.renderRotation(angleDeg, w, h);
    times.push_back(frame.renderMs);
    frames.push_back({{"frame", f},
                      {"angle_deg", angleDeg},
                      {"render_ms", frame.renderMs},
                      {"principal_axis", frame.principalAxis},
                      {"intermediate_image", {frame.intermediateWidth, frame.intermediateHeight}}});
    if (f == 0 && !settings.outFrame0.empty()) sw::writePng(frame.image, settings.outFrame0);
    if (f == 45 && !settings.outFrame45.empty()) sw::writePng(frame.image, settings.outFrame45);
  }

  const auto& d = volume.dims();
  const auto& s = volume.spacing();
  const sw::bench::VolPackOptions& o = peer.options();
  const nlohmann::json result = {
      {"renderer", "volpack"},
      {"volpack_version", VP_VERSION},
      {"projection", "parallel"},
      {"threads", 1},
      {"volume",
       {{"source", volume.info.source},
        {"dims", {d.x, d.y, d.z}},
        {"spacing", {s.x, s.y, s.z}},
        {"type", sw::volume::sampleTypeName(volume.type())}}},
      {"transfer_function", tf.text()},
      {"image", {{"width", w}, {"height", h}}},
      {"path", {{"frames", settings.frames}, {"step_deg", settings.stepDeg}, {"axis", "y"}}},
      {"config",
       {{"shading", "lookup table, no lighting: colour = 255 * TF rgb of the sample"},
        {"color_channels", peer.colorChannels()},
        {"min_voxel_opacity", o.minVoxelOpacity},
        {"max_ray_opacity", o.maxRayOpacity},
        {"round_opacity", o.roundOpacity},
        {"ortho_height", o.orthoHeight},
        {"depth_cueing", false}}},
      {"classified_bytes", peer.classifiedBytes()},
      {"times_ms",
       {{"load", loadMs},
        {"classify", peer.classifyMs()},
        {"setup", peer.setupMs()},
        {"render_median", median(times)},
        {"render_min", *std::min_element(times.begin(), times.end())},
        {"render_max", *std::max_element(times.begin(), times.end())}}},
      {"frames", frames}};
  std::cout << result.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  BenchSettings settings;
  bool truncateOpacity = false;
  CLI::App app{
      "sw-volpack-bench: VolPack's vpRenderClassifiedVolume on a rotation about the "
      "vertical axis (parallel views, one thread); JSON on stdout."};
  // The volume must be uint8 (VolPack's classifier takes 8-bit samples).
  sw::tools::VolumeFlags volumeFlags;
  sw::tools::RenderFlags renderFlags;
  volumeFlags.add(app, "synthetic:engine", false);
  renderFlags.addTransferFunction(app);
  app.add_option("--size", settings.size, "image WxH (default 512x512)");
  app.add_option("--frames", settings.frames, "frames on the path (default 90)");
  app.add_option("--step-deg", settings.stepDeg, "degrees between frames (default 2)");
  app.add_option("--ortho", settings.peer.orthoHeight,
                 "world-space height of the parallel view (default 1.5)");
  app.add_option("--min-voxel-opacity", settings.peer.minVoxelOpacity,
                 "VP_MIN_VOXEL_OPACITY: classification drops voxels at or below it (default 0)");
  app.add_option("--max-ray-opacity", settings.peer.maxRayOpacity,
                 "VP_MAX_RAY_OPACITY: early ray termination threshold (default 0.99)");
  app.add_flag("--truncate-opacity", truncateOpacity,
               "leave VolPack's 8-bit opacity truncation as is (default: table biased to round)");
  app.add_flag("--grey", settings.peer.grey, "one colour channel (needs a grey TF such as ramp)");
  app.add_option("--out-frame0", settings.outFrame0, "write frame 0 as PNG");
  app.add_option("--out-frame45", settings.outFrame45, "write frame 45 as PNG");
  if (const auto status = sw::tools::parseOrExit(app, argc, argv, "sw-volpack-bench"))
    return *status;
  settings.peer.roundOpacity = !truncateOpacity;
  try {
    settings.volume = volumeFlags.resolve();
    settings.render = renderFlags.resolve();
    return run(settings);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-volpack-bench: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sw-volpack-bench: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sw-volpack-bench: unexpected error: %s\n", e.what());
    return 1;
  }
}
