// sw-bench: the paper's benchmark path (Schulze & Lang, section 5: 180 degrees about the
// vertical axis in 2-degree steps) rendered by shearwall's shear-warp in perspective and in
// parallel projection, by VolPack (Lacroute's parallel shear-warp) on the same volume and
// views in the same run, and by the reference ray caster on a subset of frames for accuracy.
// Prints median milliseconds per frame per stage and the ratios the targets are stated in.
// A benchmark, not a test: it checks nothing and never fails on a number.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "bench_support.h"
#include "cli_support.h"
#include "compositor/frame_renderer.h"
#include "compositor/shear_warp_renderer.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/parse.h"
#include "core/stopwatch.h"
#include "reference/image_metrics.h"
#include "reference/ray_caster.h"
#include "sw-bench/volpack_peer.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace {

namespace swc = sw::compositor;

using sw::tools::median;

struct Settings {
  std::string volume = "synthetic:engine";
  std::string tf = "ramp";
  int width = 512, height = 512;
  int frames = 90;
  double stepDeg = 2.0;
  double distance = 2.8;  // volume lengths (the volume's longest edge is 1 world unit)
  double fovyDeg = 30.0;
  double orthoHeight = 1.5;
  double quality = 1.0;
  double earlyTermination = 0.99;
  int threads = 1;
  int referenceEvery = 10;  // 0: no reference frames
  bool volpack = true;
  std::string json;
  std::string framesDir;
};

struct FrameTimes {
  std::vector<double> plan, composite, warp, samples;
};

// One frame through the same steps as sw-render; classification of a new axis happens in
// prepare() and is timed apart as setup.
struct ShearWarpFrame {
  const sw::Image* image = nullptr;  // the buffers' screen image, valid until the next frame
  double planMs = 0, compositeMs = 0, warpMs = 0;
  int64_t samples = 0;
};

// One frame through the same code as sw-render (compositor/frame_renderer.h), one thread;
// classification of a new axis is timed apart as setup. The buffers persist across frames,
// as a display loop keeps them: a fresh 4 MB image per frame would time page faults.
ShearWarpFrame renderShearWarp(swc::ShearWarpRenderer& renderer, const sw::CameraSpec& camera,
                               const Settings& s, double& setupMs, swc::FrameBuffers& buffers) {
  swc::FrameSettings settings;
  settings.width = s.width;
  settings.height = s.height;
  settings.quality = s.quality;
  settings.options.earlyTermination = static_cast<float>(s.earlyTermination);
  settings.threads = s.threads;
  const swc::FrameResult r = swc::renderFrame(renderer, camera, settings, buffers);
  setupMs += r.setupMs;
  return {&buffers.screen, r.planMs, r.compositeMs, r.warpMs, r.stats.samples};
}

int run(const Settings& s) {
  const sw::volume::Volume volume = sw::volume::loadVolume(s.volume, {});
  const sw::volume::TransferFunction tf = sw::volume::TransferFunction::parse(s.tf);
  swc::ShearWarpRenderer renderer(volume, tf);
  double setupPerspectiveMs = 0.0, setupParallelMs = 0.0;

  FrameTimes perspective, parallel;
  swc::FrameBuffers perspectiveBuffers, parallelBuffers;
  std::vector<double> volpackMs, psnr, psnrMasked, referenceMs, volpackPsnr;
  std::unique_ptr<sw::bench::VolPackPeer> peer;
  double volpackSetupMs = 0.0;
  if (s.volpack) {
    sw::bench::VolPackOptions options;
    options.maxRayOpacity = s.earlyTermination;
    options.orthoHeight = s.orthoHeight;
    peer = std::make_unique<sw::bench::VolPackPeer>(volume, tf, options);
    volpackSetupMs = peer->setupMs();
  }
  for (int frame = 0; frame < s.frames; ++frame) {
    const double angle = frame * s.stepDeg;
    const double radians = angle * std::numbers::pi / 180.0;
    const glm::dvec3 direction(std::sin(radians), 0.0, std::cos(radians));
    sw::CameraSpec camera;
    camera.eye = direction * s.distance;
    camera.fovyDeg = s.fovyDeg;
    const ShearWarpFrame p =
        renderShearWarp(renderer, camera, s, setupPerspectiveMs, perspectiveBuffers);
    perspective.plan.push_back(p.planMs);
    perspective.composite.push_back(p.compositeMs);
    perspective.warp.push_back(p.warpMs);
    perspective.samples.push_back(static_cast<double>(p.samples));

    sw::CameraSpec ortho = camera;
    ortho.projection = sw::Projection::kParallel;
    ortho.orthoHeight = s.orthoHeight;
    const ShearWarpFrame q = renderShearWarp(renderer, ortho, s, setupParallelMs, parallelBuffers);
    parallel.plan.push_back(q.planMs);
    parallel.composite.push_back(q.compositeMs);
    parallel.warp.push_back(q.warpMs);
    parallel.samples.push_back(static_cast<double>(q.samples));

    sw::bench::VolPackFrame vp;
    if (peer) {
      vp = peer->renderRotation(angle, s.width, s.height);
      volpackMs.push_back(vp.renderMs);
    }
    if (s.referenceEvery > 0 && frame % s.referenceEvery == 0) {
      const sw::Stopwatch clock;
      sw::reference::RayCastOptions options;
      const sw::Image reference =
          sw::reference::rayCast(volume, tf, camera, s.width, s.height, options);
      referenceMs.push_back(clock.elapsedMs());
      const auto c = sw::reference::compareImages(reference, *p.image);
      psnr.push_back(c.psnr);
      psnrMasked.push_back(c.psnrMasked);
      if (peer) {
        const sw::Image referenceParallel =
            sw::reference::rayCast(volume, tf, ortho, s.width, s.height, options);
        volpackPsnr.push_back(sw::reference::compareImages(referenceParallel, vp.image).psnr);
      }
      if (!s.framesDir.empty()) {
        const std::string stem = s.framesDir + "/frame" + std::to_string(frame);
        sw::writePng(*p.image, stem + "-shearwarp.png");
        sw::writePng(reference, stem + "-reference.png");
        sw::writePng(*q.image, stem + "-parallel.png");
        if (peer) sw::writePng(vp.image, stem + "-volpack.png");
      }
    }
    std::fprintf(stderr, "\rframe %d/%d", frame + 1, s.frames);
  }
  std::fprintf(stderr, "\n");

  const double perspectiveComposite = median(perspective.composite);
  const double perspectiveFrame =
      median(perspective.composite) + median(perspective.warp) + median(perspective.plan);
  const double parallelFrame =
      median(parallel.composite) + median(parallel.warp) + median(parallel.plan);
  const double volpack = median(volpackMs);
  nlohmann::json result = {{"volume", s.volume},
                           {"dims", {volume.dims().x, volume.dims().y, volume.dims().z}},
                           {"transfer_function", tf.text()},
                           {"size", {s.width, s.height}},
                           {"frames", s.frames},
                           {"step_deg", s.stepDeg},
                           {"eye_distance", s.distance},
                           {"fovy_deg", s.fovyDeg},
                           {"ortho_height", s.orthoHeight},
                           {"quality", s.quality},
                           {"early_termination", s.earlyTermination},
                           {"threads", s.threads},
                           {"setup_ms",
                            {{"classify_perspective_axes", setupPerspectiveMs},
                             {"classify_parallel_axes", setupParallelMs},
                             {"volpack_classify", volpackSetupMs}}},
                           {"classified_memory_bytes", renderer.classifiedMemoryBytes()},
                           {"perspective_median_ms",
                            {{"plan", median(perspective.plan)},
                             {"composite", perspectiveComposite},
                             {"warp", median(perspective.warp)},
                             {"frame", perspectiveFrame}}},
                           {"parallel_median_ms",
                            {{"plan", median(parallel.plan)},
                             {"composite", median(parallel.composite)},
                             {"warp", median(parallel.warp)},
                             {"frame", parallelFrame}}},
                           {"perspective_median_samples", median(perspective.samples)},
                           {"parallel_median_samples", median(parallel.samples)}};
  if (peer) {
    result["volpack_median_ms"] = volpack;
    result["ratio_perspective_composite_to_volpack"] = perspectiveComposite / volpack;
    result["ratio_parallel_frame_to_volpack"] = parallelFrame / volpack;
    result["ratio_parallel_composite_to_volpack"] = median(parallel.composite) / volpack;
  }
  if (!psnr.empty()) {
    result["reference_frames"] = psnr.size();
    result["reference_median_ms"] = median(referenceMs);
    result["psnr_shearwarp_vs_reference"] = {{"median", median(psnr)},
                                             {"min", *std::min_element(psnr.begin(), psnr.end())},
                                             {"median_masked", median(psnrMasked)}};
    if (!volpackPsnr.empty())
      result["psnr_volpack_parallel_vs_reference"] = {
          {"median", median(volpackPsnr)},
          {"min", *std::min_element(volpackPsnr.begin(), volpackPsnr.end())}};
  }
  std::cout << result.dump(2) << "\n";
  if (!s.json.empty()) {
    const std::string text = result.dump(2) + "\n";
    sw::writeFileAtomically(s.json,
                            [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "sw-bench: shear-warp (perspective and parallel), VolPack and the reference on "
      "the paper's rotation path; median ms per stage as JSON"};
  std::string size = "512x512";
  bool noVolpack = false;
  app.add_option("--volume", s.volume, "volume (default synthetic:engine)");
  app.add_option("--tf", s.tf, "transfer function (default ramp)");
  app.add_option("--size", size, "output WxH (default 512x512)");
  app.add_option("--frames", s.frames, "frames (default 90)");
  app.add_option("--step-deg", s.stepDeg, "degrees per frame about the vertical axis (default 2)");
  app.add_option("--distance", s.distance, "eye distance in volume lengths (default 2.8)");
  app.add_option("--fovy", s.fovyDeg, "vertical field of view (default 30)");
  app.add_option("--ortho", s.orthoHeight, "parallel view height (default 1.5)");
  app.add_option("--quality", s.quality, "intermediate pixels per voxel (default 1)");
  app.add_option("--early-termination", s.earlyTermination, "(default 0.99, also VolPack's)");
  app.add_option("--reference-every", s.referenceEvery,
                 "ray cast every Nth frame for the PSNR (default 10; 0: none)");
  app.add_flag("--no-volpack", noVolpack, "skip VolPack");
  app.add_option("--json", s.json, "also write the result here");
  app.add_option("--frames-dir", s.framesDir, "write the reference frames' images here");
  if (const auto status = sw::tools::parseOrExit(app, argc, argv, "sw-bench")) return *status;
  try {
    int64_t w = 0, h = 0;
    sw::parseSize2(size, "--size", 16384, w, h);
    s.width = static_cast<int>(w);
    s.height = static_cast<int>(h);
    s.volpack = !noVolpack;
    if (s.frames < 1) sw::fail("--frames", "at least one frame");
    return run(s);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-bench: %s\n", e.what());
    return 1;
  }
}
