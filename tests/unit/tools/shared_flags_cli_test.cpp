// The shared flags (tools/common/render_flags.h, volume_flags.h) as every program meets them:
// a bad value of a shared flag gives the same one line in every tool that takes the flag,
// "PROGRAM: FLAG: expected ..., got 'VALUE'", exit status 1 and nothing else; a good value is
// accepted. Oracle: the module's own error text (tests/unit/tools/shared_flags_test.cpp), so
// the same text in every tool proves that no tool parses the flag its own way. sw-display is
// tested the same way in tests/egl/display_cli_test.cpp (it needs the EGL build).
// Also: progress lines go to terminals only (core/progress.h), so a benchmark's stderr in a
// pipe carries no carriage return.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/progress.h"
#include "test_support.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

std::string toolPath(const std::string& name) {
  return std::string(SW_TOOLS_DIR) + "/" + name + "/" + name;
}

// One program and the arguments that make the rest of its command line valid.
struct Tool {
  std::string name;
  std::string base;
  std::set<std::string> flags;  // the shared flags it takes
};

const std::set<std::string> kVolumeFlags = {
    "--volume",     "--memory-budget", "--raw-dims", "--raw-type", "--raw-spacing", "--raw-endian",
    "--raw-offset", "--timepoint",     "--tf",       "--tf-file",  "--orientation"};

std::set<std::string> with(std::set<std::string> flags, std::initializer_list<const char*> more) {
  flags.insert(more.begin(), more.end());
  return flags;
}

std::vector<Tool> tools() {
  return {
      {"sw-render", "--volume synthetic:fog:8x8x8 --size 8x8 --out /tmp/never-written.png",
       with(kVolumeFlags, {"--quality", "--interp", "--early-termination", "--opacity-correction",
                           "--luminance", "--threads", "--background"})},
      {"sw-codec-bench", "--volume synthetic:fog:8x8x8 --frames 1 --size 8x8",
       with(kVolumeFlags, {"--quality", "--threads"})},
      {"sw-compositor-bench", "--volume synthetic:fog:8x8x8 --frames 1 --size 8 --ranks 1",
       with(kVolumeFlags, {"--quality", "--codec", "--format"})},
      {"sw-bench", "--volume synthetic:fog:8x8x8 --frames 1 --size 8x8 --no-volpack",
       with(kVolumeFlags, {"--quality", "--interp", "--early-termination", "--opacity-correction",
                           "--luminance", "--threads"})},
      {"sw-volpack-bench", "--volume synthetic:fog:8x8x8 --frames 1 --size 8x8", kVolumeFlags},
      {"sw-compositor", "--connect 127.0.0.1:1", {"--memory-budget"}},
      // The volume is its argument, not --volume.
      {"sw-volume",
       "info synthetic:fog:8x8x8",
       {"--memory-budget", "--raw-dims", "--raw-type", "--raw-spacing", "--raw-endian",
        "--raw-offset", "--timepoint", "--tf", "--tf-file", "--orientation"}},
  };
}

struct BadValue {
  std::string flag;
  std::string args;
  std::string message;  // after "PROGRAM: "
};

const std::vector<BadValue> kBadValues = {
    {"--quality", "--quality 17",
     "--quality: expected intermediate pixels per voxel in (0, 16], got '17'"},
    {"--quality", "--quality 0",
     "--quality: expected intermediate pixels per voxel in (0, 16], got '0'"},
    {"--interp", "--interp cubic", "--interp: expected nearest or bilinear, got 'cubic'"},
    {"--early-termination", "--early-termination 1.5",
     "--early-termination: expected an opacity in (0, 1], got '1.5'"},
    {"--opacity-correction", "--opacity-correction true",
     "--opacity-correction: expected off, frame, ray or on, got 'true'"},
    {"--luminance", "--luminance maybe", "--luminance: expected auto or off, got 'maybe'"},
    {"--threads", "--threads -2",
     "--threads: expected a thread count in [0, 1024] (0: all cores), got '-2'"},
    {"--background", "--background 0,0,2",
     "--background: expected R,G,B with each channel in [0, 1], got '0,0,2'"},
    {"--codec", "--codec gzip",
     "--codec: expected raw, rle-image, rle-window, lz4-window or zstd-window, got 'gzip'"},
    {"--format", "--format float64", "--format: expected float32 or float16, got 'float64'"},
    {"--tf", "--tf ramp --tf-file /etc/hostname",
     "--tf-file: give either --tf or --tf-file, not both"},
    {"--memory-budget", "--memory-budget 0",
     "--memory-budget: expected a number of GiB in (0, 1000000), got '0'"},
    {"--raw-type", "--raw-type int7", "--raw-type: expected uint8, uint16 or float32, got 'int7'"},
    {"--raw-dims", "--raw-dims 0x1x1",
     "--raw-dims: expected NXxNYxNZ with each size in [1, 2147483648], got '0x1x1'"},
    {"--raw-endian", "--raw-endian middle", "--raw-endian: expected little or big, got 'middle'"},
    {"--timepoint", "--timepoint -1", "--timepoint: expected a timepoint index >= 0, got '-1'"},
    {"--orientation", "--orientation ras", "--orientation: expected voxel or header, got 'ras'"},
};

TEST(SharedFlagsCli, EveryToolRefusesABadValueWithTheSameLine) {
  for (const Tool& tool : tools()) {
    const std::string program = toolPath(tool.name);
    if (!std::filesystem::exists(program)) {
      // sw-bench and sw-volpack-bench need VolPack (tools/sw-bench/CMakeLists.txt).
      ASSERT_TRUE(tool.name == "sw-bench" || tool.name == "sw-volpack-bench") << program;
      std::printf("  %s not built (no VolPack): not tested\n", tool.name.c_str());
      continue;
    }
    int tested = 0;
    for (const BadValue& bad : kBadValues) {
      if (!tool.flags.count(bad.flag)) continue;
      SCOPED_TRACE(tool.name + " " + bad.args);
      const test::CommandResult r =
          test::runCommand(program + " " + tool.base + " " + bad.args + " </dev/null");
      EXPECT_EQ(r.status, 1);
      EXPECT_EQ(r.output, tool.name + ": " + bad.message + "\n");
      ++tested;
    }
    EXPECT_GT(tested, 0) << tool.name;
  }
}

TEST(SharedFlagsCli, BooleanFlagsTakeOnAndOffInEveryTool) {
  // sw-render and sw-bench both take --opacity-correction: its words run, true does not.
  test::ScratchDir dir;
  for (const char* word : {"on", "off", "frame", "ray"}) {
    const test::CommandResult r =
        test::runCommand(toolPath("sw-render") + " --volume synthetic:fog:8x8x8 --size 8x8 --out " +
                         dir.file("a.png") + " --opacity-correction " + word);
    EXPECT_EQ(r.status, 0) << word << "\n" << r.output;
  }
  if (std::filesystem::exists(toolPath("sw-bench"))) {
    const test::CommandResult r = test::runCommand(
        toolPath("sw-bench") +
        " --volume synthetic:fog:8x8x8 --frames 1 --size 8x8 --no-volpack --reference-every 0"
        " --opacity-correction off --quality 16 --threads 1");
    EXPECT_EQ(r.status, 0) << r.output;
  }
}

TEST(SharedFlagsCli, GoodValuesRunAndProgressStaysOffPipes) {
  // stderr is a pipe here (runCommand), so the benchmarks' frame counters must not show.
  const test::CommandResult codec =
      test::runCommand(toolPath("sw-codec-bench") +
                       " --volume synthetic:sphere:12x12x12 --frames 3 --size 16x16 --quality 16"
                       " --threads 1 --tf 0:0:0:0:0,1:1:1:1:1");
  ASSERT_EQ(codec.status, 0) << codec.output;
  EXPECT_THAT(codec.output, HasSubstr("rle-window"));
  EXPECT_EQ(codec.output.find('\r'), std::string::npos) << codec.output;
  EXPECT_EQ(codec.output.find("frames:"), std::string::npos) << codec.output;
  if (std::filesystem::exists(toolPath("sw-volpack-bench"))) {
    const test::CommandResult volpack =
        test::runCommand(toolPath("sw-volpack-bench") +
                         " --volume synthetic:sphere:12x12x12 --frames 1 --size 16x16 --tf ramp");
    EXPECT_EQ(volpack.status, 0) << volpack.output;
  }
}

TEST(Progress, PrintsOnlyOnATerminal) {
  test::ScratchDir dir;
  const std::string path = dir.file("log.txt");
  std::FILE* file = std::fopen(path.c_str(), "w");
  ASSERT_NE(file, nullptr);
  EXPECT_FALSE(isTerminal(file));
  {
    Progress progress("frames", 10, file, 0);
    for (uint64_t i = 1; i <= 10; ++i) progress.update(i);
  }
  {
    // force: what a terminal would get, so the text itself can be checked.
    Progress progress("forced", 4, file, 0, true);
    progress.update(2);
  }
  std::fclose(file);
  const std::vector<uint8_t> bytes = test::readBytes(path);
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_EQ(text.find("frames"), std::string::npos) << text;
  EXPECT_EQ(text, "\rforced:  50%\rforced: 100%\n");
}

}  // namespace
}  // namespace sw
