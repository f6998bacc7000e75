// What sw-bench paper's experiments share: see paper_figures.h.

#include <algorithm>
#include <thread>

#include "sw-bench/paper_figures.h"
#include "sw-bench/paper_tools.h"

namespace sw::bench {

PaperContext::PaperContext(const PaperSettings& settings, std::string scratch)
    : mSettings(settings),
      mScratch(std::move(scratch)),
      mCores(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))) {}

int PaperContext::frames(int experimentDefault) const {
  return mSettings.frames > 0 ? mSettings.frames : experimentDefault;
}

// The paper's "large" engine (256x256x110, Figs. 6-10) and its "small" one, downsampled by
// two (Fig. 11); synthetic:engine is the phantom of the GE CT engine (src/volume).
std::string PaperContext::largeVolume() const {
  return mSettings.volume.empty() ? "synthetic:engine" : mSettings.volume;
}
std::string PaperContext::smallVolume() const {
  return mSettings.volume.empty() ? "synthetic:engine:128x128x55" : mSettings.volume;
}

const ToolResult& PaperContext::run(const std::string& tag, const std::vector<std::string>& argv,
                                    const std::string& jsonFlag,
                                    const std::vector<std::string>& env,
                                    const std::vector<int>& okStatuses) {
  std::string key = tag + " " + commandText(env) + " " + commandText(argv);
  if (const auto hit = mCache.find(key); hit != mCache.end()) return hit->second;
  const std::string stem = scratchFile(tag + "-" + std::to_string(++mRuns));
  std::vector<std::string> full = argv;
  full.insert(full.end(), {jsonFlag, stem + ".json"});
  std::fprintf(stderr, "sw-bench paper: %s\n", commandText(full).c_str());
  ToolResult result;
  result.wallS = runTool({full, env, stem + ".log", mSettings.timeoutS, okStatuses});
  result.json = readJsonFile(stem + ".json");
  // The command as a user would type it: without the scratch file, with the env.
  result.command = (env.empty() ? "" : commandText(env) + " ") + commandText(argv);
  return mCache.emplace(std::move(key), std::move(result)).first->second;
}

nlohmann::json newPaperFigure(const std::string& id, const std::string& title,
                              const std::string& measures) {
  return {{"figure", id},
          {"title", title},
          {"measures", measures},
          {"columns", nlohmann::json::array()},
          {"rows", nlohmann::json::array()},
          {"notes", nlohmann::json::array()},
          {"commands", nlohmann::json::array()},
          {"wall_s", 0.0},
          {"tools", nlohmann::json::object()}};
}

void addToolRun(nlohmann::json& figure, const std::string& name, const ToolResult& result) {
  figure["commands"].push_back(result.command);
  figure["wall_s"] = figure["wall_s"].get<double>() + result.wallS;
  figure["tools"][name] = result.json;
}

}  // namespace sw::bench
