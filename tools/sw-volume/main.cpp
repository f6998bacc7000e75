// sw-volume: what shearwall makes of a volume, and that volume as NRRD for other tools.
//   sw-volume info VOLUME [volume flags] [--tf ... | --tf-file F] [--json]
//   sw-volume convert IN OUT.nrrd|OUT.nhdr [volume flags] [--encoding raw|gzip]
// VOLUME is anything the other tools read (a file, or synthetic:NAME[:NXxNYxNZ]); the volume
// flags are theirs (--memory-budget, --raw-*, --timepoint). Errors: one line on stderr,
// "sw-volume: WHERE: WHAT", exit 1; convert never leaves a partial file (writeNrrd writes
// atomically).

#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "cli_support.h"
#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "core/error.h"
#include "sw-volume/classified_size.h"
#include "sw-volume/info_report.h"
#include "sw-volume/volume_summary.h"
#include "volume/formats.h"
#include "volume/memory_budget.h"
#include "volume/volume_description.h"
#include "volume/volume_loader.h"

namespace {

using sw::tools::RenderFlags;
using sw::tools::VolumeFlags;

struct Commands {
  std::string infoVolume, convertIn, convertOut, encoding = "raw";
  bool json = false;
  VolumeFlags infoFlags, convertFlags;
  RenderFlags tfFlags;
  CLI::App* info = nullptr;
  CLI::App* convert = nullptr;
};

void addCommands(CLI::App& app, Commands& c) {
  app.require_subcommand(1);
  c.info = app.add_subcommand("info",
                              "dimensions, type, spacing, range, histogram, orientation, "
                              "timepoints and memory of a volume");
  c.info->add_option("VOLUME", c.infoVolume, "PATH or synthetic:NAME[:NXxNYxNZ]")->required();
  c.info->add_flag("--json", c.json, "print JSON instead of text");
  c.infoFlags.addLoading(*c.info);
  c.tfFlags.addTransferFunction(*c.info);
  c.convert = app.add_subcommand("convert", "write a volume as NRRD (with its spacing)");
  c.convert->add_option("IN", c.convertIn, "PATH or synthetic:NAME[:NXxNYxNZ]")->required();
  c.convert->add_option("OUT", c.convertOut, "OUT.nrrd (attached) or OUT.nhdr (detached)")
      ->required();
  c.convert->add_option("--encoding", c.encoding, "raw | gzip")->capture_default_str();
  c.convertFlags.addLoading(*c.convert);
}

int runInfo(const Commands& c) {
  sw::tools::VolumeChoices choices = c.infoFlags.resolve();
  const sw::volume::TransferFunction tf = c.tfFlags.resolve().transferFunction;
  const auto description = sw::volume::describeVolume(c.infoVolume, choices.load);
  const sw::volume::Volume volume = sw::volume::readVolume(description, choices.load);
  sw::tools::VolumeReport report;
  report.volume = &volume;
  report.timepoints = description.timepoints;
  report.timepoint = choices.load.timepoint;
  report.budgetBytes = choices.load.memoryBudgetBytes;
  report.loadedBytes =
      sw::volume::checkMemoryBudget(volume.dims(), volume.type(), report.budgetBytes, c.infoVolume);
  report.transferFunction = tf.text();
  report.samples = sw::tools::summarize(volume);
  report.classified = sw::tools::classifiedSize(volume, tf);
  if (c.json) {
    std::cout << sw::tools::reportJson(report).dump(2) << "\n";
  } else {
    std::cout << sw::tools::reportText(report);
  }
  return 0;
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int runConvert(const Commands& c) {
  sw::volume::NrrdWriteOptions options;
  options.encoding = sw::tools::oneOf(c.encoding, "--encoding", {"raw", "gzip"}) == 0
                         ? sw::volume::NrrdEncoding::kRaw
                         : sw::volume::NrrdEncoding::kGzip;
  options.detached = endsWith(c.convertOut, ".nhdr");
  if (!options.detached && !endsWith(c.convertOut, ".nrrd"))
    sw::fail(c.convertOut, "the output must be named .nrrd (attached) or .nhdr (detached)");
  const sw::tools::VolumeChoices choices = c.convertFlags.resolve();
  const sw::volume::Volume volume = sw::volume::loadVolume(c.convertIn, choices.load);
  sw::volume::writeNrrd(volume, c.convertOut, options);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app("sw-volume: what shearwall makes of a volume, and the volume as NRRD");
    Commands commands;
    addCommands(app, commands);
    if (const auto status = sw::tools::parseOrExit(app, argc, argv, "sw-volume")) return *status;
    return commands.info->parsed() ? runInfo(commands) : runConvert(commands);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-volume: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sw-volume: out of memory (try a smaller volume or --memory-budget)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sw-volume: unexpected error: %s\n", e.what());
    return 1;
  }
}
