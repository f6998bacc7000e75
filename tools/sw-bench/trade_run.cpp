// sw-bench trade's measurement loop: see trade_run.h.

#include "sw-bench/trade_run.h"

#include <cstdio>
#include <memory>

#include "compositor/shear_warp_renderer.h"
#include "reference/ray_caster.h"
#include "sw-bench/trade_peers.h"
#include "sw-bench/trade_shear_warp.h"
#include "sw-bench/trade_views.h"
#include "volume/volume_loader.h"

namespace sw::bench {
namespace {

// What every row of one volume shares.
struct VolumeRun {
  const TradeOptions& options;
  const std::string& spec;
  const volume::Volume& volume;
  FrameLoop loop;
  std::vector<TradeRow>& rows;
  std::vector<std::string>& notes;
};

std::vector<Image> referenceFrames(const VolumeRun& run, const TradeView& view) {
  std::vector<Image> frames;
  for (int f = 0; f < run.loop.frames; ++f)
    frames.push_back(reference::rayCast(run.volume, run.options.transferFunction,
                                        view.camera(f, run.loop.stepDeg), run.loop.width,
                                        run.loop.height, {}));
  return frames;
}

TradeError scoreOf(const std::vector<Image>& images, const std::vector<Image>& references) {
  TradeScore score;
  for (size_t f = 0; f < references.size(); ++f) score.add(references[f], images[f]);
  return score.result();
}

void addRow(const VolumeRun& run, const TradeView& view, nlohmann::json knobs, double frameMs,
            const TradeError& error) {
  run.rows.push_back({run.spec, view.name, std::move(knobs), frameMs, error});
  std::fprintf(stderr, "sw-bench trade: %s %s %s %.2f ms\n", run.spec.c_str(), view.name.c_str(),
               run.rows.back().knobs.dump().c_str(), frameMs);
}

void addRow(const VolumeRun& run, const TradeView& view, nlohmann::json knobs,
            const ViewFrames& frames, const std::vector<Image>& references) {
  addRow(run, view, std::move(knobs), frames.frameMs, scoreOf(frames.images, references));
}

// Every setting of the sweep on one view: each drawn and scored, then their timed passes
// interleaved (trade_shear_warp.h).
void measureSweep(const VolumeRun& run, compositor::ShearWarpRenderer& renderer,
                  const TradeView& view, const std::vector<Image>& references) {
  std::vector<std::unique_ptr<ShearWarpSetting>> settings;
  std::vector<TradeError> errors;
  for (const KnobChanges& changes : run.options.sweep) {
    settings.push_back(
        std::make_unique<ShearWarpSetting>(renderer, view, knobsOf(changes), run.loop));
    errors.push_back(scoreOf(settings.back()->draw(), references));
  }
  for (int pass = 0; pass < run.loop.repeats; ++pass)
    for (const auto& setting : settings) setting->timePass();
  for (size_t i = 0; i < settings.size(); ++i)
    addRow(run, view, knobsJson(run.options.sweep[i]), settings[i]->frameMs(), errors[i]);
}

void measureVtkRow(const VolumeRun& run, const TradeView& view,
                   const std::vector<Image>& references) {
  std::string whyNot;
  const std::optional<ViewFrames> frames = measureVtk(
      run.volume, run.options.transferFunction, view, run.loop, run.options.vtkPython, whyNot);
  if (frames)
    addRow(run, view, {{"renderer", "vtk-fixed-point"}, {"sample_distance_voxels", 1}}, *frames,
           references);
  else
    run.notes.push_back("vtk on " + run.spec + " " + view.name + ": " + whyNot);
}

// shear-warp's default beside VolPack's two modes, in parallel projection.
void measureParallelPeers(const VolumeRun& run, compositor::ShearWarpRenderer& renderer) {
  const TradeView view = parallelTradeView();
  const std::vector<Image> references = referenceFrames(run, view);
  addRow(run, view, knobsJson({}), measureShearWarp(renderer, view, knobsOf({}), run.loop),
         references);
  for (const bool grey : {true, false}) {
    std::string whyNot;
    const std::optional<ViewFrames> frames =
        measureVolPack(run.volume, run.options.transferFunction, grey, view, run.loop, whyNot);
    const std::string name = grey ? "volpack-luminance" : "volpack-rgb";
    if (frames)
      addRow(run, view, {{"renderer", name}}, *frames, references);
    else
      run.notes.push_back(name + " on " + run.spec + ": " + whyNot);
  }
}

void measureVolume(const VolumeRun& run) {
  compositor::ShearWarpRenderer renderer(run.volume, run.options.transferFunction);
  for (const TradeView& view : tradeViewsNamed(run.volume, run.options.views)) {
    const std::vector<Image> references = referenceFrames(run, view);
    measureSweep(run, renderer, view, references);
    if (run.options.peers) measureVtkRow(run, view, references);
  }
  if (run.options.peers) measureParallelPeers(run, renderer);
}

}  // namespace

std::vector<TradeRow> runTrade(const TradeOptions& options, std::vector<std::string>& notes) {
  for (const KnobChanges& changes : options.sweep) knobsOf(changes);  // bad knobs fail first
  const FrameLoop loop{options.width,   options.height,  options.frames,
                       options.repeats, options.stepDeg, options.threads};
  std::vector<TradeRow> rows;
  for (const std::string& spec : options.volumes) {
    const volume::Volume volume = volume::loadVolume(spec, {});
    measureVolume({options, spec, volume, loop, rows, notes});
  }
  return rows;
}

}  // namespace sw::bench
