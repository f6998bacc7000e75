#pragma once
// The experiments of `sw-bench paper` (paper_command.h), one function per figure of Schulze &
// Lang's "The parallelization of the perspective shear-warp volume rendering algorithm"
// (section 4), plus two extras the paper names but does not measure (stereo, pipelining).
// Each runs existing benchmark programs (paper_tools.h) at the paper's setting, as far as this
// machine allows, and returns the figure's JSON (paper_report.h): our rows, with the paper's
// own number beside each row where its text gives one. Throws sw::Error when a tool fails.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sw::bench {

struct PaperSettings {
  std::string outDir;
  int frames = 0;      // 0: each experiment's default; else every experiment's frame count
  std::string volume;  // empty: the paper's engines (large 256x256x110, small 128x128x55)
  std::vector<int> ranks{1, 2, 3, 4};
  std::vector<int> sizes{300, 500, 700, 900};  // Fig. 11's square outputs
  double timeoutS = 900.0;                     // per tool run
};

struct ToolResult {
  nlohmann::json json;
  double wallS = 0.0;
  std::string command;
};

// What the experiments share: the settings, a scratch folder for the tools' files, and tool
// runs already made (Figs. 6-9 and Table 1 share one compositor run).
class PaperContext {
 public:
  PaperContext(const PaperSettings& settings, std::string scratch);

  const PaperSettings& settings() const { return mSettings; }
  int frames(int experimentDefault) const;
  std::string largeVolume() const;
  std::string smallVolume() const;
  int cores() const { return mCores; }
  // Runs argv with `jsonFlag FILE` appended (FILE in the scratch folder) and returns what the
  // tool wrote there; the same tag, argv and env a second time return the first run's
  // result (a tag of its own runs again).
  const ToolResult& run(const std::string& tag, const std::vector<std::string>& argv,
                        const std::string& jsonFlag, const std::vector<std::string>& env = {},
                        const std::vector<int>& okStatuses = {0});
  std::string scratchFile(const std::string& name) const { return mScratch + "/" + name; }
  // A part of a figure that did not run names its tool's log: keep the logs then.
  void keepLogs() { mKeepLogs = true; }
  bool logsKept() const { return mKeepLogs; }

 private:
  const PaperSettings& mSettings;
  std::string mScratch;
  int mCores;
  int mRuns = 0;
  bool mKeepLogs = false;
  std::map<std::string, ToolResult> mCache;
};

// A figure with its heading and nothing measured yet (paper_report.h's fields).
nlohmann::json newPaperFigure(const std::string& id, const std::string& title,
                              const std::string& measures);
// Adds a tool run to the figure: its command, its time, its JSON under tools[name].
void addToolRun(nlohmann::json& figure, const std::string& name, const ToolResult& result);

// The stage breakdown against rank count at the paper's setting, beside one of the paper's
// machines: id "6" SUN Fire, "7" Onyx2, "8" PC cluster.
nlohmann::json stageFigure(PaperContext& context, const std::string& id);
nlohmann::json table1Figure(PaperContext& context);
nlohmann::json balanceFigure(PaperContext& context);     // Fig. 9
nlohmann::json pipeliningFigure(PaperContext& context);  // the paper's section 4.5.2
nlohmann::json codecFigure(PaperContext& context);       // Fig. 10
nlohmann::json outputSizeFigure(PaperContext& context);  // Fig. 11
nlohmann::json stereoFigure(PaperContext& context);      // every config/*.toml

}  // namespace sw::bench
