// `sw-bench trade`: see trade_command.h.

#include "sw-bench/trade_command.h"

#include <cstdint>
#include <cstdio>
#include <glm/vec4.hpp>
#include <string_view>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/parse.h"
#include "core/stopwatch.h"
#include "sw-bench/trade_report.h"
#include "sw-bench/trade_run.h"
#include "volume/memory_budget.h"

namespace sw::bench {
namespace {

// The volumes of issue 11: both synthetic benchmarks and the two real scans Debian ships
// (tools/install-deps.sh --tests installs them).
const std::vector<std::string> kVolumes = {"synthetic:engine", "synthetic:marschner-lobb",
                                           "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den",
                                           "/usr/share/mricron/templates/ch2.nii.gz"};
// --quick: a tiny engine, one view, two settings, a few seconds (the CLI test's run).
const std::vector<std::string> kQuickVolumes = {"synthetic:engine:32x32x14"};

void writeText(const std::string& path, const std::string& text) {
  sw::writeFileAtomically(path, [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
}

// One view holds its reference frames, every setting's screen (the settings' timed passes are
// interleaved, trade_shear_warp.h) and one setting's drawn frames at a time: RGBA float
// images, checked against the memory budget before any is made.
void checkImageMemory(const TradeOptions& o) {
  const uint64_t images = 2 * static_cast<uint64_t>(o.frames) + o.sweep.size() + 1;
  const uint64_t bytes =
      images * static_cast<uint64_t>(o.width) * static_cast<uint64_t>(o.height) * sizeof(glm::vec4);
  if (bytes > sw::volume::defaultMemoryBudget() / 2)
    sw::fail("--size", "the images of one view would need " + sw::volume::bytesText(bytes) + " (" +
                           std::to_string(images) +
                           " images), more than half the memory "
                           "budget; use a smaller --size or fewer --frames");
}

}  // namespace

void TradeCommand::add(CLI::App& app) {
  mCommand = app.add_subcommand(
      "trade",
      "speed against accuracy: every knob one at a time from the default (and a few "
      "combinations) on several volumes and views; time, PSNR, SSIM and popping against the "
      "reference ray caster (docs/speed-vs-accuracy.md)");
  mCommand->add_option("--volume", mVolumes,
                       "volumes (repeatable; default the engine, Marschner-Lobb, brainsmall.den, "
                       "ch2.nii.gz)");
  mCommand->add_option("--views", mViews, "comma list of far, near, inside, wide")
      ->capture_default_str();
  mCommand->add_option("--size", mSize, "output WxH")->capture_default_str();
  mCommand->add_option("--frames", mFrames, "rotation frames per view, at least 2")
      ->capture_default_str();
  mCommand->add_option("--repeats", mRepeats, "timed passes over the frames, at least 1")
      ->capture_default_str();
  mCommand->add_option("--step-deg", mStepDeg, "degrees between rotation frames")
      ->capture_default_str();
  mCommand->add_flag("--peers", mPeers,
                     "also VolPack (parallel view) and VTK's fixed-point ray caster (every "
                     "view; python3-vtk9 and Xvfb)");
  mCommand->add_option("--vtk-python", mVtkPython, "python with VTK (default /usr/bin/python3)");
  mCommand->add_flag("--quick", mQuick,
                     "a tiny engine, the far view, the default and luminance off, 48x48, two "
                     "frames (seconds)");
  mCommand->add_option("--json", mJson, "write the settings and the Pareto front here");
  mCommand->add_option("--markdown", mMarkdown, "write the table here");
  mRender.addTransferFunction(*mCommand);
  mRender.addThreads(*mCommand);
}

int TradeCommand::run() const {
  try {
    const sw::Stopwatch wall;
    const sw::tools::RenderChoices render = mRender.resolve();
    TradeOptions o;
    o.transferFunction = render.transferFunction;
    o.threads = render.threads;
    o.volumes = mVolumes.empty() ? (mQuick ? kQuickVolumes : kVolumes) : mVolumes;
    o.views = {"far"};
    if (!mQuick) {
      o.views.clear();
      for (const std::string_view view : sw::split(mViews, ',')) o.views.emplace_back(view);
    }
    o.sweep = mQuick ? quickSweep() : tradeSweep();
    int64_t w = 0, h = 0;
    sw::parseSize2(mQuick ? "48x48" : mSize, "--size", 4096, w, h);
    o.width = static_cast<int>(w);
    o.height = static_cast<int>(h);
    o.frames = mQuick ? 2 : mFrames;
    o.repeats = mQuick ? 1 : mRepeats;
    o.stepDeg = mStepDeg;
    o.peers = mPeers;
    o.vtkPython = mVtkPython;
    if (o.frames < 2 || o.frames > 360) sw::fail("--frames", "2 to 360 (popping needs two)");
    if (o.repeats < 1 || o.repeats > 100) sw::fail("--repeats", "1 to 100");
    if (!(o.stepDeg > 0.0 && o.stepDeg <= 90.0)) sw::fail("--step-deg", "in (0, 90] degrees");
    checkImageMemory(o);
    std::vector<std::string> notes;
    const std::vector<TradeRow> rows = runTrade(o, notes);
    const std::string markdown = tradeMarkdown(rows, notes);
    std::fputs(markdown.c_str(), stdout);
    if (!mJson.empty()) writeText(mJson, tradeJson(rows).dump(2) + "\n");
    if (!mMarkdown.empty()) writeText(mMarkdown, markdown);
    std::printf("\nsw-bench trade: %zu settings in %.1f s\n", rows.size(), wall.elapsedMs() / 1e3);
    return 0;
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-bench trade: %s\n", e.what());
    return 1;
  }
}

}  // namespace sw::bench
