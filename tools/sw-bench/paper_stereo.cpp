// sw-bench paper's "stereo" extra: the synced frame rate of every installation in config/,
// as tools/sw-stereo-bench.sh measures its three, through sw-display (one compositor group
// per pipe started through mpirun, every pipe 512x512, the rotation path, frames synced at
// the swap barrier), with the work saved by culling (pipes whose screen does not see the
// volume are not rendered) and cropping (each pipe's compositors composite only the rows its
// screen shows). The paper has no stereo (its section 5 plans the four-pipe VR renderer);
// the configs with windows get a private Xvfb.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.h"
#include "process/xvfb_server.h"
#include "sw-bench/paper_display_stats.h"
#include "sw-bench/paper_figures.h"
#include "sw-bench/paper_report.h"
#include "sw-bench/paper_tools.h"

namespace sw::bench {
namespace {

constexpr int kStereoFrames = 45;

std::vector<std::string> configFiles() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(sourceDir() + "/config"))
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) fail(sourceDir() + "/config", "no display configurations (*.toml)");
  return files;
}

bool hasWindows(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str().find("[[window]]") != std::string::npos;
}

nlohmann::json stereoRow(const std::string& name, const nlohmann::json& s) {
  const double planRows = s.at("plan_rows").get<double>();
  const double pipeFrames = std::max(1.0, s.at("pipe_frames").get<double>());
  return {{"config", name},
          {"pipes", s.at("per_frame").at(0).at("pipes").size()},
          {"fps", s.at("synced_fps")},
          {"frame_ms", s.at("median_frame_ms")},
          {"composite_ms", slowestPipeMedian(s, "composite_ms")},
          {"round_trip_ms", slowestPipeMedian(s, "round_trip_ms")},
          {"warp_ms", slowestPipeMedian(s, "warp_ms")},
          {"skew_ms", s.at("median_skew_ms")},
          {"culled_percent", 100.0 * s.at("culled_pipe_frames").get<double>() / pipeFrames},
          {"rows_saved_percent",
           planRows > 0 ? 100.0 * (1.0 - s.at("composited_rows").get<double>() / planRows) : 0.0},
          {"stale", s.at("stale_pipe_frames")},
          {"paper", "- (no stereo in the paper)"}};
}

}  // namespace

nlohmann::json stereoFigure(PaperContext& c) {
  nlohmann::json figure = newPaperFigure(
      "stereo", "Stereo frame rate of every installation",
      "Synced frames per second (frames over the run's wall time) of every configuration in "
      "config/, the large engine, every pipe 512x512, one compositor rank per pipe, the "
      "rotation path, the warp sw-display picks (auto); the slowest pipe's median stages; the "
      "pipe-frames culled (screen does not see the volume) and the intermediate rows the "
      "screens' windows saved.");
  figure["columns"] = {paperColumn("config", "config", 0),
                       paperColumn("pipes", "pipes", 0),
                       paperColumn("fps", "synced frames/s", 1),
                       paperColumn("frame_ms", "frame ms", 1),
                       paperColumn("composite_ms", "composite", 1),
                       paperColumn("round_trip_ms", "round trip", 1),
                       paperColumn("warp_ms", "warp", 1),
                       paperColumn("skew_ms", "skew", 1),
                       paperColumn("culled_percent", "culled %", 0),
                       paperColumn("rows_saved_percent", "rows saved %", 0),
                       paperColumn("stale", "stale pipe-frames", 0),
                       paperColumn("paper", "paper", 0)};
  const std::vector<std::string> files = configFiles();
  std::unique_ptr<process::XvfbServer> xvfb;
  for (const std::string& file : files) {
    const std::string name = std::filesystem::path(file).stem().string();
    std::vector<std::string> env;
    try {
      if (hasWindows(file)) {
        if (!xvfb)
          xvfb = std::make_unique<process::XvfbServer>(2560, 1440, c.scratchFile("xvfb.log"), 20.0);
        env.push_back("DISPLAY=" + xvfb->display());
      }
      const ToolResult& run = c.run(
          "stereo-" + name,
          {siblingTool("sw-display"), "--config", file, "--volume", c.largeVolume(), "--launch",
           "local", "--path", "rotation", "--frames", std::to_string(c.frames(kStereoFrames)),
           "--pipe-size", "512x512", "--sync-timeout-ms", "30000"},
          "--stats", env, {0, 3});
      addToolRun(figure, "sw-display " + name, run);
      figure["rows"].push_back(stereoRow(name, run.json));
    } catch (const sw::Error& e) {
      nlohmann::json row = {{"config", name}, {"paper", "- (no stereo in the paper)"}};
      for (const nlohmann::json& column : figure["columns"])
        if (!row.contains(column["key"])) row[column["key"].get<std::string>()] = nullptr;
      figure["rows"].push_back(row);
      figure["notes"].push_back(name + " did not run: " + std::string(e.what()));
      c.keepLogs();
    }
  }
  figure["notes"].push_back(
      "Every pipe's group is its own MPI job; with up to 10 pipes on this machine's " +
      std::to_string(c.cores()) +
      " cores the groups take turns, so the rates are this machine's, not an installation's.");
  return figure;
}

}  // namespace sw::bench
