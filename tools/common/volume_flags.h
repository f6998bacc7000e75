#pragma once
// The volume flags every tool that reads a volume spells the same way (grammar and error text
// of flag_grammar.h), turned into the spec and volume::LoadOptions the readers take:
//   --volume PATH | synthetic:NAME[:NXxNYxNZ]
//   --memory-budget GIB in (0, 1000000)      largest volume to load (default 3/4 of RAM)
//   --raw-dims NXxNYxNZ, each in [1, 2^31]   --raw-type uint8 | uint16 | float32
//   --raw-spacing X,Y,Z, each > 0            --raw-endian little | big
//   --raw-offset BYTES >= 0                  header bytes to skip
//   --timepoint T >= 0                       the volume of a 4-D series to read (default 0;
//                                            past the end: an error naming the count)
//   --orientation voxel | header             voxel axes on world axes (default), or the
//                                            header's anatomy (docs/orientation.md)
// sw-compositor takes --memory-budget alone (the volume arrives over the socket).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "volume/load_options.h"

namespace sw::tools {

struct VolumeChoices {
  std::string spec;
  volume::LoadOptions load;
  bool memoryBudgetGiven = false;  // --memory-budget was on the command line
  bool orientationGiven = false;   // --orientation was (sw-display: it overrides the config)
};

class VolumeFlags {
 public:
  // --volume and the --raw-* flags, with --memory-budget. An empty defaultSpec makes --volume
  // required; `required` false with an empty default leaves it optional (sw-display --check).
  void add(CLI::App& app, const std::string& defaultSpec, bool required);
  // The same without --volume, for a tool that takes the volume as an argument (sw-volume);
  // resolve() then leaves the spec empty for the tool to fill.
  void addLoading(CLI::App& app);
  // --memory-budget alone; `help` says what it bounds.
  void addMemoryBudget(CLI::App& app, const std::string& help);

  // After app.parse(): every flag checked; throws sw::Error naming the flag and the value.
  VolumeChoices resolve() const;

 private:
  std::string mSpec, mMemoryBudget, mRawDims, mRawType,
      mRawSpacing = "1,1,1", mRawEndian = "little", mRawOffset = "0", mTimepoint = "0",
      mOrientation = "voxel";
  const CLI::Option* mMemoryBudgetOption = nullptr;
  const CLI::Option* mOrientationOption = nullptr;
};

}  // namespace sw::tools
