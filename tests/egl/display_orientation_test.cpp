// `--orientation header` through the whole display (docs/orientation.md): the display streams
// the samples in file order with the header's axis order, each compositor reorders them once,
// and the pipe image must be the one `sw-render --orientation header` renders for the pipe's
// view. The volume is an LPS NRRD with a mirrored, permuted grid (file x runs posterior, y
// left, z superior: det < 0) and asymmetric content, written by the test, so a missing or
// wrong reorder on either side changes the image.
//
// Oracle: sw-render --orientation header with the pipe's sw_render_view (whose placement of
// markers by the header is pinned by tests/formats/orientation_renders_marker.py). Tolerance:
// none, with --warp cpu (the warp sw-render uses, as tests/egl/display_cave_test.cpp states).
// Both ways of asking are run: the flag, and the configuration's `[volume] axes = "header"`.
// Not vacuous: the voxel-orientation image of the same view differs from the header one.

#include <gtest/gtest.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

constexpr int kWidth = 120, kHeight = 68;
constexpr const char* kTf = "0:0:0:0:0,0.2:0:0:0:0,0.5:1:0.5:0.2:0.4,1:1:1:1:0.9";

// 20x24x28 uint8, x fastest: a bright block near the file origin and a dimmer bar along file y.
std::string writeVolume(const ScratchDir& scratch) {
  const int nx = 20, ny = 24, nz = 28;
  std::string samples(static_cast<size_t>(nx * ny * nz), '\0');
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        uint8_t v = 0;
        if (x >= 2 && x < 7 && y >= 3 && y < 9 && z >= 4 && z < 12) v = 250;
        if (x >= 12 && x < 15 && z >= 18 && z < 21) v = 150;
        samples[static_cast<size_t>(x + nx * (y + ny * z))] = static_cast<char>(v);
      }
  const std::string path = scratch.file("mirrored.nrrd");
  writeText(path,
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 20 24 28\nencoding: raw\n"
            "space: left-posterior-superior\n"
            "space directions: (0,1,0) (1.5,0,0) (0,0,1.25)\nspace origin: (0,0,0)\n\n" +
                samples);
  return path;
}

std::string display(const ScratchDir& scratch, const std::string& config, const std::string& volume,
                    const std::string& flags, const std::string& tag) {
  const std::string out = scratch.file(tag);
  const ToolRun run = runTool(scratch, tag, tool("sw-display"),
                              "--config '" + config + "' --volume '" + volume + "' --tf '" + kTf +
                                  "' --launch local --frames 1 --path fixed --pipe-size " +
                                  std::to_string(kWidth) + "x" + std::to_string(kHeight) +
                                  " --warp cpu --png-alpha --out '" + out + "' " + flags,
                              120);
  EXPECT_EQ(run.status, 0) << describe(run);
  return out;
}

TEST(DisplayOrientation, PipeImagesEqualSwRenderOnTheHeadersAxes) {
  const ScratchDir scratch;
  const std::string volume = writeVolume(scratch);
  const std::string shipped = shippedConfig("desktop-mono.toml");
  const std::string byKey = scratch.file("header-axes.toml");
  writeText(byKey, replacedFirst(readText(shipped), "[volume]\n", "[volume]\naxes = \"header\"\n"));
  const nlohmann::json pipe = checkJson(scratch, shipped).at("pipes").at(0);
  const std::string view = swRenderView(pipe, kWidth, kHeight);

  const auto render = [&](const std::string& orientation) {
    const std::string png = scratch.file("sw-render-" + orientation + ".png");
    const ToolRun run = runTool(scratch, "render-" + orientation, tool("sw-render"),
                                "--volume '" + volume + "' --tf '" + kTf + "' --orientation " +
                                    orientation + " " + view + " --out '" + png + "'",
                                60);
    EXPECT_EQ(run.status, 0) << describe(run);
    return readPng8(png);
  };
  const Image8 expected = render("header");
  const Image8 voxel = render("voxel");
  EXPECT_GT(coveredPixels(expected), 100) << "the volume must show";
  EXPECT_FALSE(expected == voxel) << "the header's axes must change this view";

  const std::string file = pipe.at("file").get<std::string>();
  const Image8 byFlag =
      readPng8(display(scratch, shipped, volume, "--orientation header", "flag") + "/" + file);
  EXPECT_TRUE(byFlag == expected) << "--orientation header: the pipe differs from sw-render";
  const Image8 byConfig = readPng8(display(scratch, byKey, volume, "", "key") + "/" + file);
  EXPECT_TRUE(byConfig == expected) << "[volume] axes = \"header\": the pipe differs";
  // The flag overrides the configuration.
  const Image8 overridden =
      readPng8(display(scratch, byKey, volume, "--orientation voxel", "override") + "/" + file);
  EXPECT_TRUE(overridden == voxel) << "--orientation voxel must override axes = \"header\"";
}

}  // namespace
}  // namespace sw::test::display
