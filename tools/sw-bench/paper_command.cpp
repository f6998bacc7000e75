// `sw-bench paper`: see paper_command.h.

#include "sw-bench/paper_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "sw-bench/paper_report.h"

namespace sw::bench {
namespace {

// The file stem of a figure's outputs: fig6 .. fig11, table1, stereo, pipelining.
std::string stemOf(const std::string& id) {
  return std::isdigit(static_cast<unsigned char>(id[0])) ? "fig" + id : id;
}

nlohmann::json measure(PaperContext& context, const std::string& id) {
  if (id == "6" || id == "7" || id == "8") return stageFigure(context, id);
  if (id == "table1") return table1Figure(context);
  if (id == "9") return balanceFigure(context);
  if (id == "10") return codecFigure(context);
  if (id == "11") return outputSizeFigure(context);
  if (id == "stereo") return stereoFigure(context);
  if (id == "pipelining") return pipeliningFigure(context);
  fail("--figure", "no figure '" + id + "'");
}

std::vector<std::string> chosenIds(const std::vector<std::string>& asked, bool all) {
  if (all == !asked.empty())
    fail("--figure", "give --figure N (6, 7, 8, table1, 9, 10, 11, stereo, pipelining) or --all");
  if (all) return paperFigureIds();
  std::vector<std::string> ids;
  for (const std::string& id : asked) {
    const std::vector<std::string>& known = paperFigureIds();
    if (std::find(known.begin(), known.end(), id) == known.end())
      fail("--figure", "no figure '" + id +
                           "'; the paper's are 6, 7, 8, table1, 9, 10, 11, and the extras "
                           "stereo and pipelining");
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  }
  return ids;
}

void checkSettings(const PaperSettings& s) {
  if (s.outDir.empty()) fail("--out", "required: the folder for the figures' files");
  if (s.frames < 0 || s.frames > 3600) fail("--frames", "1 to 3600 (0: each figure's default)");
  if (s.ranks.empty()) fail("--ranks", "at least one rank count");
  for (const int r : s.ranks)
    if (r < 1 || r > 64) fail("--ranks", "each rank count 1 to 64, got " + std::to_string(r));
  if (s.sizes.empty()) fail("--sizes", "at least one output size");
  for (const int size : s.sizes)
    if (size < 16 || size > 4096)
      fail("--sizes", "each size 16 to 4096, got " + std::to_string(size));
  if (!(s.timeoutS > 0.0)) fail("--timeout", "a positive number of seconds");
}

void writeIndex(const std::string& path, const std::string& text) {
  sw::writeFileAtomically(path, [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
}

}  // namespace

const std::vector<std::string>& paperFigureIds() {
  static const std::vector<std::string> ids = {"6",  "7",  "8",      "table1",    "9",
                                               "10", "11", "stereo", "pipelining"};
  return ids;
}

void PaperCommand::add(CLI::App& app) {
  mCommand = app.add_subcommand(
      "paper",
      "the paper's experiments (Schulze & Lang, section 4): --figure 6|7|8|table1 (stages and "
      "frame rate against ranks), 9 (total vs mean compositing), 10 (codecs), 11 (frame time "
      "vs output size), stereo, pipelining, or --all; each writes DIR/<figure>.json, .md and "
      ".png (docs/benchmarks.md)");
  mCommand->add_option("--figure", mFigures, "figures to run (comma list or repeated)")
      ->delimiter(',');
  mCommand->add_flag("--all", mAll, "every figure, in the paper's order, then the extras");
  mCommand->add_option("--out", mSettings.outDir,
                       "folder for the figures' files (made if missing)");
  mCommand->add_option("--frames", mSettings.frames,
                       "frames of every experiment (default: each figure's own, 20-45)");
  mCommand->add_option("--volume", mSettings.volume,
                       "replace the paper's engines (default synthetic:engine, and its 128x128x55 "
                       "downsampling for Fig. 11)");
  mCommand->add_option("--ranks", mSettings.ranks, "rank counts of Figs. 6-9 (default 1,2,3,4)")
      ->delimiter(',');
  mCommand
      ->add_option("--sizes", mSettings.sizes,
                   "Fig. 11's square output sizes (default 300,500,700,900)")
      ->delimiter(',');
  mCommand->add_option("--python", mPython,
                       "python with matplotlib for the PNGs (default /usr/bin/python3)");
  mCommand->add_option("--timeout", mSettings.timeoutS,
                       "seconds any one tool run may take (default 900)");
}

int PaperCommand::run() const {
  std::vector<std::string> ids;
  try {
    ids = chosenIds(mFigures, mAll);
    checkSettings(mSettings);
    std::filesystem::create_directories(mSettings.outDir);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-bench paper: %s\n", e.what());
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "sw-bench paper: --out: %s\n", e.what());
    return 1;
  }
  const Stopwatch wall;
  const std::string scratch = mSettings.outDir + "/paper-tools";
  std::error_code madeScratch;
  std::filesystem::create_directories(scratch, madeScratch);
  if (madeScratch) {
    std::fprintf(stderr, "sw-bench paper: %s: %s\n", scratch.c_str(),
                 madeScratch.message().c_str());
    return 1;
  }
  PaperContext context(mSettings, scratch);
  std::string index = "# The paper's experiments\n\n";
  int failed = 0;
  for (const std::string& id : ids) {
    const Stopwatch clock;
    try {
      nlohmann::json figure = measure(context, id);
      figure["date_utc"] = utcNowText();
      figure["cores"] = context.cores();
      const bool png = writePaperFigure(mSettings.outDir, stemOf(id), figure, mPython);
      index += paperMarkdown(figure) + "\n";
      std::printf("sw-bench paper: %s/%s.json, .md%s (%.0f s)\n", mSettings.outDir.c_str(),
                  stemOf(id).c_str(), png ? ", .png" : "", clock.elapsedMs() / 1e3);
    } catch (const sw::Error& e) {
      std::fprintf(stderr, "sw-bench paper: figure %s: %s\n", id.c_str(), e.what());
      ++failed;
    }
    std::fflush(stdout);
  }
  writeIndex(mSettings.outDir + "/paper.md", index);
  // The tools' logs stay only when something failed (the error lines name them).
  if (failed == 0 && !context.logsKept()) {
    std::error_code ignored;
    std::filesystem::remove_all(scratch, ignored);
  }
  std::printf("sw-bench paper: %zu figure(s) in %.0f s%s; all tables in %s/paper.md\n",
              ids.size() - failed, wall.elapsedMs() / 1e3,
              failed ? (", " + std::to_string(failed) + " failed").c_str() : "",
              mSettings.outDir.c_str());
  return failed == 0 ? 0 : 1;
}

}  // namespace sw::bench
