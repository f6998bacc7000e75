// sw-bench trade's measurement loop: see trade_run.h.

#include "sw-bench/trade_run.h"

#include <cstdio>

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

void addRow(const VolumeRun& run, const TradeView& view, nlohmann::json knobs,
            const ViewFrames& frames, const std::vector<Image>& references) {
  TradeScore score;
  for (size_t f = 0; f < references.size(); ++f) score.add(references[f], frames.images[f]);
  run.rows.push_back({run.spec, view.name, std::move(knobs), frames.frameMs, score.result()});
  std::fprintf(stderr, "sw-bench trade: %s %s %s %.2f ms\n", run.spec.c_str(), view.name.c_str(),
               run.rows.back().knobs.dump().c_str(), frames.frameMs);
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
    for (const KnobChanges& changes : run.options.sweep)
      addRow(run, view, knobsJson(changes),
             measureShearWarp(renderer, view, knobsOf(changes), run.loop), references);
    if (run.options.peers) measureVtkRow(run, view, references);
  }
  if (run.options.peers) measureParallelPeers(run, renderer);
}

}  // namespace

std::vector<TradeRow> runTrade(const TradeOptions& options, std::vector<std::string>& notes) {
  for (const KnobChanges& changes : options.sweep) knobsOf(changes);  // bad knobs fail first
  const FrameLoop loop{options.width, options.height, options.frames, options.repeats,
                       options.stepDeg, options.threads};
  std::vector<TradeRow> rows;
  for (const std::string& spec : options.volumes) {
    const volume::Volume volume = volume::loadVolume(spec, {});
    measureVolume({options, spec, volume, loop, rows, notes});
  }
  return rows;
}

}  // namespace sw::bench
