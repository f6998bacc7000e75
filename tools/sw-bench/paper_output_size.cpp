// sw-bench paper's Fig. 11: frame time against output size, 300^2 to 900^2, on the small
// engine with a 512^2 intermediate image (q = 4). The paper composited on four SUN
// processors and warped on the Onyx2's texture hardware, against 3D texturing, whose fill
// rate makes it grow with the output. Here: sw-display (the display side, desktop-mono's one
// pipe, compositors started through mpirun, one per core) with the CPU warp and with the GL
// warp through headless EGL (on this machine Mesa's llvmpipe: a software rasteriser on the
// same cores), and the reference ray caster (src/reference) as the image-order method whose
// cost grows with the pixels, run by sw-bench itself (its --reference-every frames), beside
// shear-warp in one process.

#include <algorithm>
#include <string>

#include "core/error.h"
#include "sw-bench/paper_display_stats.h"
#include "sw-bench/paper_figures.h"
#include "sw-bench/paper_report.h"
#include "sw-bench/paper_tools.h"

namespace sw::bench {
namespace {

constexpr int kShearWarpFrames = 20;
constexpr int kReferenceFrames = 2;  // the ray caster takes seconds a frame at 900^2

std::string sizeText(int size) { return std::to_string(size) + "x" + std::to_string(size); }

std::string stepText(int frames) {
  char step[32];
  std::snprintf(step, sizeof step, "%.3f", 180.0 / frames);
  return step;
}

// One sw-display run of desktop-mono at this size with this warp; false (and a note) when it
// could not run, e.g. no EGL for the GL warp.
bool displayRow(PaperContext& c, int size, const std::string& warp, nlohmann::json& figure,
                nlohmann::json& row) {
  const int ranks = std::min(4, c.cores());
  try {
    const ToolResult& run = c.run("fig11-" + warp,
                                  {siblingTool("sw-display"),
                                   "--config",
                                   sourceDir() + "/config/desktop-mono.toml",
                                   "--volume",
                                   c.smallVolume(),
                                   "--launch",
                                   "local",
                                   "--path",
                                   "rotation",
                                   "--frames",
                                   std::to_string(c.frames(kShearWarpFrames)),
                                   "--pipe-size",
                                   sizeText(size),
                                   "--quality",
                                   "4",
                                   "--ranks-per-pipe",
                                   std::to_string(ranks),
                                   "--warp",
                                   warp,
                                   "--sync-timeout-ms",
                                   "30000"},
                                  "--stats", {}, {0, 3});
    addToolRun(figure, "sw-display " + warp + " " + sizeText(size), run);
    row["sw_" + warp + "_frame_ms"] = run.json.at("median_frame_ms");
    row["sw_" + warp + "_warp_ms"] = slowestPipeMedian(run.json, "warp_ms");
    row["ranks"] = ranks;
    return true;
  } catch (const sw::Error& e) {
    figure["notes"].push_back("shear-warp with the " + warp + " warp at " + sizeText(size) +
                              " did not run: " + e.what());
    c.keepLogs();
    row["sw_" + warp + "_frame_ms"] = nullptr;
    row["sw_" + warp + "_warp_ms"] = nullptr;
    return false;
  }
}

void referenceRow(PaperContext& c, int size, nlohmann::json& figure, nlohmann::json& row) {
  const int frames = std::min(c.frames(kReferenceFrames), kReferenceFrames);
  const ToolResult& run =
      c.run("fig11-reference",
            {selfProgram(), "--volume", c.smallVolume(), "--size", sizeText(size), "--frames",
             std::to_string(frames), "--step-deg", stepText(frames), "--reference-every", "1",
             "--no-volpack", "--threads", "0"},
            "--json");
  addToolRun(figure, "sw-bench reference " + sizeText(size), run);
  row["reference_ms"] = run.json.at("reference_median_ms");
  row["single_process_ms"] = run.json.at("perspective_median_ms").at("frame");
}

}  // namespace

nlohmann::json outputSizeFigure(PaperContext& c) {
  nlohmann::json figure = newPaperFigure(
      "11", "Frame time against output size",
      "Median ms per frame at square outputs from 300^2 to 900^2, small engine (128x128x55), "
      "q = 4 (a 512^2 intermediate image, the paper's): shear-warp through the display side "
      "(sw-display, desktop-mono, compositors on every core, the paper's remote setting) with "
      "the CPU warp and with the GL warp (headless EGL), its warp alone, shear-warp in one "
      "process on every core, and the reference ray caster on every core (the image-order "
      "method, standing in for the paper's 3D texturing).");
  figure["columns"] = {paperColumn("size", "output", 0),
                       paperColumn("sw_cpu_frame_ms", "shear-warp, CPU warp", 1),
                       paperColumn("sw_cpu_warp_ms", "its warp", 1),
                       paperColumn("sw_gl_frame_ms", "shear-warp, GL warp", 1),
                       paperColumn("sw_gl_warp_ms", "its warp", 1),
                       paperColumn("single_process_ms", "shear-warp, one process", 1),
                       paperColumn("reference_ms", "reference ray caster", 0),
                       paperColumn("paper", "paper", 0)};
  for (const int size : c.settings().sizes) {
    nlohmann::json row = {{"size", sizeText(size)}};
    displayRow(c, size, "cpu", figure, row);
    displayRow(c, size, "gl", figure, row);
    referenceRow(c, size, figure, row);
    row["paper"] =
        size == 900 ? "texture hardware and shear-warp \"about equally fast\"" : "chart only";
    figure["rows"].push_back(row);
  }
  figure["notes"].push_back(
      "desktop-mono's screen is 16:9; its pipe is forced square here, so its pixels are not "
      "square (the timing is what matters). The GL warp runs on Mesa's llvmpipe where there is "
      "no GPU: a software rasteriser sharing the cores with the compositors, so it measures "
      "the path, not a GPU's speed. The paper's shear-warp time hardly grew with the output "
      "(its warp ran in texture hardware) while 3D texturing grew with the pixels; the two "
      "met at 900^2.");
  return figure;
}

}  // namespace sw::bench
