// `sw-bench trade --quick` as a user meets it: the JSON has exactly the shape
// docs/speed-vs-accuracy.md gives, every error number is finite, and the two settings, the
// default and luminance off, score the same: for a grey TF (ramp) the luminance path draws
// the image the RGBA path draws, bit for bit (docs/performance.md), so any difference would
// be the sweep's own bookkeeping (a knob applied to the wrong setting, frames mixed up). Bad
// flags are one line and exit 1. Each run is bounded by timeout(1): a quick run takes about a
// second here.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "test_support.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

const std::string kBench = std::string(SW_TOOLS_DIR) + "/sw-bench/sw-bench";

test::CommandResult trade(const std::string& args) {
  return test::runCommand("timeout 120 " + kBench + " trade " + args);
}

TEST(SwBenchTradeCli, QuickRunWritesTheSettingsAndTheirFront) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  test::ScratchDir dir;
  const auto r = trade("--quick --json " + dir.file("t.json") + " --markdown " + dir.file("t.md"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(test::readBytes(dir.file("t.json")));
  ASSERT_EQ(j.size(), 2u);
  const nlohmann::json& settings = j.at("settings");
  ASSERT_EQ(settings.size(), 2u);
  const std::set<std::string> keys = {"volume", "view",        "knobs", "frame_ms",
                                      "psnr",   "psnr_masked", "ssim",  "popping"};
  for (const nlohmann::json& s : settings) {
    std::set<std::string> seen;
    for (const auto& item : s.items()) seen.insert(item.key());
    EXPECT_EQ(seen, keys);
    EXPECT_EQ(s.at("view"), "far");
    EXPECT_EQ(s.at("knobs").at("renderer"), "shearwarp");
    EXPECT_GT(s.at("frame_ms").get<double>(), 0.0);
    for (const char* metric : {"psnr", "psnr_masked", "ssim", "popping"})
      EXPECT_TRUE(std::isfinite(s.at(metric).get<double>())) << metric;
    EXPECT_GT(s.at("psnr").get<double>(), 15.0);  // the picture, not noise
    EXPECT_LE(s.at("ssim").get<double>(), 1.0);
  }
  EXPECT_EQ(settings[0].at("knobs").at("luminance"), "auto");
  EXPECT_EQ(settings[1].at("knobs").at("luminance"), "off");
  for (const char* metric : {"psnr", "psnr_masked", "ssim", "popping"})
    EXPECT_EQ(settings[0].at(metric), settings[1].at(metric)) << metric;
  const nlohmann::json& pareto = j.at("pareto");
  ASSERT_FALSE(pareto.empty());
  for (const nlohmann::json& index : pareto) EXPECT_LT(index.get<size_t>(), settings.size());
  const std::string md(reinterpret_cast<const char*>(test::readBytes(dir.file("t.md")).data()),
                       test::readBytes(dir.file("t.md")).size());
  EXPECT_THAT(md, HasSubstr("| default |"));
  EXPECT_THAT(md, HasSubstr("| luminance=off |"));
}

TEST(SwBenchTradeCli, BadFlagsAreOneLineAndExitOne) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  for (const auto& [args, message] :
       {std::pair<std::string, std::string>{"--frames 1", "--frames"},
        {"--repeats 0", "--repeats"},
        {"--views far,sideways", "--views: no view 'sideways'"},
        {"--volume synthetic:nothing", "nothing"},
        // 740 float images of 4096^2: 185 GiB, over half of any budget (at most 64 GiB).
        {"--size 4096x4096 --frames 360", "more than half the memory budget"}}) {
    const auto r = trade(args + " --volume synthetic:engine:16x16x8");
    EXPECT_EQ(r.status, 1) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
  }
}

}  // namespace
}  // namespace sw
