// Distributed equals serial, through the whole display: 1, 2 and 3 compositor ranks per pipe
// give the same pipe images, bit for bit, on the stereo desktop and on the 8-pipe CAVE, for
// several frames of the rotation path (the volume turns 2 degrees a frame, so each frame has
// its own view plan, and the cost partition re-balances from the previous frame's row costs,
// so the sections' boundaries move). Odd rank counts catch partition bugs (a row dropped or
// composited twice at a section boundary).
//
// Oracle: the 1-rank run. Tolerance: none. Each rank composites a section of the intermediate
// image's rows, and a row range is composited on its own, the same arithmetic whoever does it
// (src/compositor/README.md); the root receives the sections into its image, and the
// factorization and the warp do not depend on the rank count. So any difference at all, in
// any 8-bit channel of any pixel, is a bug (tests/mpi/compositor_mpi_test.cpp pins the same
// at the intermediate image; this test adds the display side: the request, the screen window,
// the warp, the PNG). At 3 ranks both partition modes run: cost (the default) and equal.
// The PNGs keep alpha (--png-alpha): the coverage count below reads it.

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "display_test_support.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

struct RanksCase {
  const char* config;
  int frames;
  int width, height;
};

// The images of every pipe of every frame of one run, in check-report order.
std::vector<Image8> runDisplay(const ScratchDir& scratch, const RanksCase& c,
                               const nlohmann::json& check, const std::string& tag,
                               const std::string& flags) {
  const std::string out = scratch.file(tag);
  const std::string stats = scratch.file(tag + ".json");
  const ToolRun run =
      runTool(scratch, tag, tool("sw-display"),
              "--config '" + shippedConfig(c.config) + "' --volume " + kEngineVolume + " --tf '" +
                  kEngineTf + "' --launch local --frames " + std::to_string(c.frames) +
                  " --path rotation --pipe-size " + std::to_string(c.width) + "x" +
                  std::to_string(c.height) + " " + flags + " --png-alpha --out '" + out +
                  "' --stats '" + stats + "'",
              120);
  EXPECT_EQ(run.status, 0) << describe(run);
  std::printf("  %-24s %-34s %.1f s\n", c.config, flags.c_str(), run.seconds);
  std::vector<Image8> images;
  if (run.status != 0) return images;
  const nlohmann::json perFrame = nlohmann::json::parse(readText(stats)).at("per_frame");
  EXPECT_EQ(perFrame.size(), static_cast<size_t>(c.frames));
  for (const nlohmann::json& frame : perFrame)
    for (const nlohmann::json& p : frame.at("pipes")) {
      const std::string status = p.at("status").get<std::string>();
      EXPECT_TRUE(status == "fresh" || status == "culled")
          << tag << " frame " << frame.at("frame") << " pipe " << p.at("pipe") << ": " << status;
    }
  for (int f = 0; f < c.frames; ++f) {
    char folder[16];
    std::snprintf(folder, sizeof folder, "/f%04d/", f);
    for (const nlohmann::json& pipe : check.at("pipes"))
      images.push_back(readPng8(out + folder + pipe.at("pipe").get<std::string>() + ".png"));
  }
  return images;
}

// Names the case in test listings (the default prints the struct's bytes).
void PrintTo(const RanksCase& c, std::ostream* os) {
  *os << c.config << ", " << c.frames << " frames at " << c.width << "x" << c.height;
}

class DisplayRanks : public ::testing::TestWithParam<RanksCase> {};

TEST_P(DisplayRanks, EveryRankCountGivesTheSameImages) {
  const RanksCase& c = GetParam();
  const ScratchDir scratch;
  const nlohmann::json check = checkJson(scratch, shippedConfig(c.config));
  const size_t pipes = check.at("pipes").size();
  const std::vector<Image8> serial = runDisplay(scratch, c, check, "ranks1", "--ranks-per-pipe 1");
  ASSERT_EQ(serial.size(), pipes * static_cast<size_t>(c.frames));

  // Not vacuous: the volume is drawn, and it moves from frame to frame.
  int64_t covered = 0;
  for (const Image8& image : serial) covered += coveredPixels(image);
  EXPECT_GT(covered, 1000);
  for (size_t p = 0; p < pipes; ++p)
    if (coveredPixels(serial[p]) > 0) {
      EXPECT_FALSE(serial[p] == serial[pipes + p]) << "frames 0 and 1 of pipe " << p << " agree";
    }

  const std::vector<std::pair<std::string, std::string>> runs = {
      {"ranks2", "--ranks-per-pipe 2"},
      {"ranks3", "--ranks-per-pipe 3"},
      {"ranks3-equal", "--ranks-per-pipe 3 --partition equal"}};
  for (const auto& [tag, flags] : runs) {
    const std::vector<Image8> distributed = runDisplay(scratch, c, check, tag, flags);
    ASSERT_EQ(distributed.size(), serial.size()) << tag;
    for (size_t i = 0; i < serial.size(); ++i) {
      EXPECT_TRUE(distributed[i] == serial[i])
          << tag << ": frame " << i / pipes << ", pipe "
          << check.at("pipes").at(i % pipes).at("pipe").get<std::string>()
          << " differs from the 1-rank image";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Installations, DisplayRanks,
                         ::testing::Values(RanksCase{"desktop-stereo.toml", 3, 160, 96},
                                           RanksCase{"cave-4wall-stereo.toml", 2, 96, 96}),
                         [](const ::testing::TestParamInfo<RanksCase>& param) {
                           return std::string(param.param.config).find("cave") == 0
                                      ? std::string("cave")
                                      : std::string("desktop_stereo");
                         });

}  // namespace
}  // namespace sw::test::display
