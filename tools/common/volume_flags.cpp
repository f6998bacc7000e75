#include "common/volume_flags.h"

#include "common/flag_grammar.h"
#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

namespace {

constexpr Interval kBudgetRangeGib{0.0, 1e6, true, true};
constexpr int64_t kMaxRawEdge = int64_t{1} << 31;
constexpr double kBytesPerGib = 1073741824.0;

volume::Dims rawDims(const std::string& text) {
  const std::string expected =
      "NXxNYxNZ with each size in [1, " + std::to_string(kMaxRawEdge) + "]";
  const auto parts = split(text, 'x');
  if (parts.size() != 3) badValue("--raw-dims", expected, text);
  int64_t n[3] = {};
  for (size_t i = 0; i < 3; ++i) {
    try {
      n[i] = parseInt(parts[i], "--raw-dims");
    } catch (const Error&) {
      badValue("--raw-dims", expected, text);
    }
    if (n[i] < 1 || n[i] > kMaxRawEdge) badValue("--raw-dims", expected, text);
  }
  volume::Dims dims;
  dims.x = n[0];
  dims.y = n[1];
  dims.z = n[2];
  return dims;
}

volume::SampleType rawType(const std::string& text) {
  // "float" is float32's older name, still read.
  if (text == "float") return volume::SampleType::kFloat32;
  switch (oneOf(text, "--raw-type", {"uint8", "uint16", "float32"})) {
    case 0:
      return volume::SampleType::kUint8;
    case 1:
      return volume::SampleType::kUint16;
    default:
      return volume::SampleType::kFloat32;
  }
}

// A whole number >= 0 for `flag`, described as `expected` in its error.
int64_t countFlag(const std::string& text, const char* flag, const std::string& expected) {
  int64_t count = 0;
  try {
    count = parseInt(text, flag);
  } catch (const Error&) {
    badValue(flag, expected, text);
  }
  if (count < 0) badValue(flag, expected, text);
  return count;
}

}  // namespace

void VolumeFlags::add(CLI::App& app, const std::string& defaultSpec, bool required) {
  mSpec = defaultSpec;
  CLI::Option* volume = app.add_option(
      "--volume", mSpec,
      "PATH (.nrrd .nhdr .nii .nii.gz .mha .mhd .den .raw) or synthetic:NAME[:NXxNYxNZ], "
      "NAME one of engine, marschner-lobb, sphere, fog, shepp-logan");
  if (!defaultSpec.empty()) volume->capture_default_str();
  if (required) volume->required();
  addLoading(app);
}

void VolumeFlags::addLoading(CLI::App& app) {
  addMemoryBudget(app, "largest volume to load, GiB (default 3/4 of RAM)");
  app.add_option("--raw-dims", mRawDims, "raw volume size NXxNYxNZ");
  app.add_option("--raw-type", mRawType, "raw sample type uint8 | uint16 | float32");
  app.add_option("--raw-spacing", mRawSpacing, "raw voxel spacing X,Y,Z, each > 0")
      ->capture_default_str();
  app.add_option("--raw-endian", mRawEndian, "raw byte order little | big")->capture_default_str();
  app.add_option("--raw-offset", mRawOffset, "raw header bytes to skip")->capture_default_str();
  app.add_option("--timepoint", mTimepoint, "the volume of a 4-D series to read, from 0")
      ->capture_default_str();
  mOrientationOption =
      app.add_option("--orientation", mOrientation,
                     "voxel (voxel axes on world axes) | header (the header's anatomy: "
                     "left +x, superior +y, anterior +z; docs/orientation.md)")
          ->capture_default_str();
}

void VolumeFlags::addMemoryBudget(CLI::App& app, const std::string& help) {
  mMemoryBudgetOption = app.add_option("--memory-budget", mMemoryBudget, help);
}

VolumeChoices VolumeFlags::resolve() const {
  VolumeChoices c;
  c.spec = mSpec;
  c.memoryBudgetGiven = mMemoryBudgetOption && mMemoryBudgetOption->count() > 0;
  if (c.memoryBudgetGiven) {
    const double gib =
        numberIn(mMemoryBudget, "--memory-budget", "a number of GiB", kBudgetRangeGib);
    c.load.memoryBudgetBytes = static_cast<uint64_t>(gib * kBytesPerGib);
  }
  volume::RawOptions& raw = c.load.raw;
  if (!mRawDims.empty()) raw.dims = rawDims(mRawDims);
  if (!mRawType.empty()) raw.type = rawType(mRawType);
  raw.spacing = positiveVec3(mRawSpacing, "--raw-spacing");
  raw.byteOrder = oneOf(mRawEndian, "--raw-endian", {"little", "big"}) == 0
                      ? volume::ByteOrder::kLittle
                      : volume::ByteOrder::kBig;
  raw.headerBytes =
      static_cast<uint64_t>(countFlag(mRawOffset, "--raw-offset", "a byte count >= 0"));
  c.load.timepoint = countFlag(mTimepoint, "--timepoint", "a timepoint index >= 0");
  c.load.orientation = oneOf(mOrientation, "--orientation", {"voxel", "header"}) == 0
                           ? volume::Orientation::kVoxel
                           : volume::Orientation::kHeader;
  c.orientationGiven = mOrientationOption && mOrientationOption->count() > 0;
  return c;
}

}  // namespace sw::tools
