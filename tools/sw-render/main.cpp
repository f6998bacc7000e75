// sw-render: one image of one volume from one camera, as docs/rendering-contract.md specifies; the
// command every check and comparison calls. Stages are timed separately so that setup (loading,
// classification) never hides inside per-frame numbers.

#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "compositor/frame_renderer.h"
#include "compositor/shear_warp_renderer.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/stopwatch.h"
#include "net/wire_round_trip.h"
#include "reference/ray_caster.h"
#include "sw-render/render_options.h"
#include "volume/header_window.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"
#include "volume/world_axes.h"

namespace {

nlohmann::json volumeJson(const sw::volume::Volume& volume) {
  const auto& d = volume.dims();
  const auto& s = volume.spacing();
  nlohmann::json json = {{"source", volume.info.source},
                         {"format", volume.info.format},
                         {"dims", {d.x, d.y, d.z}},
                         {"spacing", {s.x, s.y, s.z}},
                         {"type", sw::volume::sampleTypeName(volume.type())},
                         {"orientation", volume.info.orientation},
                         {"note", volume.info.note}};
  if (volume.type() == sw::volume::SampleType::kFloat32) {
    json["range"] = {volume.rangeMin(), volume.rangeMax()};
    json["nan_samples"] = volume.nanCount();
    json["inf_samples"] = volume.infCount();
  }
  return json;
}

struct Rendered {
  sw::Image image;
  nlohmann::json stats;  // renderer-specific fields
  double setupMs = 0.0;
  double renderMs = 0.0;
};

Rendered renderRaycast(const sw::tools::RenderSettings& settings, const sw::volume::Volume& volume,
                       const sw::volume::TransferFunction& tf) {
  Rendered result;
  const sw::Stopwatch clock;
  sw::reference::RayCastStats rayStats;
  result.image = sw::reference::rayCast(volume, tf, settings.camera, settings.width,
                                        settings.height, settings.rayCast, &rayStats);
  result.renderMs = clock.elapsedMs();
  result.stats = {{"renderer", "raycast"},
                  {"principal_axis", nullptr},
                  {"intermediate_image", nullptr},
                  {"samples_composited", rayStats.samples},
                  {"rays", rayStats.rays},
                  {"rays_terminated_early", rayStats.terminatedEarly},
                  {"step",
                   {{"mode", settings.rayCast.step == 0.0 ? "auto" : "fixed"},
                    {"voxels", settings.rayCast.step},
                    {"finest_used_voxels", rayStats.finestStepUsed},
                    {"rays_at_min_step", rayStats.raysAtMinStep}}}};
  return result;
}

Rendered renderShearWarp(const sw::tools::RenderSettings& settings,
                         const sw::volume::Volume& volume, const sw::volume::TransferFunction& tf) {
  namespace swc = sw::compositor;
  Rendered result;
  const sw::Stopwatch setupClock;
  swc::ShearWarpRenderer renderer(volume, tf);
  result.setupMs = setupClock.elapsedMs();  // the table; classification is timed per axis below

  swc::FrameSettings frame = settings.render.frameSettings(settings.width, settings.height);
  // One budget for the run: the volume was loaded within it, and the frame counts the volume
  // again with what it adds (docs/architecture.md, "Memory").
  frame.memoryBudgetBytes = settings.volume.load.memoryBudgetBytes;
  swc::FrameBuffers buffers;
  const swc::FrameResult r = swc::renderFrame(renderer, settings.camera, frame, buffers);
  result.setupMs += r.setupMs;
  result.renderMs = r.planMs + r.compositeMs + r.warpMs;
  const sw::net::PixelFormat format = settings.render.pixelFormat;
  if (format != sw::net::PixelFormat::kFloat32) {
    // What a display receiving this format shows: the images through the wire's encoding,
    // then warped again (net/wire_round_trip.h).
    sw::net::WireRoundTrip wire;
    swc::warpPlanToScreen(r.plan,
                          wire.run(buffers.intermediate, sw::net::Codec::kRleWindow, format),
                          frame.background, buffers.screen, buffers.pool.get());
  }
  result.image = std::move(buffers.screen);

  const swc::ViewPlan& plan = r.plan;
  const char* axisNames[] = {"x", "y", "z"};
  nlohmann::json parts = nlohmann::json::array();
  nlohmann::json axes = nlohmann::json::array();
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    const swc::Factorization& f = plan.parts[p];
    const swc::PixelWindow window = buffers.intermediate[p].touchedWindow();
    axes.push_back(std::string(f.reversed ? "-" : "+") + axisNames[f.principalAxis]);
    parts.push_back({{"principal_axis", axisNames[f.principalAxis]},
                     {"slice_order", f.reversed ? "descending" : "ascending"},
                     {"slices", f.nk},
                     {"width", f.imageWidth},
                     {"height", f.imageHeight},
                     {"texture",
                      {swc::IntermediateImage::textureSize(f.imageWidth),
                       swc::IntermediateImage::textureSize(f.imageHeight)}},
                     {"window", {window.x0, window.y0, window.x1, window.y1}},
                     {"front_pixels_per_voxel", f.sliceScale(0.0)}});
  }
  const glm::vec3 tint = renderer.intermediateTint(frame.options);
  result.stats = {
      {"renderer", "shearwarp"},
      {"principal_axis", plan.single || plan.parts.size() == 1
                             ? nlohmann::json(axisNames[plan.parts[0].principalAxis])
                             : nlohmann::json(axes)},
      {"pyramid_split", !plan.parts.empty() && plan.parts[0].pyramid},
      {"intermediate_image", plan.parts.size() == 1 ? parts[0] : parts},
      {"quality", settings.render.quality},
      {"interpolation", sw::tools::interpolationName(settings.render.interpolation)},
      {"early_termination", settings.render.earlyTermination},
      {"opacity_correction", sw::tools::opacityCorrectionName(settings.render.opacityCorrection)},
      {"samples_composited", r.stats.samples},
      {"samples_skipped_rle", r.stats.skippedByRle},
      {"samples_skipped_opaque", r.stats.skippedOpaque},
      {"samples_by_simd_kernel", r.stats.spanSamples},
      {"pixel_slices_visited", r.stats.pixelsVisited},
      {"runs_visited", r.stats.runsVisited},
      {"slice_rows", r.stats.sliceRows},
      {"classified_bytes_read", r.stats.bytesRead},
      {"warped_pixels", r.warpedPixels},
      {"format", sw::net::pixelFormatName(format)},
      {"classified_axes", renderer.builtAxes()},
      {"classified_colour_channels", renderer.classifiedColourChannels(frame.options)},
      {"intermediate_layout", swc::pixelLayoutName(renderer.intermediateLayout(frame.options))},
      {"intermediate_tint", {tint.r, tint.g, tint.b}},
      {"transfer_function_table_entries", renderer.tableEntries()},
      {"classified_memory_bytes", renderer.classifiedMemoryBytes()},
      {"plan_ms", r.planMs},
      {"classify_ms", r.setupMs},
      {"composite_ms", r.compositeMs},
      {"warp_ms", r.warpMs}};
  return result;
}

int run(const sw::tools::RenderSettings& settings) {
  const sw::Stopwatch loadClock;
  const sw::volume::Volume volume =
      sw::volume::loadVolume(settings.volume.spec, settings.volume.load);
  const sw::volume::TransferFunction tf = settings.render.headerWindow
                                              ? sw::volume::headerWindowRamp(volume)
                                              : settings.render.transferFunction;
  const double loadMs = loadClock.elapsedMs();
  if (settings.volume.load.orientation == sw::volume::Orientation::kHeader &&
      volume.info.rasFromVoxel) {
    const std::string tilt = sw::volume::droppedTiltNote(
        sw::volume::axisOrderFromHeader(*volume.info.rasFromVoxel, settings.volume.spec));
    if (!tilt.empty()) std::fprintf(stderr, "sw-render: note: %s\n", tilt.c_str());
  }

  const Rendered rendered = settings.renderer == sw::tools::Renderer::kShearWarp
                                ? renderShearWarp(settings, volume, tf)
                                : renderRaycast(settings, volume, tf);

  const sw::Stopwatch writeClock;
  sw::writePng(rendered.image, settings.out);
  if (!settings.outFloat.empty()) sw::writePfm(rendered.image, settings.outFloat);
  const double writeMs = writeClock.elapsedMs();

  if (!settings.stats.empty()) {
    const auto& camera = settings.camera;
    nlohmann::json stats = rendered.stats;
    stats["projection"] = sw::projectionName(camera.projection);
    stats["image"] = {{"width", settings.width}, {"height", settings.height}};
    stats["eye"] = {camera.eye.x, camera.eye.y, camera.eye.z};
    stats["volume"] = volumeJson(volume);
    stats["transfer_function"] = tf.text();
    stats["threads"] = settings.render.threads;
    stats["times_ms"] = {{"load", loadMs},
                         {"setup", rendered.setupMs},
                         {"render", rendered.renderMs},
                         {"write", writeMs}};
    const std::string text = stats.dump(2) + "\n";
    sw::writeFileAtomically(
        settings.stats, [&](std::FILE* file) { std::fwrite(text.data(), 1, text.size(), file); });
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto settings = sw::tools::parseRenderArguments(argc, argv);
    if (!settings) return 0;
    return run(*settings);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-render: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sw-render: out of memory (try a smaller volume or --memory-budget)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sw-render: unexpected error: %s\n", e.what());
    return 1;
  }
}
