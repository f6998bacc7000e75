// sw-render: one image of one volume from one camera, as CONTRACT.md specifies; the command
// every check and comparison calls. Stages are timed separately so that setup (loading,
// classification) never hides inside per-frame numbers.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "compositor/camera_matrices.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_factorization.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "reference/ray_caster.h"
#include "sw-render/render_options.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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
  const auto start = Clock::now();
  sw::reference::RayCastStats rayStats;
  result.image = sw::reference::rayCast(volume, tf, settings.camera, settings.width,
                                        settings.height, settings.rayCast, &rayStats);
  result.renderMs = millisecondsSince(start);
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
  const auto setupStart = Clock::now();
  const swc::CameraMatrices matrices =
      swc::cameraMatrices(settings.camera, settings.width, settings.height);
  const glm::dmat4 relativeFromIndex =
      swc::relativeFromIndex(volume.dims(), volume.spacing(), glm::dvec3(0.0), matrices.eyeWorld);
  const swc::ViewInput view{matrices.clipFromRelative * relativeFromIndex, settings.width,
                            settings.height, settings.quality};
  const swc::ViewPlan plan = swc::planView(view, volume.dims(), volume.spacing());
  swc::ShearWarpRenderer renderer(volume, tf);
  for (const swc::Factorization& f : plan.parts) renderer.prepare(f);
  result.setupMs = millisecondsSince(setupStart);

  swc::CompositeOptions options;
  options.interpolation =
      settings.interp == "nearest" ? swc::Interpolation::kNearest : swc::Interpolation::kBilinear;
  options.earlyTermination = static_cast<float>(settings.earlyTermination);
  options.opacityCorrection = settings.opacityCorrection;
  options.halfSpace = swc::compositeHalfSpace(settings.camera, relativeFromIndex);

  const auto compositeStart = Clock::now();
  std::vector<swc::IntermediateImage> images;
  for (const swc::Factorization& f : plan.parts) images.emplace_back(f.imageWidth, f.imageHeight);
  // Tasks are blocks of rows of any part, about four per thread and part so the slices
  // stream through memory once per block; each worker keeps its own statistics.
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, settings.threads > 0 ? settings.threads : hardware);
  struct Task {
    size_t part;
    int first, last;
  };
  std::vector<Task> tasks;
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    const int height = plan.parts[p].imageHeight;
    const int rowsPerTask = std::max(8, height / (4 * threads));
    for (int first = 0; first < height; first += rowsPerTask)
      tasks.push_back({p, first, std::min(first + rowsPerTask, height)});
  }
  std::atomic<size_t> nextTask{0};
  std::vector<swc::CompositeStats> perThread(static_cast<size_t>(threads));
  const auto worker = [&](size_t id) {
    for (size_t t = nextTask++; t < tasks.size(); t = nextTask++)
      renderer.compositeRows(plan.parts[tasks[t].part], options, images[tasks[t].part],
                             tasks[t].first, tasks[t].last, &perThread[id]);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, static_cast<size_t>(t));
  worker(0);
  for (std::thread& t : pool) t.join();
  const double compositeMs = millisecondsSince(compositeStart);
  swc::CompositeStats total;
  for (const auto& s : perThread) total.add(s);

  const auto warpStart = Clock::now();
  result.image = swc::warpPlanToScreen(plan, images, settings.width, settings.height,
                                       settings.rayCast.background);
  const double warpMs = millisecondsSince(warpStart);
  result.renderMs = compositeMs + warpMs;

  const char* axisNames[] = {"x", "y", "z"};
  nlohmann::json parts = nlohmann::json::array();
  nlohmann::json axes = nlohmann::json::array();
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    const swc::Factorization& f = plan.parts[p];
    const swc::PixelWindow window = images[p].touchedWindow();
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
                     {"front_pixels_per_voxel", f.frontMagnification}});
  }
  result.stats = {
      {"renderer", "shearwarp"},
      {"principal_axis",
       plan.single ? nlohmann::json(axisNames[plan.parts[0].principalAxis]) : nlohmann::json(axes)},
      {"pyramid_split", !plan.single && plan.parts.size() > 0 && plan.parts[0].pyramid},
      {"intermediate_image", plan.parts.size() == 1 ? parts[0] : parts},
      {"quality", settings.quality},
      {"interpolation", settings.interp},
      {"early_termination", settings.earlyTermination},
      {"opacity_correction", settings.opacityCorrection},
      {"samples_composited", total.samples},
      {"samples_skipped_rle", total.skippedByRle},
      {"samples_skipped_opaque", total.skippedOpaque},
      {"classified_axes", renderer.builtAxes()},
      {"classified_memory_bytes", renderer.classifiedMemoryBytes()},
      {"composite_ms", compositeMs},
      {"warp_ms", warpMs}};
  return result;
}

int run(const sw::tools::RenderSettings& settings) {
  const auto loadStart = Clock::now();
  const sw::volume::TransferFunction tf =
      settings.tfFile.empty() ? sw::volume::TransferFunction::parse(settings.tfSpec)
                              : sw::volume::TransferFunction::fromFile(settings.tfFile);
  const sw::volume::Volume volume = sw::volume::loadVolume(settings.volume, settings.load);
  const double loadMs = millisecondsSince(loadStart);

  const Rendered rendered = settings.renderer == sw::tools::Renderer::kShearWarp
                                ? renderShearWarp(settings, volume, tf)
                                : renderRaycast(settings, volume, tf);

  const auto writeStart = Clock::now();
  sw::writePng(rendered.image, settings.out);
  if (!settings.outFloat.empty()) sw::writePfm(rendered.image, settings.outFloat);
  const double writeMs = millisecondsSince(writeStart);

  if (!settings.stats.empty()) {
    const auto& camera = settings.camera;
    nlohmann::json stats = rendered.stats;
    stats["projection"] = sw::projectionName(camera.projection);
    stats["image"] = {{"width", settings.width}, {"height", settings.height}};
    stats["eye"] = {camera.eye.x, camera.eye.y, camera.eye.z};
    stats["volume"] = volumeJson(volume);
    stats["transfer_function"] = tf.text();
    stats["threads"] = settings.threads;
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
