// The shared flag module (tools/common/render_flags.h, volume_flags.h, flag_grammar.h) on its
// own, through a CLI11 app as the tools build theirs. Oracle: the grammar written at the top
// of those headers: the words each flag takes, the ranges with their open and closed ends
// (tested on both sides of each end), --tf and --tf-file exclusive, and one error text,
// "FLAG: expected WHAT, got 'VALUE'", for every bad value.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>

#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "core/error.h"
#include "test_support.h"

namespace sw::tools {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// Every flag of both modules on one app, parsed from `line`.
struct AllFlags {
  CLI::App app{"test"};
  RenderFlags render;
  VolumeFlags volume;

  explicit AllFlags(const RenderDefaults& defaults = {}) : render(defaults) {
    volume.add(app, "synthetic:fog", false);
    render.addTransferFunction(app);
    render.addQuality(app);
    render.addShading(app);
    render.addClassification(app);
    render.addLuminance(app);
    render.addThreads(app);
    render.addBackground(app);
    render.addCodec(app);
    render.addPartition(app);
  }
  void parse(const std::string& line) { app.parse(line, false); }
};

RenderChoices renderOf(const std::string& line, const RenderDefaults& defaults = {}) {
  AllFlags flags(defaults);
  flags.parse(line);
  return flags.render.resolve();
}

VolumeChoices volumeOf(const std::string& line) {
  AllFlags flags;
  flags.parse(line);
  return flags.volume.resolve();
}

// The error text resolve() gives for `line`; "" when it accepts it.
std::string errorOf(const std::string& line) {
  AllFlags flags;
  flags.parse(line);
  try {
    flags.render.resolve();
    flags.volume.resolve();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SharedFlags, DefaultsAreTheLibraries) {
  const RenderChoices r = renderOf("");
  EXPECT_EQ(r.transferFunction.text(), volume::TransferFunction::ramp().text());
  EXPECT_EQ(r.quality, 1.0);
  EXPECT_EQ(r.interpolation, compositor::Interpolation::kBilinear);
  EXPECT_EQ(r.earlyTermination, 0.99);
  EXPECT_EQ(r.opacityCorrection, compositor::OpacityCorrection::kPerRay);
  EXPECT_TRUE(r.luminance);
  EXPECT_EQ(r.threads, 0);
  EXPECT_EQ(r.background, glm::dvec3(0.0));
  EXPECT_EQ(r.codec, net::Codec::kRleWindow);
  EXPECT_EQ(r.pixelFormat, net::PixelFormat::kFloat32);
  EXPECT_EQ(r.partition, compositor::PartitionMode::kCost);
  const VolumeChoices v = volumeOf("");
  EXPECT_EQ(v.spec, "synthetic:fog");
  EXPECT_FALSE(v.memoryBudgetGiven);
  EXPECT_EQ(v.load.memoryBudgetBytes, volume::LoadOptions{}.memoryBudgetBytes);
  EXPECT_FALSE(v.load.raw.dims);
  EXPECT_FALSE(v.load.raw.type);
  EXPECT_EQ(v.load.raw.byteOrder, volume::ByteOrder::kLittle);
}

TEST(SharedFlags, ToolDefaultsApplyUntilAFlagIsGiven) {
  const RenderDefaults bench{.quality = 4.0, .threads = 1};
  EXPECT_EQ(renderOf("", bench).quality, 4.0);
  EXPECT_EQ(renderOf("", bench).threads, 1);
  EXPECT_EQ(renderOf("--quality 2 --threads 0", bench).quality, 2.0);
  EXPECT_EQ(renderOf("--quality 2 --threads 0", bench).threads, 0);
}

TEST(SharedFlags, ValuesReachTheLibraryStructs) {
  const RenderChoices r = renderOf(
      "--tf 0:0:0:0:0,1:1:1:1:1 --quality 2.5 --interp nearest --early-termination 0.5 "
      "--opacity-correction off --luminance off --threads 3 --background 0.1,0.2,0.3 "
      "--codec lz4-window --format float16 --partition equal");
  const compositor::FrameSettings frame = r.frameSettings(40, 30);
  EXPECT_EQ(frame.width, 40);
  EXPECT_EQ(frame.height, 30);
  EXPECT_EQ(frame.quality, 2.5);
  EXPECT_EQ(frame.options.interpolation, compositor::Interpolation::kNearest);
  EXPECT_EQ(frame.options.earlyTermination, 0.5f);
  EXPECT_EQ(frame.options.opacityCorrection, compositor::OpacityCorrection::kOff);
  EXPECT_FALSE(frame.options.luminance);
  EXPECT_EQ(frame.threads, 3);
  EXPECT_EQ(frame.background, glm::dvec3(0.1, 0.2, 0.3));
  const net::RenderParameters p = r.renderParameters();
  EXPECT_EQ(p.transferFunction, r.transferFunction.text());
  EXPECT_EQ(p.quality, 2.5);
  EXPECT_EQ(p.interpolation, compositor::Interpolation::kNearest);
  EXPECT_EQ(p.earlyTermination, 0.5);
  EXPECT_EQ(p.opacityCorrection, compositor::OpacityCorrection::kOff);
  EXPECT_FALSE(p.luminance);
  EXPECT_EQ(p.codec, net::Codec::kLz4Window);
  EXPECT_EQ(p.pixelFormat, net::PixelFormat::kFloat16);
  EXPECT_EQ(p.partition, compositor::PartitionMode::kEqual);
}

TEST(SharedFlags, RangesIncludeAndExcludeTheirEnds) {
  // (0, 16]
  EXPECT_EQ(renderOf("--quality 16").quality, 16.0);
  EXPECT_EQ(renderOf("--quality 0.001").quality, 0.001);
  EXPECT_THAT(errorOf("--quality 0"), HasSubstr("--quality"));
  EXPECT_THAT(errorOf("--quality 16.0001"), HasSubstr("--quality"));
  EXPECT_THAT(errorOf("--quality nan"), HasSubstr("--quality"));
  EXPECT_THAT(errorOf("--quality inf"), HasSubstr("--quality"));
  // (0, 1]
  EXPECT_EQ(renderOf("--early-termination 1").earlyTermination, 1.0);
  EXPECT_THAT(errorOf("--early-termination 0"), HasSubstr("--early-termination"));
  EXPECT_THAT(errorOf("--early-termination 1.5"), HasSubstr("--early-termination"));
  // [0, 1024]
  EXPECT_EQ(renderOf("--threads 1024").threads, 1024);
  EXPECT_THAT(errorOf("--threads 1025"), HasSubstr("--threads"));
  EXPECT_THAT(errorOf("--threads -1"), HasSubstr("--threads"));
  EXPECT_THAT(errorOf("--threads 1.5"), HasSubstr("--threads"));
  // [0, 1] per channel
  EXPECT_EQ(renderOf("--background 1,0,1").background, glm::dvec3(1.0, 0.0, 1.0));
  EXPECT_THAT(errorOf("--background 0,0,1.1"), HasSubstr("--background"));
  EXPECT_THAT(errorOf("--background 0,0"), HasSubstr("--background"));
  // (0, 1000000) GiB
  EXPECT_EQ(volumeOf("--memory-budget 0.5").load.memoryBudgetBytes, uint64_t{1} << 29);
  EXPECT_TRUE(volumeOf("--memory-budget 0.5").memoryBudgetGiven);
  EXPECT_THAT(errorOf("--memory-budget 0"), HasSubstr("--memory-budget"));
  EXPECT_THAT(errorOf("--memory-budget 1000000"), HasSubstr("--memory-budget"));
  // Raw volumes: sizes in [1, 2^31], spacings > 0, offsets >= 0.
  const VolumeChoices raw = volumeOf(
      "--raw-dims 4x5x6 --raw-type uint16 --raw-spacing 0.5,1,2 --raw-endian big "
      "--raw-offset 352");
  EXPECT_EQ(*raw.load.raw.dims, (volume::Dims{4, 5, 6}));
  EXPECT_EQ(*raw.load.raw.type, volume::SampleType::kUint16);
  EXPECT_EQ(raw.load.raw.spacing, glm::dvec3(0.5, 1.0, 2.0));
  EXPECT_EQ(raw.load.raw.byteOrder, volume::ByteOrder::kBig);
  EXPECT_EQ(raw.load.raw.headerBytes, 352u);
  EXPECT_THAT(errorOf("--raw-dims 0x5x6"), HasSubstr("--raw-dims"));
  EXPECT_THAT(errorOf("--raw-dims 4x5"), HasSubstr("--raw-dims"));
  EXPECT_THAT(errorOf("--raw-dims 4x5x2147483649"), HasSubstr("--raw-dims"));
  EXPECT_THAT(errorOf("--raw-spacing 1,0,1"), HasSubstr("--raw-spacing"));
  EXPECT_THAT(errorOf("--raw-offset -1"), HasSubstr("--raw-offset"));
}

TEST(SharedFlags, BooleansTakeOnOrOffAndChoicesTheirWords) {
  using compositor::OpacityCorrection;
  EXPECT_EQ(renderOf("--opacity-correction on").opacityCorrection, OpacityCorrection::kPerRay);
  EXPECT_EQ(renderOf("--opacity-correction ray").opacityCorrection, OpacityCorrection::kPerRay);
  EXPECT_EQ(renderOf("--opacity-correction frame").opacityCorrection, OpacityCorrection::kPerFrame);
  EXPECT_EQ(renderOf("--opacity-correction off").opacityCorrection, OpacityCorrection::kOff);
  // The protocol carries all three (protocol 4).
  EXPECT_EQ(renderOf("--opacity-correction on").renderParameters().opacityCorrection,
            OpacityCorrection::kPerRay);
  EXPECT_EQ(renderOf("--opacity-correction frame").renderParameters().opacityCorrection,
            OpacityCorrection::kPerFrame);
  // CLI11 would read these as booleans; the grammar has one pair of words.
  for (const char* word : {"true", "false", "1", "0", "yes", "ON"})
    EXPECT_THAT(errorOf(std::string("--opacity-correction ") + word),
                HasSubstr("--opacity-correction"))
        << word;
  EXPECT_TRUE(renderOf("--luminance auto").luminance);
  EXPECT_FALSE(renderOf("--luminance off").luminance);
  EXPECT_THAT(errorOf("--luminance on"), HasSubstr("--luminance"));
  EXPECT_THAT(errorOf("--interp cubic"), HasSubstr("--interp"));
  EXPECT_THAT(errorOf("--codec gzip"), HasSubstr("--codec"));
  EXPECT_THAT(errorOf("--format float64"), HasSubstr("--format"));
  EXPECT_THAT(errorOf("--partition random"), HasSubstr("--partition"));
  EXPECT_THAT(errorOf("--raw-type int7"), HasSubstr("--raw-type"));
  EXPECT_THAT(errorOf("--raw-endian middle"), HasSubstr("--raw-endian"));
  EXPECT_EQ(*volumeOf("--raw-type float").load.raw.type, volume::SampleType::kFloat32);
}

TEST(SharedFlags, ClassificationAndSliceSamples) {
  EXPECT_EQ(renderOf("").classification, compositor::Classification::kPost);
  EXPECT_EQ(renderOf("").sliceSamples, 0);
  const RenderChoices pre = renderOf("--classification preintegrated --slice-samples 64");
  EXPECT_EQ(pre.compositeOptions().classification, compositor::Classification::kPreIntegrated);
  EXPECT_EQ(pre.compositeOptions().sliceSamples, 64);
  // ... and both travel to the compositors (protocol 4).
  EXPECT_EQ(pre.renderParameters().classification, compositor::Classification::kPreIntegrated);
  EXPECT_EQ(pre.renderParameters().sliceSamples, 64);
  EXPECT_EQ(renderOf("--slice-samples auto").sliceSamples, 0);
  EXPECT_EQ(renderOf("--slice-samples 1").sliceSamples, 1);
  EXPECT_EQ(errorOf("--classification pre"),
            "--classification: expected post or preintegrated, got 'pre'");
  for (const char* bad : {"0", "65", "-1", "2.5", "many"})
    EXPECT_THAT(errorOf(std::string("--slice-samples ") + bad), StartsWith("--slice-samples: "))
        << bad;
}

TEST(SharedFlags, TfAndTfFileAreExclusive) {
  test::ScratchDir dir;
  test::writeText(dir.file("tf.txt"), "0:0:0:0:0\n1:1:0.5:0:1\n");
  const RenderChoices fromFile = renderOf("--tf-file " + dir.file("tf.txt"));
  EXPECT_EQ(fromFile.transferFunction.points().size(), 2u);
  EXPECT_EQ(fromFile.transferFunction.points()[1].g, 0.5);
  EXPECT_EQ(errorOf("--tf ramp --tf-file " + dir.file("tf.txt")),
            "--tf-file: give either --tf or --tf-file, not both");
  EXPECT_THAT(errorOf("--tf 0:1:1"), StartsWith("--tf: "));
  EXPECT_THAT(errorOf("--tf-file " + dir.file("none.txt")), HasSubstr("none.txt"));
}

TEST(SharedFlags, OneErrorTextNamesTheFlagAndQuotesTheValue) {
  EXPECT_EQ(errorOf("--quality 17"),
            "--quality: expected intermediate pixels per voxel in (0, 16], got '17'");
  // A value that is not a number at all reads the same.
  EXPECT_EQ(errorOf("--quality abc"),
            "--quality: expected intermediate pixels per voxel in (0, 16], got 'abc'");
  EXPECT_EQ(errorOf("--early-termination 2"),
            "--early-termination: expected an opacity in (0, 1], got '2'");
  EXPECT_EQ(errorOf("--opacity-correction true"),
            "--opacity-correction: expected off, frame, ray or on, got 'true'");
  EXPECT_EQ(errorOf("--luminance on"), "--luminance: expected auto or off, got 'on'");
  EXPECT_EQ(errorOf("--interp cubic"), "--interp: expected nearest or bilinear, got 'cubic'");
  EXPECT_EQ(errorOf("--threads -2"),
            "--threads: expected a thread count in [0, 1024] (0: all cores), got '-2'");
  EXPECT_EQ(errorOf("--background 2,0,0"),
            "--background: expected R,G,B with each channel in [0, 1], got '2,0,0'");
  EXPECT_EQ(errorOf("--codec gzip"),
            "--codec: expected raw, rle-image, rle-window, lz4-window or zstd-window, got 'gzip'");
  EXPECT_EQ(errorOf("--memory-budget -1"),
            "--memory-budget: expected a number of GiB in (0, 1000000), got '-1'");
  EXPECT_EQ(errorOf("--raw-type int7"),
            "--raw-type: expected uint8, uint16 or float32, got 'int7'");
}

TEST(SharedFlags, GrammarPrimitives) {
  const Interval halfOpen{0.0, 16.0, true, false};
  EXPECT_EQ(halfOpen.text(), "(0, 16]");
  EXPECT_FALSE(halfOpen.contains(0.0));
  EXPECT_TRUE(halfOpen.contains(16.0));
  EXPECT_EQ((Interval{0.25, 1e6, false, true}).text(), "[0.25, 1000000)");
  EXPECT_EQ(integerIn("7", "--n", "a count", 1, 9), 7);
  EXPECT_EQ(oneOf("b", "--w", {"a", "b", "c"}), 1u);
  try {
    oneOf("d", "--w", {"a", "b", "c"});
    FAIL() << "accepted d";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--w: expected a, b or c, got 'd'");
  }
  EXPECT_EQ(parsePartition("equal", "--partition"), compositor::PartitionMode::kEqual);
  EXPECT_STREQ(interpolationName(compositor::Interpolation::kNearest), "nearest");
}

}  // namespace
}  // namespace sw::tools
