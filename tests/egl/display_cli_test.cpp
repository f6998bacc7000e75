// sw-display's command line: its user-facing errors and its check report.
//
// Oracle for the errors (config/README.md "Validation", docs/architecture.md "Errors"): a bad
// configuration file or a bad flag is a user-fixable error: exit status 1, nothing on stdout,
// exactly one line on stderr, "sw-display: ...". A configuration error names the file as it
// was given, the line (checked against the line of the file that holds the offending key or
// value) and the key; a TOML syntax error names the file, the line and the column (the parser
// stops before it knows a key). A flag error names the flag, and is raised before any
// compositor starts (no compositors-group log appears under --out).
// Oracle for the check report: config/README.md's table of the shipped configurations (1, 2,
// 8, 8 and 10 pipes), and the report's own promises: valid JSON, one entry per pipe with its
// image file f0000/<pipe>.png and the sw-render view of its size.
// The shared flags and the PNGs' alpha: see the tests' own comments.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

namespace fs = std::filesystem;

// The 1-based number of the only line of `text` that contains `needle`.
int lineOf(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  int number = 0, found = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find(needle) != std::string::npos) {
      EXPECT_EQ(found, 0) << "'" << needle << "' is on more than one line";
      found = number;
    }
  }
  EXPECT_GT(found, 0) << "'" << needle << "' is on no line";
  return found;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// One clear line: status 1, no stdout, a single "sw-display: " line on stderr.
void expectOneLineError(const ToolRun& run) {
  EXPECT_EQ(run.status, 1) << describe(run);
  EXPECT_EQ(run.out, "") << describe(run);
  EXPECT_EQ(run.err.rfind("sw-display: ", 0), 0u) << describe(run);
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(run.err.back(), '\n') << describe(run);
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "more than one line:\n" << run.err;
}

struct BadConfig {
  const char* name;
  std::string text;
  std::string lineHolding;  // text on the offending line
  std::string key;          // "" for a syntax error: the message gives the column instead
};

TEST(DisplayCli, BadConfigFilesGiveOneLineNamingFileLineAndKey) {
  const ScratchDir scratch;
  const std::string stereo = readText(shippedConfig("desktop-stereo.toml"));
  const std::string nonRectangular = R"(# The corners are not a rectangle: upper_left leans inwards.
[observer]
position = [0.0, 0.0, 0.6]

[volume]
centre = [0.0, 0.0, -0.15]
size = 0.25

[[screen]]
name = "monitor"
lower_left = [-0.3, -0.17, 0.0]
lower_right = [0.3, -0.17, 0.0]
upper_left = [-0.25, 0.17, 0.0]

[[pipe]]
name = "monitor-mono"
screen = "monitor"
eye = "mono"
size = [120, 68]
)";
  const std::vector<BadConfig> cases = {
      {"syntax", replaced(stereo, "iod = 0.064", "iod = = 0.064"), "iod = = 0.064", ""},
      {"missing-screen",
       replaced(stereo, "screen = \"monitor\"\neye = \"right\"",
                "screen = \"monitr\"\neye = \"right\""),
       "screen = \"monitr\"", "screen"},
      {"non-rectangular", nonRectangular, "upper_left = [-0.25", "upper_left"},
      {"duplicate-name",
       replaced(stereo, "name = \"monitor-right\"", "name = \"monitor-left\" # again"),
       "name = \"monitor-left\" # again", "name"},
      {"unknown-key", replaced(stereo, "iod = 0.064", "iod = 0.064\neye_separation = 0.064"),
       "eye_separation", "eye_separation"},
  };
  for (const BadConfig& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = scratch.file(std::string(c.name) + ".toml");
    writeText(path, c.text);
    const std::string where = path + ":" + std::to_string(lineOf(c.text, c.lineHolding)) + ":";
    for (const char* mode : {"--check", "--volume synthetic:engine:64x64x28 --launch local"}) {
      SCOPED_TRACE(mode);
      const ToolRun run =
          runTool(scratch, c.name, tool("sw-display"), "--config '" + path + "' " + mode, 60);
      expectOneLineError(run);
      if (std::string(mode) == "--check") std::printf("  %-16s %s", c.name, run.err.c_str());
      EXPECT_NE(run.err.find(where), std::string::npos) << "expected " << where << "\n" << run.err;
      if (c.key.empty()) {
        EXPECT_NE(run.err.find("column"), std::string::npos) << run.err;
      } else {
        EXPECT_NE(run.err.find(c.key + "'"), std::string::npos)
            << "expected the key '" << c.key << "'\n"
            << run.err;
      }
    }
  }
}

TEST(DisplayCli, BadFlagsGiveOneClearLineBeforeAnythingStarts) {
  const ScratchDir scratch;
  const std::string config = shippedConfig("desktop-stereo.toml");
  const std::string out = scratch.file("out");
  const std::string volume = std::string("--volume ") + kEngineVolume;
  struct BadFlag {
    const char* name;
    std::string args;
    std::string named;  // what the line must name
  };
  const std::vector<BadFlag> cases = {
      {"pipe-size", volume + " --launch local --pipe-size 0x5", "--pipe-size"},
      {"launch", volume + " --launch remote", "--launch"},
      {"no-volume", "--launch local", "--volume"},
  };
  for (const BadFlag& c : cases) {
    SCOPED_TRACE(c.name);
    const ToolRun run = runTool(scratch, c.name, tool("sw-display"),
                                "--config '" + config + "' " + c.args + " --out '" + out + "'", 60);
    expectOneLineError(run);
    std::printf("  %-10s %s", c.name, run.err.c_str());
    EXPECT_NE(run.err.find(c.named), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(out + "/compositors-group0.log")) << "a compositor job was started";
  }
  // The offending value is quoted where there is one.
  const ToolRun size = runTool(scratch, "pipe-size-value", tool("sw-display"),
                               "--config '" + config + "' " + volume + " --pipe-size 0x5", 60);
  EXPECT_NE(size.err.find("0x5"), std::string::npos) << size.err;
}

// Hostile inputs found in review (issue 13): every one is a single clear line, never a crash,
// a hang or a huge read. A FIFO is refused, not waited on: a hang would end in timeout's
// status 124, which expectOneLineError reports. Each run may take at most 30 s, far more than
// any of them needs.
TEST(DisplayCli, HostileFilesGiveOneClearLine) {
  const ScratchDir scratch;
  const std::string config = shippedConfig("desktop-stereo.toml");
  const std::string fifo = scratch.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string deep = "a";
  for (int i = 0; i < 50000; ++i) deep += ".a";
  writeText(scratch.file("deep.toml"), deep + " = 1\n");
  writeText(scratch.file("times.csv"), "0,0,1.7,0.6,1,0,0,0\n1e300,0,1.7,0.6,1,0,0,0\n");
  writeText(scratch.file("long.csv"), "0,0,1.7,0.6,1,0,0,0\n1e9,0,1.7,0.6,1,0,0,0\n");
  writeText(scratch.file("big.tf"), "0:0:0:0:0\n");
  fs::resize_file(scratch.file("big.tf"), uint64_t{64} << 20);  // sparse
  // --check shows the configuration's own path, so the tracker files come through [path].
  const std::string stereo = readText(config);
  for (const std::string name : {"fifo", "times.csv", "long.csv"})
    writeText(scratch.file("tracked-" + name + ".toml"),
              replaced(replaced(stereo, "name = \"rotation\"", "tracker = \"" + name + "\""),
                       "frames = 180\n", ""));
  const auto tracked = [&](const std::string& name) {
    return "--config '" + scratch.file("tracked-" + name + ".toml") + "' --check";
  };
  struct Hostile {
    const char* name;
    std::string args;
    std::string says;  // what the line must say
  };
  // Three walls of 64 x 64 tiles: 12288 screens from a 1.8 KB file (the seam check once took
  // minutes); over the limit of 4096 screens.
  std::string walls = stereo.substr(0, stereo.find("[[screen]]"));
  for (const char* name : {"a", "b", "c"})
    walls += std::string("[[screen]]\nname = \"") + name +
             "\"\ncentre = [0.0, 0.3, -0.6]\nsize = [0.5, 0.3]\n"
             "wall = { rows = 64, cols = 64 }\n\n";
  writeText(scratch.file("walls.toml"), walls + stereo.substr(stereo.find("[[pipe]]")));
  const std::string c = "--config '" + config + "' --check ";
  const std::vector<Hostile> cases = {
      {"config-fifo", "--config '" + fifo + "' --check", fifo + ": not a regular file"},
      {"config-zero", "--config /dev/zero --check", "/dev/zero: not a regular file"},
      {"config-deep", "--config '" + scratch.file("deep.toml") + "' --check",
       scratch.file("deep.toml") + ":1: a dotted key with more than 32 parts"},
      {"tf-fifo", c + "--tf-file '" + fifo + "'", fifo + ": not a regular file"},
      {"tf-zero", c + "--tf-file /dev/zero", "/dev/zero: not a regular file"},
      {"tf-big", c + "--tf-file '" + scratch.file("big.tf") + "'", "larger than 4 MiB"},
      {"volume-fifo", c + "--volume '" + fifo + ".nrrd'", fifo + ".nrrd: not a regular file"},
      {"tiles", "--config '" + scratch.file("walls.toml") + "' --check", "more than 4096 screens"},
      {"tracker-fifo", tracked("fifo"), fifo + ": not a regular file"},
      {"tracker-times", tracked("times.csv"),
       scratch.file("times.csv") + ":2: time 1e+300 is outside"},
      {"tracker-frames", tracked("long.csv"), "more than 10000000 frames"},
  };
  ASSERT_EQ(::mkfifo((fifo + ".nrrd").c_str(), 0600), 0);
  for (const Hostile& h : cases) {
    SCOPED_TRACE(h.name);
    const ToolRun run = runTool(scratch, h.name, tool("sw-display"), h.args, 30);
    expectOneLineError(run);
    std::printf("  %-14s %s", h.name, run.err.c_str());
    EXPECT_NE(run.err.find(h.says), std::string::npos) << run.err;
  }
}

// The flags sw-display shares with the other tools (tools/common/render_flags.h,
// volume_flags.h) refuse a bad value with the module's own line, the line every other tool
// gives (tests/unit/tools/shared_flags_cli_test.cpp), before any compositor starts.
TEST(DisplayCli, SharedFlagsAreRefusedAsEveryToolRefusesThem) {
  const ScratchDir scratch;
  const std::string config = shippedConfig("desktop-stereo.toml");
  const std::string out = scratch.file("out");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--quality 17", "--quality: expected intermediate pixels per voxel in (0, 16], got '17'"},
      {"--interp cubic", "--interp: expected nearest or bilinear, got 'cubic'"},
      {"--early-termination 0", "--early-termination: expected an opacity in (0, 1], got '0'"},
      {"--opacity-correction true",
       "--opacity-correction: expected off, frame, ray or on, got 'true'"},
      {"--background 0,0,2",
       "--background: expected R,G,B with each channel in [0, 1], got '0,0,2'"},
      {"--codec gzip",
       "--codec: expected raw, rle-image, rle-window, lz4-window or zstd-window, got 'gzip'"},
      {"--format float64", "--format: expected float32 or float16, got 'float64'"},
      {"--partition random", "--partition: expected equal or cost, got 'random'"},
      {"--tf ramp --tf-file /etc/hostname", "--tf-file: give either --tf or --tf-file, not both"},
      {"--memory-budget 0", "--memory-budget: expected a number of GiB in (0, 1000000), got '0'"},
      {"--raw-type int7", "--raw-type: expected uint8, uint16 or float32, got 'int7'"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const ToolRun run = runTool(scratch, "shared", tool("sw-display"),
                                "--config '" + config + "' --volume " + kEngineVolume +
                                    " --launch local " + args + " --out '" + out + "'",
                                60);
    expectOneLineError(run);
    EXPECT_EQ(run.err, "sw-display: " + message + "\n");
    EXPECT_FALSE(fs::exists(out + "/compositors-group0.log")) << "a compositor job was started";
  }
  // The words the other tools take are taken here too.
  const ToolRun on = runTool(
      scratch, "on", tool("sw-display"),
      "--config '" + config + "' --volume " + kEngineVolume + " --opacity-correction off --check",
      60);
  EXPECT_EQ(on.status, 0) << describe(on);
}

// Pipe PNGs are opaque by default, what the screen showed, and the montage is labelled and
// opaque; --png-alpha keeps alpha = accumulated opacity in both. Oracle: the engine does not
// cover the whole pipe, so with alpha kept some pixels have alpha 0, and without none has
// alpha below 255.
TEST(DisplayCli, PngsAreOpaqueUnlessPngAlpha) {
  const ScratchDir scratch;
  const std::string config = shippedConfig("desktop-mono.toml");
  const nlohmann::json check = checkJson(scratch, config);
  ASSERT_EQ(check.at("pipes").size(), 1u);
  const std::string file = check.at("pipes").at(0).at("file").get<std::string>();
  const auto minAlpha = [](const Image8& image) {
    uint8_t lowest = 255;
    for (size_t i = 3; i < image.rgba.size(); i += 4) lowest = std::min(lowest, image.rgba[i]);
    return lowest;
  };
  for (const bool alpha : {false, true}) {
    SCOPED_TRACE(alpha ? "--png-alpha" : "default");
    const std::string out = scratch.file(alpha ? "alpha" : "opaque");
    const ToolRun run = runTool(scratch, alpha ? "alpha" : "opaque", tool("sw-display"),
                                "--config '" + config + "' --volume " + kEngineVolume +
                                    " --launch local --warp cpu --frames 1 --path fixed"
                                    " --pipe-size 64x48 --out '" +
                                    out + "'" + (alpha ? " --png-alpha" : ""),
                                120);
    ASSERT_EQ(run.status, 0) << describe(run);
    const Image8 pipe = readPng8(out + "/" + file);
    const Image8 montage = readPng8(out + "/f0000/montage-mono.png");
    EXPECT_GT(coveredPixels(pipe), 0) << "the engine is not in view";
    if (alpha) {
      EXPECT_EQ(minAlpha(pipe), 0);
      EXPECT_EQ(minAlpha(montage), 0);
    } else {
      EXPECT_EQ(minAlpha(pipe), 255);
      EXPECT_EQ(minAlpha(montage), 255);
    }
  }
}

// A launched group that dies before dialling in is named in the error with its exit status
// and the end of its log, so a failure on a loaded machine says why (the log file itself
// sits in the run's folder, which a test removes), and the display says so as soon as the
// group's mpirun has ended rather than after its connect timeout. Oracle: /bin/false as the
// compositor exits 1 at once, so mpirun exits non-zero; the connect timeout is 10 minutes
// and the run is killed after 60 s, so only a display that stopped waiting passes.
TEST(DisplayCli, AGroupThatDiesBeforeDiallingInIsNamedWithItsLog) {
  const ScratchDir scratch;
  const std::string config = shippedConfig("desktop-mono.toml");
  const ToolRun run = runTool(scratch, "dead", "env SW_COMPOSITOR=/bin/false " + tool("sw-display"),
                              "--config '" + config + "' --volume " + kEngineVolume +
                                  " --launch local --warp cpu --frames 1 --connect-timeout-ms "
                                  "600000 --out '" +
                                  scratch.file("out") + "'",
                              60);
  EXPECT_EQ(run.status, 1) << describe(run);
  EXPECT_NE(run.err.find("stopped waiting for the compositor group: its mpirun exited with status"),
            std::string::npos)
      << describe(run);
  EXPECT_NE(run.err.find("compositor group 0 (mpirun) exited with status"), std::string::npos)
      << describe(run);
  EXPECT_NE(run.err.find("its log"), std::string::npos) << describe(run);
}

TEST(DisplayCli, CheckJsonOfTheShippedConfigs) {
  const ScratchDir scratch;
  const std::vector<std::pair<std::string, size_t>> shipped = {{"desktop-mono.toml", 1},
                                                               {"desktop-stereo.toml", 2},
                                                               {"powerwall-2x2-stereo.toml", 8},
                                                               {"cave-4wall-stereo.toml", 8},
                                                               {"cave-5wall-stereo.toml", 10}};
  for (const auto& [name, pipes] : shipped) {
    SCOPED_TRACE(name);
    const ToolRun run = runTool(scratch, name, tool("sw-display"),
                                "--config '" + shippedConfig(name) + "' --check --json", 60);
    ASSERT_EQ(run.status, 0) << describe(run);
    EXPECT_EQ(run.err, "");
    nlohmann::json check;
    ASSERT_NO_THROW(check = nlohmann::json::parse(run.out)) << run.out;
    EXPECT_EQ(check.at("config").get<std::string>(), shippedConfig(name));
    EXPECT_EQ(check.at("frame"), 0);
    ASSERT_EQ(check.at("pipes").size(), pipes);
    std::set<std::string> names;
    std::set<int> groups;
    for (const nlohmann::json& p : check.at("pipes")) {
      const std::string pipe = p.at("pipe").get<std::string>();
      names.insert(pipe);
      groups.insert(p.at("group").get<int>());
      EXPECT_EQ(p.at("file").get<std::string>(), "f0000/" + pipe + ".png");
      for (const char* key : {"eye", "screen_ll", "screen_lr", "screen_ul"}) {
        EXPECT_EQ(p.at(key).size(), 3u) << pipe << " " << key;
      }
      const std::string size = std::to_string(p.at("size").at(0).get<int>()) + "x" +
                               std::to_string(p.at("size").at(1).get<int>());
      const std::string view = p.at("sw_render_view").get<std::string>();
      EXPECT_EQ(view.rfind("--eye ", 0), 0u) << view;
      EXPECT_NE(view.find(" --screen "), std::string::npos) << view;
      EXPECT_NE(view.find(" --size " + size), std::string::npos) << view;
      const std::string eyeName = p.at("eye_name").get<std::string>();
      EXPECT_TRUE(eyeName == "left" || eyeName == "right" || eyeName == "mono") << eyeName;
    }
    EXPECT_EQ(names.size(), pipes) << "pipe names are unique";
    EXPECT_EQ(check.at("groups").get<size_t>(), groups.size());
    EXPECT_EQ(*groups.begin(), 0);
    EXPECT_EQ(*groups.rbegin(), static_cast<int>(groups.size()) - 1);
  }
}

}  // namespace
}  // namespace sw::test::display
