// sw-bench: the paper's benchmark path (Schulze & Lang, section 5: 180 degrees about the
// vertical axis in 2-degree steps) rendered by shearwall's shear-warp in perspective and in
// parallel projection, by VolPack (Lacroute's parallel shear-warp) in its luminance and RGB
// modes, optionally by VTK's fixed-point CPU ray caster (--vtk), all in the same run, and by
// the reference ray caster on a subset of frames for accuracy.
//
// Every renderer draws frame f before any draws frame f + 1 (shear-warp perspective,
// shear-warp parallel, VolPack luminance, VolPack RGB, VTK): this machine's speed drifts by
// tens of percent over minutes (shared host), and interleaving puts the same drift into
// every column, so the ratios compare times measured side by side.
//
// Prints a summary (median ms per frame and stage, the ratios the targets are stated in, the
// cost model) on stdout; --json writes every number, per-frame times included.
// A benchmark, not a test: it checks nothing and never fails on a number; a peer that is
// missing or fails is reported and skipped.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "cli_support.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "compositor/frame_renderer.h"
#include "compositor/shear_warp_renderer.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/parse.h"
#include "core/progress.h"
#include "core/stopwatch.h"
#include "reference/image_metrics.h"
#include "reference/ray_caster.h"
#include "sw-bench/bench_summary.h"
#include "sw-bench/paper_command.h"
#include "sw-bench/shear_warp_series.h"
#include "sw-bench/thread_scaling.h"
#include "sw-bench/trade_command.h"
#include "sw-bench/volpack_peer.h"
#include "sw-bench/vtk_peer.h"
#include "volume/volume_loader.h"

namespace {

namespace swb = sw::bench;
namespace swc = sw::compositor;

using sw::tools::median;
using sw::tools::ratioOrNull;

struct Settings {
  sw::tools::VolumeChoices volume;
  // quality, shading, luminance, threads (default 1; 0: all cores); VolPack's maximum ray
  // opacity is the early termination.
  sw::tools::RenderChoices render;
  int width = 512, height = 512;
  int frames = 90;
  double stepDeg = 2.0;
  double distance = 2.8;  // volume lengths (the volume's longest edge is 1 world unit)
  double fovyDeg = 30.0;
  double orthoHeight = 1.5;
  int referenceEvery = 10;  // 0: no reference frames
  bool volpack = true;
  bool vtk = false;
  int vtkThreads = -1;      // -1: as --threads
  int scalingThreads = -1;  // --scaling-threads: -1 none, 0 all cores
  double vtkSampleDistance = 1.0;
  std::string vtkPython;
  std::string json;
  std::string framesDir;
};

int hardwareThreads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}
int resolveThreads(int threads) { return threads > 0 ? threads : hardwareThreads(); }

// One VolPack mode: its peer (null when skipped, with the reason) and its per-frame times.
struct VolPackColumn {
  std::unique_ptr<swb::VolPackPeer> peer;
  std::string skipped;
  std::vector<double> ms;
  std::vector<double> psnr;  // reference frames, against the parallel reference
  double setupMs = 0.0;
};

VolPackColumn makeVolPack(const Settings& s, const sw::volume::Volume& volume,
                          const sw::volume::TransferFunction& tf, bool grey) {
  VolPackColumn column;
  if (!s.volpack) {
    column.skipped = "--no-volpack";
    return column;
  }
  if (grey && !swb::isGreyTransferFunction(tf)) {
    column.skipped = "the transfer function is coloured (r, g, b differ at a control point)";
    return column;
  }
  swb::VolPackOptions options;
  options.maxRayOpacity = s.render.earlyTermination;
  options.orthoHeight = s.orthoHeight;
  options.grey = grey;
  try {
    column.peer = std::make_unique<swb::VolPackPeer>(volume, tf, options);
    column.setupMs = column.peer->setupMs();
  } catch (const sw::Error& e) {
    column.skipped = e.what();
  }
  return column;
}

struct VtkColumn {
  std::unique_ptr<swb::VtkPeer> peer;
  std::string skipped;  // never started
  std::vector<double> ms;
  int threadsAsked = 0;
  std::optional<double> psnrReference, psnrShearWarp;
  std::string failure;  // started, then failed
};

VtkColumn makeVtk(const Settings& s, const sw::volume::Volume& volume,
                  const sw::volume::TransferFunction& tf) {
  VtkColumn column;
  if (!s.vtk) {
    column.skipped = "not asked for (--vtk)";
    return column;
  }
  column.threadsAsked = resolveThreads(s.vtkThreads >= 0 ? s.vtkThreads : s.render.threads);
  swb::VtkPeerOptions options;
  options.python = s.vtkPython;
  options.threads = column.threadsAsked;
  options.sampleDistanceVoxels = s.vtkSampleDistance;
  options.width = s.width;
  options.height = s.height;
  options.fovyDeg = s.fovyDeg;
  options.distance = s.distance;
  options.stepDeg = s.stepDeg;
  column.peer = swb::VtkPeer::start(volume, tf, options, column.skipped);
  if (!column.peer) std::fprintf(stderr, "vtk peer skipped: %s\n", column.skipped.c_str());
  return column;
}

nlohmann::json psnrJson(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  return {{"median", median(values)}, {"min", *std::min_element(values.begin(), values.end())}};
}

std::optional<double> medianOrNull(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return median(values);
}

// PSNR of the reference frames (every --reference-every th) against each renderer.
struct Accuracy {
  std::vector<double> psnr, psnrMasked, referenceMs;
  sw::Image referenceFrame0;  // kept for the VTK picture check
};

// Everything one run measures, column by column.
struct Bench {
  const Settings& s;
  const sw::volume::Volume& volume;
  const sw::volume::TransferFunction& tf;
  swc::ShearWarpRenderer renderer;
  swc::FrameSettings frameSettings;
  // Buffers persist across frames, as a display loop keeps them: a fresh 4 MB image per
  // frame would time page faults. Classification of a new axis is timed apart as setup.
  swc::FrameBuffers perspectiveBuffers, parallelBuffers;
  swb::ShearWarpSeries perspective, parallel;
  double setupPerspectiveMs = 0.0, setupParallelMs = 0.0;
  sw::Image shearWarpFrame0;
  std::optional<swb::ThreadScaling> scaling;  // --scaling-threads
  VolPackColumn luminance, rgb;
  VtkColumn vtk;
  Accuracy accuracy;

  Bench(const Settings& settings, const sw::volume::Volume& v,
        const sw::volume::TransferFunction& t)
      : s(settings),
        volume(v),
        tf(t),
        renderer(v, t),
        frameSettings(s.render.frameSettings(s.width, s.height)) {
    if (s.scalingThreads >= 0) {
      scaling.emplace();
      scaling->settings = frameSettings;
      scaling->settings.threads = s.scalingThreads;
    }
  }
};

// The --scaling-threads column's frame of the same camera, right after the --threads one
// (thread_scaling.h), and whether it drew the same pixels.
void renderScaledFrame(Bench& b, const sw::CameraSpec& camera, bool perspective) {
  swb::ThreadScaling& t = *b.scaling;
  swc::FrameBuffers& buffers = perspective ? t.perspectiveBuffers : t.parallelBuffers;
  const swc::FrameResult r = swc::renderFrame(b.renderer, camera, t.settings, buffers);
  (perspective ? t.perspective : t.parallel).add(r);
  const sw::Image& base = (perspective ? b.perspectiveBuffers : b.parallelBuffers).screen;
  if (base.pixels() != buffers.screen.pixels()) t.imagesIdentical = false;
}

// Reference ray casts of this frame (perspective, and parallel where VolPack ran) and the
// PSNR of every renderer's image of it.
void measureAccuracy(Bench& b, int frame, const sw::CameraSpec& camera, const sw::CameraSpec& ortho,
                     const swb::VolPackFrame& vpLuminance, const swb::VolPackFrame& vpRgb) {
  const Settings& s = b.s;
  const sw::Stopwatch clock;
  const sw::reference::RayCastOptions options;
  const sw::Image reference =
      sw::reference::rayCast(b.volume, b.tf, camera, s.width, s.height, options);
  b.accuracy.referenceMs.push_back(clock.elapsedMs());
  if (frame == 0) b.accuracy.referenceFrame0 = reference;
  const auto c = sw::reference::compareImages(reference, b.perspectiveBuffers.screen);
  b.accuracy.psnr.push_back(c.psnr);
  b.accuracy.psnrMasked.push_back(c.psnrMasked);
  if (b.luminance.peer || b.rgb.peer) {
    const sw::Image referenceParallel =
        sw::reference::rayCast(b.volume, b.tf, ortho, s.width, s.height, options);
    if (b.luminance.peer)
      b.luminance.psnr.push_back(
          sw::reference::compareImages(referenceParallel, vpLuminance.image).psnr);
    if (b.rgb.peer)
      b.rgb.psnr.push_back(sw::reference::compareImages(referenceParallel, vpRgb.image).psnr);
  }
  if (!s.framesDir.empty()) {
    const std::string stem = s.framesDir + "/frame" + std::to_string(frame);
    sw::writePng(b.perspectiveBuffers.screen, stem + "-shearwarp.png");
    sw::writePng(reference, stem + "-reference.png");
    sw::writePng(b.parallelBuffers.screen, stem + "-parallel.png");
    if (b.luminance.peer) sw::writePng(vpLuminance.image, stem + "-volpack-luminance.png");
    if (b.rgb.peer) sw::writePng(vpRgb.image, stem + "-volpack.png");
  }
}

// Frame `frame` of every column, in the order of the file comment.
void renderFrameEverywhere(Bench& b, int frame) {
  const Settings& s = b.s;
  const double angle = frame * s.stepDeg;
  const sw::CameraSpec camera = sw::tools::rotationCamera(frame, s.stepDeg, s.distance, s.fovyDeg);
  sw::CameraSpec ortho = camera;
  ortho.projection = sw::Projection::kParallel;
  ortho.orthoHeight = s.orthoHeight;

  const swc::FrameResult p =
      swc::renderFrame(b.renderer, camera, b.frameSettings, b.perspectiveBuffers);
  b.setupPerspectiveMs += p.setupMs;
  b.perspective.add(p);
  if (frame == 0) b.shearWarpFrame0 = b.perspectiveBuffers.screen;
  if (b.scaling) renderScaledFrame(b, camera, true);
  const swc::FrameResult q =
      swc::renderFrame(b.renderer, ortho, b.frameSettings, b.parallelBuffers);
  b.setupParallelMs += q.setupMs;
  b.parallel.add(q);
  if (b.scaling) renderScaledFrame(b, ortho, false);
  swb::VolPackFrame vpLuminance, vpRgb;
  if (b.luminance.peer) {
    vpLuminance = b.luminance.peer->renderRotation(angle, s.width, s.height);
    b.luminance.ms.push_back(vpLuminance.renderMs);
  }
  if (b.rgb.peer) {
    vpRgb = b.rgb.peer->renderRotation(angle, s.width, s.height);
    b.rgb.ms.push_back(vpRgb.renderMs);
  }
  if (b.vtk.peer) {
    if (const std::optional<double> ms = b.vtk.peer->renderFrame(frame)) b.vtk.ms.push_back(*ms);
  }
  if (s.referenceEvery > 0 && frame % s.referenceEvery == 0)
    measureAccuracy(b, frame, camera, ortho, vpLuminance, vpRgb);
}

// VTK's frame 0 against the reference and against shear-warp: the same picture shows that
// placement, TF mapping, opacity unit distance and camera follow the contract.
void checkVtkPicture(Bench& b) {
  const Settings& s = b.s;
  if (const std::optional<sw::Image> image = b.vtk.peer->capture(0)) {
    if (b.accuracy.referenceFrame0.empty()) {
      b.accuracy.referenceFrame0 = sw::reference::rayCast(
          b.volume, b.tf, sw::tools::rotationCamera(0, s.stepDeg, s.distance, s.fovyDeg), s.width,
          s.height, {});
    }
    b.vtk.psnrReference = sw::reference::compareImages(b.accuracy.referenceFrame0, *image).psnr;
    b.vtk.psnrShearWarp = sw::reference::compareImages(b.shearWarpFrame0, *image).psnr;
    if (!s.framesDir.empty()) sw::writePng(*image, s.framesDir + "/frame0-vtk.png");
  }
  b.vtk.failure = b.vtk.peer->failure();
}

nlohmann::json vtkJson(const Bench& b) {
  const VtkColumn& vtk = b.vtk;
  if (!vtk.peer) return {{"ran", false}, {"skipped", vtk.skipped}};
  const swb::VtkPeerInfo& info = vtk.peer->info();
  nlohmann::json j = {{"ran", true},
                      {"mapper", "vtkFixedPointVolumeRayCastMapper"},
                      {"vtk_version", info.vtkVersion},
                      {"python", info.python},
                      {"threads_asked", vtk.threadsAsked},
                      {"threads_used", info.threads},
                      {"sample_distance_voxels", b.s.vtkSampleDistance},
                      {"sample_distance_world", info.sampleDistanceWorld},
                      {"opacity_unit_distance_world", info.opacityUnitDistanceWorld},
                      {"warmup_ms", info.warmupMs},
                      {"frames_rendered", vtk.ms.size()},
                      {"median_ms", swb::jsonOrNull(medianOrNull(vtk.ms))},
                      {"psnr_frame0_vs_reference", swb::jsonOrNull(vtk.psnrReference)},
                      {"psnr_frame0_vs_shearwarp_perspective", swb::jsonOrNull(vtk.psnrShearWarp)}};
  if (!vtk.failure.empty()) j["failure"] = vtk.failure;
  return j;
}

// The reference frames' PSNR, when there were any (--reference-every 0: none).
void addAccuracyJson(const Bench& b, nlohmann::json& r) {
  const Accuracy& a = b.accuracy;
  if (a.psnr.empty()) return;
  r["reference_frames"] = a.psnr.size();
  r["reference_median_ms"] = median(a.referenceMs);
  r["psnr_shearwarp_vs_reference"] = {{"median", median(a.psnr)},
                                      {"min", *std::min_element(a.psnr.begin(), a.psnr.end())},
                                      {"median_masked", median(a.psnrMasked)}};
  r["psnr_volpack_parallel_vs_reference"] = psnrJson(b.rgb.psnr);
  r["psnr_volpack_luminance_parallel_vs_reference"] = psnrJson(b.luminance.psnr);
}

// The columns that ran, in the order each frame visits them.
nlohmann::json frameOrderJson(const Bench& b) {
  nlohmann::json order = {"shearwarp_perspective"};
  if (b.scaling) order.push_back("shearwarp_perspective_scaling");
  order.push_back("shearwarp_parallel");
  if (b.scaling) order.push_back("shearwarp_parallel_scaling");
  if (b.luminance.peer) order.push_back("volpack_luminance");
  if (b.rgb.peer) order.push_back("volpack_rgb");
  if (b.vtk.peer) order.push_back("vtk");
  return order;
}

// --scaling-threads: its column, its speed-ups and its per-frame times.
void addScalingJson(const Bench& b, nlohmann::json& r) {
  if (!b.scaling) return;
  r["scaling"] = swb::threadScalingJson(*b.scaling, resolveThreads(b.s.scalingThreads),
                                        b.perspective, b.parallel);
  r["per_frame_ms"]["perspective_frame_scaling"] = b.scaling->perspective.frameMs();
  r["per_frame_ms"]["parallel_frame_scaling"] = b.scaling->parallel.frameMs();
}

nlohmann::json resultJson(const Bench& b) {
  const Settings& s = b.s;
  const double perspectiveFrame = b.perspective.frameMedianMs();
  const double parallelFrame = b.parallel.frameMedianMs();
  const double perspectiveComposite = b.perspective.compositeMedianMs();
  const double parallelComposite = b.parallel.compositeMedianMs();
  const std::optional<double> luminanceMs = medianOrNull(b.luminance.ms);
  const std::optional<double> rgbMs = medianOrNull(b.rgb.ms);
  const std::optional<double> vtkMs = medianOrNull(b.vtk.ms);
  const auto ratio = [](double numerator, const std::optional<double>& denominator) {
    return swb::jsonOrNull(denominator ? ratioOrNull(numerator, *denominator) : std::nullopt);
  };

  nlohmann::json r = {
      {"volume", s.volume.spec},
      {"dims", {b.volume.dims().x, b.volume.dims().y, b.volume.dims().z}},
      {"transfer_function", b.tf.text()},
      {"transfer_function_grey", swb::isGreyTransferFunction(b.tf)},
      {"size", {s.width, s.height}},
      {"frames", s.frames},
      {"step_deg", s.stepDeg},
      {"eye_distance", s.distance},
      {"fovy_deg", s.fovyDeg},
      {"ortho_height", s.orthoHeight},
      {"quality", s.render.quality},
      {"early_termination", s.render.earlyTermination},
      {"intermediate_layout",
       sw::compositor::pixelLayoutName(b.renderer.intermediateLayout(b.frameSettings.options))},
      {"threads", s.render.threads},
      {"threads_used", resolveThreads(s.render.threads)},
      {"frame_order", frameOrderJson(b)},
      {"setup_ms",
       {{"classify_perspective_axes", b.setupPerspectiveMs},
        {"classify_parallel_axes", b.setupParallelMs},
        {"volpack_luminance_classify", b.luminance.setupMs},
        {"volpack_rgb_classify", b.rgb.setupMs}}},
      {"classified_memory_bytes", b.renderer.classifiedMemoryBytes()},
      {"perspective_median_ms", b.perspective.mediansJson()},
      {"parallel_median_ms", b.parallel.mediansJson()},
      {"perspective_median_samples", b.perspective.samplesMedian()},
      {"parallel_median_samples", b.parallel.samplesMedian()},
      {"perspective_cost_model", b.perspective.costModelJson()},
      {"parallel_cost_model", b.parallel.costModelJson()},
      {"perspective_warp_share_of_frame", swb::jsonOrNull(b.perspective.warpShareMedian())},
      {"parallel_warp_share_of_frame", swb::jsonOrNull(b.parallel.warpShareMedian())},
      {"volpack_threads", 1},
      {"volpack_luminance_median_ms", swb::jsonOrNull(luminanceMs)},
      {"volpack_rgb_median_ms", swb::jsonOrNull(rgbMs)},
      {"ratio_perspective_frame_to_volpack_luminance", ratio(perspectiveFrame, luminanceMs)},
      {"ratio_parallel_frame_to_volpack_luminance", ratio(parallelFrame, luminanceMs)},
      {"ratio_perspective_frame_to_volpack_rgb", ratio(perspectiveFrame, rgbMs)},
      {"ratio_parallel_frame_to_volpack_rgb", ratio(parallelFrame, rgbMs)},
      {"ratio_perspective_composite_to_volpack_luminance",
       ratio(perspectiveComposite, luminanceMs)},
      {"ratio_parallel_composite_to_volpack_luminance", ratio(parallelComposite, luminanceMs)},
      {"ratio_perspective_composite_to_volpack_rgb", ratio(perspectiveComposite, rgbMs)},
      {"ratio_parallel_composite_to_volpack_rgb", ratio(parallelComposite, rgbMs)},
      {"vtk", vtkJson(b)},
      {"ratio_vtk_to_perspective_frame",
       swb::jsonOrNull(vtkMs ? ratioOrNull(*vtkMs, perspectiveFrame) : std::nullopt)},
      {"per_frame_ms",
       {{"perspective_frame", b.perspective.frameMs()},
        {"parallel_frame", b.parallel.frameMs()},
        {"volpack_luminance", b.luminance.ms},
        {"volpack_rgb", b.rgb.ms},
        {"vtk", b.vtk.ms}}}};
  addScalingJson(b, r);
  if (!b.luminance.peer) r["volpack_luminance_skipped"] = b.luminance.skipped;
  if (!b.rgb.peer) r["volpack_rgb_skipped"] = b.rgb.skipped;
  addAccuracyJson(b, r);
  return r;
}

int run(const Settings& s) {
  const sw::volume::Volume volume = sw::volume::loadVolume(s.volume.spec, s.volume.load);
  const sw::volume::TransferFunction& tf = s.render.transferFunction;
  Bench b(s, volume, tf);
  b.luminance = makeVolPack(s, volume, tf, true);
  b.rgb = makeVolPack(s, volume, tf, false);
  if (s.volpack && !b.luminance.peer)
    std::fprintf(stderr, "volpack luminance skipped: %s\n", b.luminance.skipped.c_str());
  if (s.volpack && !b.rgb.peer)
    std::fprintf(stderr, "volpack RGB skipped: %s\n", b.rgb.skipped.c_str());
  b.vtk = makeVtk(s, volume, tf);

  // On a terminal only (core/progress.h), so logs and captured output carry no carriage
  // returns.
  sw::Progress progress("sw-bench frames", static_cast<uint64_t>(s.frames), stderr, 0);
  for (int frame = 0; frame < s.frames; ++frame) {
    renderFrameEverywhere(b, frame);
    progress.update(static_cast<uint64_t>(frame) + 1);
  }
  progress.finish();
  if (b.vtk.peer) checkVtkPicture(b);

  const nlohmann::json result = resultJson(b);
  swb::printSummary(result, stdout);
  if (!s.json.empty()) {
    const std::string text = result.dump(2) + "\n";
    sw::writeFileAtomically(s.json,
                            [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
    std::printf("json: %s\n", s.json.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  CLI::App app{
      "sw-bench: shear-warp (perspective and parallel), VolPack (luminance and RGB), VTK "
      "(--vtk) and the reference on the paper's rotation path, interleaved frame by frame; "
      "median ms per frame and stage, ratios and cost model"};
  std::string size = "512x512";
  bool noVolpack = false;
  sw::tools::VolumeFlags volumeFlags;
  // One thread: VolPack has one, and the ratios compare like with like.
  sw::tools::RenderFlags renderFlags({.quality = 1.0, .threads = 1});
  volumeFlags.add(app, "synthetic:engine", false);
  renderFlags.addTransferFunction(app);
  renderFlags.addQuality(app);
  renderFlags.addShading(app);
  renderFlags.addClassification(app);
  renderFlags.addLuminance(app);
  renderFlags.addThreads(app);
  app.add_option("--size", size, "output WxH (default 512x512)");
  app.add_option("--frames", s.frames, "frames (default 90)");
  app.add_option("--step-deg", s.stepDeg, "degrees per frame about the vertical axis (default 2)");
  app.add_option("--distance", s.distance, "eye distance in volume lengths (default 2.8)");
  app.add_option("--fovy", s.fovyDeg, "vertical field of view (default 30)");
  app.add_option("--ortho", s.orthoHeight, "parallel view height (default 1.5)");
  app.add_option("--reference-every", s.referenceEvery,
                 "ray cast every Nth frame for the PSNR (default 10; 0: none)");
  app.add_flag("--no-volpack", noVolpack, "skip VolPack");
  app.add_flag("--vtk", s.vtk,
               "also VTK's fixed-point CPU ray caster (python3-vtk9 and Xvfb; skipped with a "
               "reason when missing)");
  app.add_option("--vtk-threads", s.vtkThreads, "VTK's threads (default: --threads; 0: all cores)");
  app.add_option("--scaling-threads", s.scalingThreads,
                 "also render every shear-warp frame with this many threads (0: all cores) "
                 "right after the --threads one, and print the speed-up frame by frame");
  app.add_option("--vtk-sample-distance", s.vtkSampleDistance,
                 "VTK's ray step in voxels of the smallest spacing (default 1)");
  app.add_option("--vtk-python", s.vtkPython,
                 "python with VTK (default /usr/bin/python3, else python3 on PATH)");
  app.add_option("--json", s.json, "also write every number here");
  app.add_option("--frames-dir", s.framesDir, "write the reference frames' images here");
  swb::TradeCommand trade;
  trade.add(app);
  swb::PaperCommand paper;
  paper.add(app);
  if (const auto status = sw::tools::parseOrExit(app, argc, argv, "sw-bench")) return *status;
  if (trade.chosen()) return trade.run();
  if (paper.chosen()) return paper.run();
  try {
    s.volume = volumeFlags.resolve();
    s.render = renderFlags.resolve();
    int64_t w = 0, h = 0;
    sw::parseSize2(size, "--size", 16384, w, h);
    s.width = static_cast<int>(w);
    s.height = static_cast<int>(h);
    s.volpack = !noVolpack;
    if (s.frames < 1) sw::fail("--frames", "at least one frame");
    if (s.vtkThreads < -1) sw::fail("--vtk-threads", "must be 0 (all cores) or a positive count");
    if (app.count("--scaling-threads") && !(s.scalingThreads >= 0 && s.scalingThreads <= 1024))
      sw::fail("--scaling-threads", "must be 0 (all cores) or a count up to 1024");
    if (!(s.vtkSampleDistance > 0.0 && std::isfinite(s.vtkSampleDistance)))
      sw::fail("--vtk-sample-distance", "a positive number of voxels");
    return run(s);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-bench: %s\n", e.what());
    return 1;
  }
}
