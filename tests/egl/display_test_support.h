#pragma once
// Helpers shared by the sw-display tests (tests/egl/display_*_test.cpp): the programs' paths,
// running one of them under `timeout` with stdout and stderr kept apart, the check report as
// JSON, and 8-bit RGBA images read back from the PNGs the programs write.
//
// Every program runs through `timeout -k 5 SECONDS`, so a hung display or compositor ends
// the test with a failure instead of hanging ctest (ctest's own limit is 300 s).

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/image_io.h"
#include "test_support.h"

namespace sw::test::display {

// build/<preset>/tools/<name>/<name>
inline std::string tool(const std::string& name) {
  return std::string(SW_TOOLS_DIR) + "/" + name + "/" + name;
}

// A shipped configuration, config/<name>.
inline std::string shippedConfig(const std::string& name) {
  return std::string(SW_SOURCE_DIR) + "/config/" + name;
}

// The semi-transparent TF of the compositor and GL warp tests: air and the cast's partial
// volume edges transparent, the metal at 0.3 per voxel, the shafts nearly opaque, so images
// have soft edges and gradients (what float rounding in a warp would show in).
inline constexpr const char* kEngineTf = "0:0:0:0:0,0.3:0:0:0:0,0.5:1:0.6:0.3:0.3,1:1:1:1:0.9";
inline constexpr const char* kEngineVolume = "synthetic:engine:64x64x28";

inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct ToolRun {
  int status = -1;
  std::string out;  // its stdout
  std::string err;  // its stderr
  double seconds = 0.0;
};

// Runs `program args` (a shell fragment: quote what needs it) with its output in files of
// `scratch` named after `tag`, under `timeout -k 5 timeoutSeconds`; status 124 or 137 means
// the timeout ended it.
inline ToolRun runTool(const ScratchDir& scratch, const std::string& tag,
                       const std::string& program, const std::string& args, int timeoutSeconds) {
  const std::string outFile = scratch.file(tag + ".stdout");
  const std::string errFile = scratch.file(tag + ".stderr");
  const std::string line = "( timeout -k 5 " + std::to_string(timeoutSeconds) + " " + program +
                           " " + args + " >'" + outFile + "' 2>'" + errFile + "' )";
  const auto start = std::chrono::steady_clock::now();
  const CommandResult result = runCommand(line);
  ToolRun run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.status = result.status;
  run.out = readText(outFile);
  run.err = readText(errFile) + result.output;
  return run;
}

// Printed with failures: what the program said.
inline std::string describe(const ToolRun& run) {
  return "exit status " + std::to_string(run.status) + "\n--- stdout\n" + run.out + "--- stderr\n" +
         run.err;
}

// `sw-display --config F --check --json`, parsed.
inline nlohmann::json checkJson(const ScratchDir& scratch, const std::string& config) {
  const ToolRun run =
      runTool(scratch, "check", tool("sw-display"), "--config '" + config + "' --check --json", 60);
  EXPECT_EQ(run.status, 0) << describe(run);
  return nlohmann::json::parse(run.out);
}

// The sw-render view of one pipe with its output size replaced by widthxheight (sw-display's
// --pipe-size overrides every pipe's size the same way).
inline std::string swRenderView(const nlohmann::json& pipe, int width, int height) {
  const std::string view = pipe.at("sw_render_view").get<std::string>();
  const size_t size = view.rfind("--size ");
  EXPECT_NE(size, std::string::npos) << view;
  return view.substr(0, size) + "--size " + std::to_string(width) + "x" + std::to_string(height);
}

// An 8-bit RGBA image: the bytes of a PNG as the programs wrote them (readPng gives x / 255,
// which quantize8 maps back to x exactly).
struct Image8 {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // row 0 at the top
  const uint8_t* at(int x, int y) const {
    return &rgba[4 *
                 (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x))];
  }
  bool operator==(const Image8&) const = default;
};

inline Image8 readPng8(const std::string& path) {
  const Image image = readPng(path);
  Image8 out;
  out.width = image.width();
  out.height = image.height();
  out.rgba.reserve(4 * image.pixels().size());
  for (const glm::vec4& p : image.pixels())
    for (int c = 0; c < 4; ++c) out.rgba.push_back(quantize8(static_cast<double>(p[c])));
  return out;
}

// Pixels with any alpha, what a renderer drew over the background.
inline int64_t coveredPixels(const Image8& image) {
  int64_t n = 0;
  for (size_t i = 3; i < image.rgba.size(); i += 4) n += image.rgba[i] > 0 ? 1 : 0;
  return n;
}

}  // namespace sw::test::display
