// sw-render: one image of one volume from one camera, as CONTRACT.md specifies; the command
// every check and comparison calls. Stages are timed separately so that setup (loading,
// classification) never hides inside per-frame numbers.

#include <chrono>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>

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

int run(const sw::tools::RenderSettings& settings) {
  const auto loadStart = Clock::now();
  const sw::volume::TransferFunction tf =
      settings.tfFile.empty() ? sw::volume::TransferFunction::parse(settings.tfSpec)
                              : sw::volume::TransferFunction::fromFile(settings.tfFile);
  const sw::volume::Volume volume = sw::volume::loadVolume(settings.volume, settings.load);
  const double loadMs = millisecondsSince(loadStart);

  const auto renderStart = Clock::now();
  sw::reference::RayCastStats rayStats;
  const sw::Image image = sw::reference::rayCast(volume, tf, settings.camera, settings.width,
                                                 settings.height, settings.rayCast, &rayStats);
  const double renderMs = millisecondsSince(renderStart);

  const auto writeStart = Clock::now();
  sw::writePng(image, settings.out);
  if (!settings.outFloat.empty()) sw::writePfm(image, settings.outFloat);
  const double writeMs = millisecondsSince(writeStart);

  if (!settings.stats.empty()) {
    const auto& camera = settings.camera;
    nlohmann::json stats = {
        {"renderer", "raycast"},
        {"projection", sw::projectionName(camera.projection)},
        {"principal_axis", nullptr},
        {"intermediate_image", nullptr},
        {"image", {{"width", settings.width}, {"height", settings.height}}},
        {"eye", {camera.eye.x, camera.eye.y, camera.eye.z}},
        {"volume", volumeJson(volume)},
        {"transfer_function", tf.text()},
        {"threads", settings.threads},
        {"times_ms", {{"load", loadMs}, {"setup", 0.0}, {"render", renderMs}, {"write", writeMs}}},
        {"samples_composited", rayStats.samples},
        {"rays", rayStats.rays},
        {"rays_terminated_early", rayStats.terminatedEarly},
        {"step",
         {{"mode", settings.rayCast.step == 0.0 ? "auto" : "fixed"},
          {"voxels", settings.rayCast.step},
          {"finest_used_voxels", rayStats.finestStepUsed},
          {"rays_at_min_step", rayStats.raysAtMinStep}}}};
    const std::string text = stats.dump(2) + "\n";
    sw::writeFileAtomically(settings.stats, [&](std::FILE* file) {
      std::fwrite(text.data(), 1, text.size(), file);
    });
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
