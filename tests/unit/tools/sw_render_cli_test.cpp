// sw-render and sw-compare as a user meets them: every bad input is one line on stderr, a
// non-zero exit and no output file; good input writes the PNG and the stats JSON with the
// fields docs/rendering-contract.md requires.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/image_io.h"
#include "test_support.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

const std::string kRender = std::string(SW_TOOLS_DIR) + "/sw-render/sw-render";
const std::string kCompare = std::string(SW_TOOLS_DIR) + "/sw-compare/sw-compare";

int lineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(SwRenderCli, RendersASyntheticVolumeAndWritesStats) {
  test::ScratchDir dir;
  const auto r = test::runCommand(kRender +
                                  " --volume synthetic:sphere:20x20x20 --renderer raycast"
                                  " --size 40x30 --eye 0.4,0.3,2 --out " +
                                  dir.file("a.png") + " --out-float " + dir.file("a.pfm") +
                                  " --stats " + dir.file("s.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const Image image = readPng(dir.file("a.png"));
  EXPECT_EQ(image.width(), 40);
  EXPECT_EQ(image.height(), 30);
  EXPECT_TRUE(std::filesystem::exists(dir.file("a.pfm")));
  const auto stats = nlohmann::json::parse(test::readBytes(dir.file("s.json")));
  EXPECT_EQ(stats["renderer"], "raycast");
  EXPECT_EQ(stats["projection"], "perspective");
  EXPECT_TRUE(stats.contains("principal_axis"));
  EXPECT_TRUE(stats.contains("intermediate_image"));
  EXPECT_GT(stats["samples_composited"].get<int64_t>(), 0);
  for (const char* stage : {"load", "setup", "render", "write"})
    EXPECT_TRUE(stats["times_ms"].contains(stage)) << stage;
  EXPECT_EQ(stats["volume"]["dims"], nlohmann::json({20, 20, 20}));
}

TEST(SwRenderCli, ShearWarpIsTheDefaultAndReportsItsStages) {
  test::ScratchDir dir;
  const auto r = test::runCommand(kRender +
                                  " --volume synthetic:sphere:20x20x20 --size 40x30 --eye 0.4,0.3,2"
                                  " --out " +
                                  dir.file("a.png") + " --stats " + dir.file("s.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto stats = nlohmann::json::parse(test::readBytes(dir.file("s.json")));
  EXPECT_EQ(stats["renderer"], "shearwarp");
  EXPECT_TRUE(stats["principal_axis"].is_string());
  for (const char* key : {"width", "height", "texture", "window"})
    EXPECT_TRUE(stats["intermediate_image"].contains(key)) << key;
  EXPECT_GT(stats["samples_composited"].get<int64_t>(), 0);
  EXPECT_TRUE(stats.contains("samples_skipped_rle"));
  EXPECT_TRUE(stats.contains("samples_skipped_opaque"));
  EXPECT_GT(stats["times_ms"]["setup"].get<double>(), 0.0);
  EXPECT_GT(stats["classified_memory_bytes"].get<int64_t>(), 0);
  // The cost model's counters (docs/performance.md): every sample is a visited pixel-slice,
  // and the default ramp TF is grey, so classification reads one colour channel; the table
  // is sized to the sample type (classified_volume.h).
  EXPECT_GE(stats["pixel_slices_visited"].get<int64_t>(),
            stats["samples_composited"].get<int64_t>());
  EXPECT_GT(stats["runs_visited"].get<int64_t>(), 0);
  EXPECT_GT(stats["slice_rows"].get<int64_t>(), 0);
  EXPECT_GT(stats["classified_bytes_read"].get<int64_t>(), 0);
  EXPECT_GT(stats["warped_pixels"].get<int64_t>(), 0);
  EXPECT_LE(stats["samples_by_simd_kernel"].get<int64_t>(),
            stats["samples_composited"].get<int64_t>());
  EXPECT_EQ(stats["classified_colour_channels"], 1);
  // A grey TF composites luminance and opacity (docs/performance.md, "the luminance path").
  EXPECT_EQ(stats["intermediate_layout"], "luminance-alpha");
  EXPECT_EQ(stats["intermediate_tint"], nlohmann::json::array({1.0, 1.0, 1.0}));
  EXPECT_EQ(stats["transfer_function_table_entries"],
            stats["volume"]["type"] == "uint8" ? 4081 : 65535);
  // Black to orange is one hue: luminance-alpha with the hue as the tint; --luminance off
  // keeps RGBA; a second hue needs all three channels.
  // One small sphere view with the given flags; its --stats JSON.
  const auto sphereStats = [&](const std::string& tag, const std::string& flags) {
    const auto run = test::runCommand(kRender +
                                      " --volume synthetic:sphere:20x20x20 --size 40x30"
                                      " --eye 0.4,0.3,2 " +
                                      flags + " --out " + dir.file(tag + ".png") + " --stats " +
                                      dir.file(tag + ".json"));
    EXPECT_EQ(run.status, 0) << run.output;
    return nlohmann::json::parse(test::readBytes(dir.file(tag + ".json")));
  };
  const nlohmann::json hueStats = sphereStats("h", "--tf 0:0:0:0:0,1:1:0.5:0:1");
  EXPECT_EQ(hueStats["classified_colour_channels"], 1);
  EXPECT_EQ(hueStats["intermediate_layout"], "luminance-alpha");
  EXPECT_EQ(hueStats["intermediate_tint"], nlohmann::json::array({1.0, 0.5, 0.0}));
  const nlohmann::json rgbaStats = sphereStats("r", "--tf 0:0:0:0:0,1:1:0.5:0:1 --luminance off");
  EXPECT_EQ(rgbaStats["intermediate_layout"], "rgba");
  // In RGBA the kernel gathers all three colour channels of a hue that is not grey.
  EXPECT_EQ(rgbaStats["classified_colour_channels"], 3);
  const nlohmann::json colouredStats = sphereStats("c", "--tf 0:0:0:0:0,0.5:0:0:1:0.5,1:1:0.5:0:1");
  EXPECT_EQ(colouredStats["classified_colour_channels"], 3);
  EXPECT_EQ(colouredStats["intermediate_layout"], "rgba");
  const auto bad = test::runCommand(
      kRender + " --volume synthetic:sphere:20x20x20 --luminance maybe --out " + dir.file("b.png"));
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--luminance"), std::string::npos) << bad.output;
  // From inside the volume the view splits into pyramids, one axis each.
  const auto inside = test::runCommand(kRender +
                                       " --volume synthetic:sphere:20x20x20 --size 40x30"
                                       " --eye 0.05,0.02,0.1 --fovy 120 --out " +
                                       dir.file("b.png") + " --stats " + dir.file("t.json"));
  ASSERT_EQ(inside.status, 0) << inside.output;
  const auto split = nlohmann::json::parse(test::readBytes(dir.file("t.json")));
  EXPECT_TRUE(split["pyramid_split"].get<bool>());
  EXPECT_GE(split["principal_axis"].size(), 2u);
}

TEST(SwRenderCli, EveryBadArgumentIsOneLineAndNoOutput) {
  test::ScratchDir dir;
  test::writeBytes(dir.file("short.den"), std::vector<uint8_t>(30, 0));
  const std::string out = dir.file("never.png");
  const std::string base = kRender + " --out " + out + " ";
  const struct {
    std::string args;
    std::string says;
  } cases[] = {
      {"--volume /no/such/file.nrrd", "no such file"},
      {"--volume synthetic:teapot", "teapot"},
      {"--volume " + dir.file("short.den"), "short.den"},
      {"--volume synthetic:fog:8x8x8 --size 0x5", "--size"},
      {"--volume synthetic:fog:8x8x8 --eye 1,2", "--eye"},
      {"--volume synthetic:fog:8x8x8 --tf 0:1:1", "--tf"},
      {"--volume synthetic:fog:8x8x8 --renderer foo", "--renderer"},
      {"--volume synthetic:fog:8x8x8 --fovy 190", "--fovy"},
      {"--volume synthetic:fog:8x8x8 --ortho -1", "--ortho"},
      {"--volume synthetic:fog:8x8x8 --screen 0,0,0:1,0,0:2,0,0", "--screen"},
      {"--volume synthetic:fog:8x8x8 --center 0,0,2.8", "--center"},
      {"--volume synthetic:fog:8x8x8 --threads -2", "--threads"},
      {"--volume synthetic:fog:8x8x8 --tf-file /no/tf.txt", "/no/tf.txt"},
      {"--volume synthetic:fog:8x8x8 --raw-type int7", "--raw-type"},
      {"--volume synthetic:fog:8x8x8 --stats /no/folder/s.json", "/no/folder"},
      {"--volume synthetic:fog:4096x4096x4096 --memory-budget 1", "memory budget"},
      {"--volume synthetic:fog:8x8x8 --bogus", "bogus"},
      {"--volume synthetic:fog:8x8x8 --quality 0", "--quality"},
      {"--volume synthetic:fog:8x8x8 --interp cubic", "--interp"},
      {"--volume synthetic:fog:8x8x8 --early-termination 1.5", "--early-termination"},
      {"--volume synthetic:fog:8x8x8 --opacity-correction maybe", "--opacity-correction"},
      {"--volume synthetic:fog:8x8x8 --format half", "--format"},
  };
  for (const auto& c : cases) {
    const auto r = test::runCommand(base + c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_LT(r.status, 128) << "crashed: " << c.args;
    EXPECT_EQ(lineCount(r.output), 1) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.says)) << c.args;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  // And no temporary files were left behind either.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "short.den");
}

// The float RGB of a PFM that sw-render wrote (core/image_io.cpp: "PF", width height, -1.0,
// then little-endian floats, bottom row first).
std::vector<float> readPfmFloats(const std::string& path) {
  const std::vector<uint8_t> bytes = test::readBytes(path);
  size_t pos = 0;
  for (int lines = 0; lines < 3 && pos < bytes.size(); ++pos)
    if (bytes[pos] == '\n') ++lines;
  std::vector<float> floats((bytes.size() - pos) / 4);
  std::memcpy(floats.data(), bytes.data() + pos, floats.size() * 4);
  return floats;
}

// --format float16 shows what a display receiving half-precision pixels shows: against the
// float32 image of the same view every channel moves by at most the half rounding of the
// intermediate pixels (relative 2^-11 of values <= 1, carried through the warp's convex
// weights and compositing: 2^-11 plus float slack), and some channel moves at all; the stats
// name the format.
TEST(SwRenderCli, Float16FormatRoundsTheIntermediateImagesAsTheWireWould) {
  test::ScratchDir dir;
  const std::string base = kRender +
                           " --volume synthetic:marschner-lobb:24x24x24 --size 48x40"
                           " --eye 0.5,0.4,2.2 --threads 1 --out ";
  for (const char* format : {"float32", "float16"}) {
    const auto r =
        test::runCommand(base + dir.file(std::string(format) + ".png") + " --format " + format +
                         " --out-float " + dir.file(std::string(format) + ".pfm") + " --stats " +
                         dir.file(std::string(format) + ".json"));
    ASSERT_EQ(r.status, 0) << r.output;
    const auto stats =
        nlohmann::json::parse(test::readBytes(dir.file(std::string(format) + ".json")));
    EXPECT_EQ(stats["format"], format);
  }
  const std::vector<float> exact = readPfmFloats(dir.file("float32.pfm"));
  const std::vector<float> half = readPfmFloats(dir.file("float16.pfm"));
  ASSERT_EQ(exact.size(), 48u * 40u * 3u);
  ASSERT_EQ(half.size(), exact.size());
  float largest = 0.0f;
  for (size_t i = 0; i < exact.size(); ++i)
    largest = std::max(largest, std::abs(half[i] - exact[i]));
  EXPECT_GT(largest, 0.0f);
  EXPECT_LE(largest, 1.0f / 2048.0f + 1e-6f);
}

TEST(SwRenderCli, MissingOutputFolderFailsBeforeRendering) {
  const auto r =
      test::runCommand(kRender + " --volume synthetic:fog:8x8x8 --out /no/such/dir/x.png");
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.output, HasSubstr("/no/such/dir"));
}

TEST(SwRenderCli, HelpExitsZero) {
  const auto r = test::runCommand(kRender + " --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.output, HasSubstr("--screen"));
}

TEST(SwCompareCli, ReportsMetricsAndChecksBounds) {
  test::ScratchDir dir;
  const std::string a = dir.file("a.png"), b = dir.file("b.png");
  ASSERT_EQ(
      test::runCommand(kRender + " --volume synthetic:sphere:16x16x16 --size 24x24 --out " + a)
          .status,
      0);
  ASSERT_EQ(
      test::runCommand(
          kRender + " --volume synthetic:sphere:16x16x16 --size 24x24 --eye 0.2,0,2.8 --out " + b)
          .status,
      0);
  const auto same = test::runCommand(kCompare + " " + a + " " + a);
  ASSERT_EQ(same.status, 0) << same.output;
  const auto json = nlohmann::json::parse(same.output);
  EXPECT_TRUE(json["psnr"].is_null()) << "identical images have infinite PSNR";
  EXPECT_EQ(json["ssim"].get<double>(), 1.0);
  const auto different = test::runCommand(kCompare + " " + a + " " + b + " --min-psnr 200");
  EXPECT_EQ(different.status, 3) << different.output;
  const auto missing = test::runCommand(kCompare + " " + a + " " + dir.file("none.png"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_THAT(missing.output, HasSubstr("none.png"));
}

}  // namespace
}  // namespace sw
