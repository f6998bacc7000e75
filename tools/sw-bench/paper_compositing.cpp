// sw-bench paper's MPI experiments: Figs. 6-8 and Table 1 (the stage breakdown and the frame
// rate against the rank count), Fig. 9 (the slowest rank's compositing against the mean, for
// the paper's equal sections and our cost-balanced ones) and pipelining (section 4.5.2), all
// measured by sw-compositor-bench: it is the display side, starts `mpirun sw-compositor`
// groups on this machine and times every stage of every frame (its file comment).
//
// The paper's setting (section 4): the large engine, ramp TF, a 1024^2 intermediate image
// (q = 4 here), RLE of the touched window, the 180-degree rotation about the vertical axis
// (90 steps of 2 degrees there; `frames` steps of 180/frames degrees here, so that a shorter
// run still covers the whole path).

#include <algorithm>
#include <cstdio>
#include <string>

#include "core/error.h"
#include "sw-bench/paper_figures.h"
#include "sw-bench/paper_report.h"
#include "sw-bench/paper_tools.h"

namespace sw::bench {
namespace {

constexpr int kCompositorFrames = 45;
constexpr int kPipeliningFrames = 45;

// What the paper's text says of each machine (section 4.1 and Table 1). Decoding (about
// 29 ms) and drawing (16 ms) were the display machine's, the same in all three tests.
struct PaperMachine {
  const char* figure;
  const char* name;
  int bestProcesses;
  double bestFps;
  double encodeMs, transferMs;
};
constexpr PaperMachine kMachines[] = {{"6", "SUN Fire 6800", 6, 3.5, 9.9, 11.1},
                                      {"7", "SGI Onyx2", 14, 2.7, 29.2, 1.7},
                                      {"8", "PC cluster", 16, 8.4, 3.0, 31.4}};
constexpr double kPaperDecodeMs = 29.0, kPaperDrawMs = 16.0, kPaperClusterMinFrameMs = 132.0;

std::string numberText(double value, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string ranksText(const std::vector<int>& ranks) {
  std::string text;
  for (const int r : ranks) text += (text.empty() ? "" : ",") + std::to_string(r);
  return text;
}

const ToolResult& compositorRun(PaperContext& c) {
  const int frames = c.frames(kCompositorFrames);
  return c.run("compositor",
               {siblingTool("sw-compositor-bench"), "--volume", c.largeVolume(), "--ranks",
                ranksText(c.settings().ranks), "--partition", "equal,cost", "--frames",
                std::to_string(frames), "--step", numberText(180.0 / frames, 3)},
               "--json");
}

std::string oversubscribedNote(const PaperContext& c) {
  return "Rank counts above this machine's " + std::to_string(c.cores()) +
         " cores are oversubscribed (mpirun --oversubscribe): their ranks take turns on the "
         "cores, so those rows measure the protocol and the partition's bookkeeping, not "
         "speed-up. The paper ran every process on a CPU of its own.";
}

nlohmann::json resultsOf(const ToolResult& run, const std::string& partition) {
  nlohmann::json rows = nlohmann::json::array();
  for (const nlohmann::json& r : run.json.at("results"))
    if (r.at("partition") == partition) rows.push_back(r);
  return rows;
}

const PaperMachine& machineOf(const std::string& id) {
  for (const PaperMachine& m : kMachines)
    if (id == m.figure) return m;
  fail("--figure", "no machine for figure " + id);
}

}  // namespace

nlohmann::json stageFigure(PaperContext& c, const std::string& id) {
  const PaperMachine& m = machineOf(id);
  nlohmann::json figure = newPaperFigure(
      id, std::string(m.name) + " rendering performance: stages against the number of processes",
      "Median milliseconds per frame of each stage of the remote renderer, against the number of "
      "compositing ranks, at the paper's setting (large engine, ramp, 1024^2 intermediate "
      "image, RLE of the touched window, the 180-degree rotation, the paper's equal sections). "
      "Composite is the slowest rank's (idle waits inside compositing included, as in the "
      "paper); transfer is the round trip beyond the group's own time; decode and warp are the "
      "display side's (the paper's idle time, mostly its decoding and drawing). Beside them, "
      "what the paper's text gives for the " +
          std::string(m.name) + " (Fig. " + id + "; its bars carry no numbers).");
  figure["columns"] = {paperColumn("ranks", "ranks", 0),
                       paperColumn("oversubscribed", "oversubscribed", 0),
                       paperColumn("composite_ms", "composite", 1),
                       paperColumn("gather_ms", "gather", 1),
                       paperColumn("encode_ms", "encode", 1),
                       paperColumn("transfer_ms", "transfer", 1),
                       paperColumn("decode_ms", "decode", 1),
                       paperColumn("warp_ms", "warp", 1),
                       paperColumn("frame_ms", "frame ms", 1),
                       paperColumn("fps", "frames/s", 1),
                       paperColumn("paper", "paper (" + std::string(m.name) + ")", 0)};
  const ToolResult& run = compositorRun(c);
  addToolRun(figure, "sw-compositor-bench", run);
  const std::string paperStages = "encode " + numberText(m.encodeMs, 1) + ", transfer " +
                                  numberText(m.transferMs, 1) + ", decode ~" +
                                  numberText(kPaperDecodeMs, 0) + ", draw " +
                                  numberText(kPaperDrawMs, 0) + " ms at every process count";
  for (const nlohmann::json& r : resultsOf(run, "equal")) {
    const int ranks = r.at("ranks").get<int>();
    const double frameMs = r.at("frame_ms").get<double>();
    figure["rows"].push_back({{"ranks", ranks},
                              {"oversubscribed", ranks > c.cores()},
                              {"composite_ms", r.at("composite_max_ms")},
                              {"gather_ms", r.at("gather_ms")},
                              {"encode_ms", r.at("encode_ms")},
                              {"transfer_ms", r.at("transfer_ms")},
                              {"decode_ms", r.at("decode_ms")},
                              {"warp_ms", r.at("warp_ms")},
                              {"frame_ms", frameMs},
                              {"fps", frameMs > 0.0 ? 1000.0 / frameMs : 0.0},
                              {"paper", paperStages}});
  }
  std::string best = "best: " + std::to_string(m.bestProcesses) + " processes, " +
                     numberText(m.bestFps, 1) + " frames/s (Table 1)";
  if (id == "8") best += "; minimum " + numberText(kPaperClusterMinFrameMs, 0) + " ms per frame";
  figure["rows"].push_back({{"ranks", m.bestProcesses},
                            {"oversubscribed", "paper"},
                            {"composite_ms", nullptr},  // the paper's bars only
                            {"gather_ms", nullptr},
                            {"encode_ms", m.encodeMs},
                            {"transfer_ms", m.transferMs},
                            {"decode_ms", kPaperDecodeMs},
                            {"warp_ms", kPaperDrawMs},
                            {"frame_ms", 1000.0 / m.bestFps},
                            {"fps", m.bestFps},
                            {"paper", best}});
  figure["notes"].push_back(oversubscribedNote(c));
  figure["notes"].push_back(
      "The last row is the paper's (its warp column is the display's drawing, its frame "
      "1000 / Table 1's rate). Figs. 6, 7 and 8 are one experiment here: this machine is "
      "neither of the paper's; each figure puts our rows beside its own machine's numbers.");
  return figure;
}

nlohmann::json table1Figure(PaperContext& c) {
  nlohmann::json figure = newPaperFigure(
      "table1", "Maximum rendering speed",
      "The most frames per second over the rank counts run, for each partition, beside the "
      "paper's Table 1 (its best process count on each machine).");
  figure["columns"] = {paperColumn("machine", "paper's machine", 0),
                       paperColumn("paper_processes", "its processes", 0),
                       paperColumn("paper", "paper frames/s", 1),
                       paperColumn("equal_ranks", "ours, equal: ranks", 0),
                       paperColumn("equal_fps", "frames/s", 1),
                       paperColumn("cost_ranks", "ours, cost: ranks", 0),
                       paperColumn("cost_fps", "frames/s", 1),
                       paperColumn("ratio", "ours (best) / paper", 1)};
  const ToolResult& run = compositorRun(c);
  addToolRun(figure, "sw-compositor-bench", run);
  nlohmann::json best;
  double bestFps = 0.0;
  for (const char* partition : {"equal", "cost"}) {
    double fps = 0.0;
    int ranks = 0;
    for (const nlohmann::json& r : resultsOf(run, partition)) {
      const double f =
          r.at("frame_ms").get<double>() > 0 ? 1000.0 / r.at("frame_ms").get<double>() : 0.0;
      if (f > fps) fps = f, ranks = r.at("ranks").get<int>();
    }
    best[std::string(partition) + "_ranks"] = ranks;
    best[std::string(partition) + "_fps"] = fps;
    bestFps = std::max(bestFps, fps);
  }
  for (const PaperMachine& m : kMachines) {
    nlohmann::json row = best;
    row["machine"] = m.name;
    row["paper_processes"] = m.bestProcesses;
    row["paper"] = m.bestFps;
    row["ratio"] = bestFps / m.bestFps;
    figure["rows"].push_back(row);
  }
  figure["notes"].push_back(oversubscribedNote(c));
  figure["notes"].push_back(
      "Ours is one 2-core machine of 2026 against 2003's parallel machines and a 100 Mbit/s or "
      "1 Gbit/s link to the display; here the display is the same machine (loopback).");
  return figure;
}

nlohmann::json balanceFigure(PaperContext& c) {
  nlohmann::json figure = newPaperFigure(
      "9", "Total compositing against average section compositing",
      "Per frame, the slowest rank's compositing time (the total: when every rank is done) and "
      "the mean over the ranks (what perfect balance would give), medians over the rotation, "
      "for the paper's equal sections and for the cost-balanced partition (each rank's rows "
      "sized by the last frame's per-row cost). Imbalance is their ratio (1 is perfect).");
  figure["columns"] = {paperColumn("ranks", "ranks", 0),
                       paperColumn("partition", "partition", 0),
                       paperColumn("oversubscribed", "oversubscribed", 0),
                       paperColumn("total_ms", "total (slowest rank) ms", 1),
                       paperColumn("mean_ms", "mean rank ms", 1),
                       paperColumn("imbalance", "imbalance (median)", 3),
                       paperColumn("imbalance_run", "imbalance (run)", 3),
                       paperColumn("speedup", "speed-up over 1 rank", 2),
                       paperColumn("paper", "paper (Onyx2)", 0)};
  const ToolResult& run = compositorRun(c);
  addToolRun(figure, "sw-compositor-bench", run);
  for (const char* partition : {"equal", "cost"}) {
    for (const nlohmann::json& r : resultsOf(run, partition)) {
      const int ranks = r.at("ranks").get<int>();
      figure["rows"].push_back(
          {{"ranks", ranks},
           {"partition", partition},
           {"oversubscribed", ranks > c.cores()},
           {"total_ms", r.at("composite_max_ms")},
           {"mean_ms", r.at("composite_mean_ms")},
           {"imbalance", r.at("imbalance_median")},
           {"imbalance_run", r.at("imbalance_run")},
           {"speedup", r.value("composite_speedup", nlohmann::json())},
           {"paper", std::string(partition) == "equal"
                         ? "total above the mean (chart only)"
                         : "- (the paper had equal sections; balancing was future work)"}});
    }
  }
  figure["notes"].push_back(oversubscribedNote(c));
  figure["notes"].push_back(
      "The paper gives Fig. 9 as a chart without numbers: the total lies above the mean, and "
      "\"the space between the lines reflects the improvement that would be possible by "
      "optimum load balancing\".");
  return figure;
}

nlohmann::json pipeliningFigure(PaperContext& c) {
  nlohmann::json figure = newPaperFigure(
      "pipelining", "Pipelining on and off",
      "Frames per second over the whole rotation (wall time of the frame loop) with one frame "
      "request in flight (off: the paper's tests) and two (on: the display sends the next view "
      "as soon as an image arrives, so compositing overlaps decoding and the warp), the "
      "cost-balanced partition, the paper's setting otherwise; the runs alternate twice.");
  figure["columns"] = {paperColumn("pipeline", "requests in flight", 0),
                       paperColumn("run", "run", 0),
                       paperColumn("ranks", "ranks", 0),
                       paperColumn("fps", "frames/s", 1),
                       paperColumn("wall_frame_ms", "wall ms per frame", 1),
                       paperColumn("latency_ms", "request to warped image ms", 1),
                       paperColumn("paper", "paper", 0)};
  int ranks = 1;
  for (const int r : c.settings().ranks)
    if (r <= c.cores()) ranks = std::max(ranks, r);
  const int frames = c.frames(kPipeliningFrames);
  for (int runIndex = 1; runIndex <= 2; ++runIndex) {
    for (const int depth : {1, 2}) {
      const ToolResult& run =
          c.run("pipeline" + std::to_string(depth) + "-run" + std::to_string(runIndex),
                {siblingTool("sw-compositor-bench"), "--volume", c.largeVolume(), "--ranks",
                 std::to_string(ranks), "--partition", "cost", "--frames", std::to_string(frames),
                 "--step", numberText(180.0 / frames, 3), "--pipeline", std::to_string(depth)},
                "--json");
      addToolRun(figure,
                 "sw-compositor-bench pipeline " + std::to_string(depth) + " run " +
                     std::to_string(runIndex),
                 run);
      const nlohmann::json& r = run.json.at("results").at(0);
      const double wallMs = r.at("rotation_wall_ms").get<double>() / (frames + 1);
      figure["rows"].push_back(
          {{"pipeline", depth},
           {"run", runIndex},
           {"ranks", ranks},
           {"fps", wallMs > 0.0 ? 1000.0 / wallMs : 0.0},
           {"wall_frame_ms", wallMs},
           {"latency_ms", r.at("frame_ms")},
           {"paper", depth == 1 ? "off in all the paper's measurements"
                                : "implemented, not measured (\"effective latency hiding\")"}});
    }
  }
  figure["notes"].push_back(
      "Wall ms per frame is the frame loop's time over its frames (the first, a warm-up, "
      "included), so it counts overlap; the latency column is a frame's request to its warped "
      "image, which pipelining lengthens by the wait behind the frame before it.");
  return figure;
}

}  // namespace sw::bench
