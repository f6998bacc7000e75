// sw-volume as a user meets it. Oracles: `info` against the same volume loaded here and
// summarised by this test's own code (a sort, a count); `convert` against the input loaded
// here, sample for sample, read back by the NRRD reader (VTK's reader checks the same files
// independently: tests/formats); every bad input is one line, exit 1 and no output file.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.h"
#include "volume/formats.h"
#include "volume/volume_loader.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

const std::string kVolumeTool = "timeout 120 " + std::string(SW_TOOLS_DIR) + "/sw-volume/sw-volume";

volume::LoadOptions quiet() {
  volume::LoadOptions options;
  options.progress = false;
  return options;
}

int lineCount(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

nlohmann::json infoJson(const std::string& args) {
  const auto r = test::runCommand(kVolumeTool + " info " + args + " --json 2>&1");
  EXPECT_EQ(r.status, 0) << r.output;
  return r.status == 0 ? nlohmann::json::parse(r.output) : nlohmann::json();
}

// Values in load order, as doubles.
std::vector<double> valuesOf(const volume::Volume& v) {
  std::vector<double> out;
  for (int64_t i = 0; i < v.voxelCount(); ++i) {
    switch (v.type()) {
      case volume::SampleType::kUint8:
        out.push_back(v.samples<uint8_t>()[i]);
        break;
      case volume::SampleType::kUint16:
        out.push_back(v.samples<uint16_t>()[i]);
        break;
      case volume::SampleType::kFloat32:
        out.push_back(static_cast<double>(v.samples<float>()[i]));
        break;
    }
  }
  return out;
}

TEST(SwVolumeCli, InfoMatchesTheVolumeSummarisedIndependently) {
  const std::string spec = "synthetic:engine:24x20x16";
  const nlohmann::json info = infoJson(spec);
  const volume::Volume volume = volume::loadVolume(spec, quiet());
  std::vector<double> sorted = valuesOf(volume);
  std::sort(sorted.begin(), sorted.end());
  const auto n = static_cast<double>(sorted.size());
  const auto at = [&](double p) { return sorted[static_cast<size_t>(std::ceil(p * n)) - 1]; };
  EXPECT_EQ(info["dims"], nlohmann::json({24, 20, 16}));
  EXPECT_EQ(info["type"], volume::sampleTypeName(volume.type()));
  EXPECT_EQ(info["timepoints"], 1);
  EXPECT_EQ(info["orientation"], "voxel axes");
  EXPECT_EQ(info["range"], nlohmann::json({sorted.front(), sorted.back()}));
  EXPECT_EQ(info["percentiles"]["1"], at(0.01));
  EXPECT_EQ(info["percentiles"]["50"], at(0.5));
  EXPECT_EQ(info["percentiles"]["99"], at(0.99));
  int64_t histogramTotal = 0;
  for (const auto& count : info["histogram"]) histogramTotal += count.get<int64_t>();
  EXPECT_EQ(histogramTotal, volume.voxelCount());
  EXPECT_EQ(info["histogram"].size(), 16u);
  // Loaded: samples times their width. Classified: each axis holds a 16-bit table index per
  // sample (classified_volume.h) plus its runs, so at least 2 bytes per sample per axis.
  EXPECT_EQ(info["memory"]["loaded_bytes"].get<uint64_t>(), volume.byteSize());
  for (const auto& axis : info["memory"]["classified_bytes_per_axis"])
    EXPECT_GE(axis.get<uint64_t>(), 2u * static_cast<uint64_t>(volume.voxelCount()));
  EXPECT_GT(info["memory"]["classified_bytes"].get<uint64_t>(),
            6u * static_cast<uint64_t>(volume.voxelCount()));
}

TEST(SwVolumeCli, InfoTextNamesEveryPart) {
  const auto r = test::runCommand(kVolumeTool + " info synthetic:sphere:8x8x8 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* part :
       {"dimensions: 8x8x8 (512 samples)", "spacing: 1 1 1", "timepoints: 1",
        "orientation: voxel axes", "voxel to RAS: none", "range: ", "percentiles: 1% ",
        "histogram (16 bins", "memory: ", "classified for the TF '0:0:0:0:0,1:1:1:1:1'"})
    EXPECT_THAT(r.output, HasSubstr(part));
}

// The MNI template ch2 (mricron-data): its sform (code 4, MNI 152) is the identity with origin
// -90, -125, -71 mm, as the template defines it. Oracle: those numbers; with --orientation
// header the volume is reordered to world x = left (file x flipped), y = superior (file z),
// z = anterior (file y), so its dims become 181x181x217 and its map's codes LSA.
TEST(SwVolumeCli, InfoShowsCh2sVoxelToRasMapAndItsReordering) {
  const std::string path = SW_CH2_NII;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << "install mricron-data";
  const nlohmann::json voxel = infoJson("'" + path + "'");
  EXPECT_EQ(voxel["ras_from_voxel"]["axis_codes"], "RAS");
  EXPECT_EQ(voxel["ras_from_voxel"]["origin_mm"], nlohmann::json({-90.0, -125.0, -71.0}));
  EXPECT_EQ(voxel["ras_from_voxel"]["mirrored"], false);
  const nlohmann::json header = infoJson("'" + path + "' --orientation header");
  EXPECT_EQ(header["dims"], nlohmann::json({181, 181, 217}));
  EXPECT_EQ(header["ras_from_voxel"]["axis_codes"], "LSA");
  // Reordered voxel (0, 0, 0) is file voxel (180, 0, 0): RAS x 180 - 90 = 90.
  EXPECT_EQ(header["ras_from_voxel"]["origin_mm"], nlohmann::json({90.0, -125.0, -71.0}));
  EXPECT_THAT(header["orientation"].get<std::string>(), HasSubstr("applied: --orientation header"));
  EXPECT_EQ(infoJson("synthetic:sphere:8x8x8")["ras_from_voxel"], nullptr);
}

// A NIfTI-1 series of three 2x2x2 uint8 volumes, sample i of volume t being 10 t + i.
std::string writeSeries(const test::ScratchDir& dir) {
  std::vector<uint8_t> b(352, 0);
  const auto put16 = [&](size_t offset, int value) {
    b[offset] = static_cast<uint8_t>(value & 0xff);
    b[offset + 1] = static_cast<uint8_t>(value >> 8);
  };
  put16(0, 348);
  const int dim[8] = {4, 2, 2, 2, 3, 1, 1, 1};
  for (size_t i = 0; i < 8; ++i) put16(40 + 2 * i, dim[i]);
  put16(70, 2);
  put16(72, 8);
  const float one = 1.0f, offset = 352.0f;
  for (size_t i = 0; i < 4; ++i) std::memcpy(b.data() + 76 + 4 * i, &one, 4);
  std::memcpy(b.data() + 108, &offset, 4);
  std::memcpy(b.data() + 344, "n+1", 4);
  for (int t = 0; t < 3; ++t)
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(10 * t + i));
  const std::string path = dir.file("series.nii");
  test::writeBytes(path, b);
  return path;
}

TEST(SwVolumeCli, TimepointPicksOneVolumeAndOutOfRangeIsOneLine) {
  test::ScratchDir dir;
  const std::string path = writeSeries(dir);
  const nlohmann::json info = infoJson(path + " --timepoint 2");
  EXPECT_EQ(info["timepoints"], 3);
  EXPECT_EQ(info["timepoint"], 2);
  EXPECT_EQ(info["range"], nlohmann::json({20.0, 27.0}));
  const auto past = test::runCommand(kVolumeTool + " info " + path + " --timepoint 3 2>&1");
  EXPECT_EQ(past.status, 1);
  EXPECT_EQ(lineCount(past.output), 1) << past.output;
  EXPECT_THAT(past.output, HasSubstr("sw-volume: " + path +
                                     ": --timepoint 3 is out of range: "
                                     "the volume has 3 timepoints (0 to 2)"));
  const auto negative = test::runCommand(kVolumeTool + " info " + path + " --timepoint -1 2>&1");
  EXPECT_EQ(negative.status, 1);
  EXPECT_THAT(negative.output,
              HasSubstr("sw-volume: --timepoint: expected a timepoint index >= 0, got '-1'"));
  // convert takes the same flag: the NRRD holds that one volume.
  const auto r = test::runCommand(kVolumeTool + " convert " + path + " " + dir.file("t1.nrrd") +
                                  " --timepoint 1 2>&1");
  ASSERT_EQ(r.status, 0) << r.output;
  const volume::Volume one = volume::readNrrd(dir.file("t1.nrrd"), quiet());
  for (int64_t i = 0; i < 8; ++i) EXPECT_EQ(one.samples<uint8_t>()[i], 10 + i);
}

TEST(SwVolumeCli, ConvertWritesEverySampleAndTheSpacing) {
  test::ScratchDir dir;
  for (const std::string spec : {"synthetic:engine:20x16x12", "synthetic:marschner-lobb:9x9x9",
                                 "synthetic:shepp-logan:10x12x8"}) {
    for (const std::string out : {"v.nrrd", "v.nhdr"}) {
      const auto r = test::runCommand(kVolumeTool + " convert " + spec + " " + dir.file(out) +
                                      " --encoding gzip 2>&1");
      ASSERT_EQ(r.status, 0) << r.output;
      const volume::Volume back = volume::readNrrd(dir.file(out), quiet());
      const volume::Volume expected = volume::loadVolume(spec, quiet());
      ASSERT_EQ(back.type(), expected.type()) << spec;
      ASSERT_EQ(back.dims(), expected.dims()) << spec;
      EXPECT_EQ(back.spacing(), expected.spacing()) << spec;
      EXPECT_EQ(std::memcmp(back.data(), expected.data(), expected.byteSize()), 0) << spec;
    }
  }
}

TEST(SwVolumeCli, BadInputIsOneLineAndNoFile) {
  test::ScratchDir dir;
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"convert synthetic:fog:4x4x4 " + dir.file("out.png"),
            "must be named .nrrd (attached) or .nhdr"},
           {"convert synthetic:fog:4x4x4 " + dir.file("no/such/folder/out.nrrd"), "out.nrrd"},
           {"convert synthetic:fog:4x4x4 " + dir.file("out.nrrd") + " --encoding bzip2",
            "--encoding: expected raw or gzip, got 'bzip2'"},
           {"convert " + dir.file("missing.mha") + " " + dir.file("out.nrrd"), "no such file"},
           {"info synthetic:nothing", "nothing"},
           {"info synthetic:fog:4x4x4 --tf 2:1:1:1:1", "--tf"},
           {"frobnicate", "A subcommand is required"},
       }) {
    const auto r = test::runCommand(kVolumeTool + " " + c.args + " 2>&1");
    EXPECT_EQ(r.status, 1) << c.args;
    EXPECT_EQ(lineCount(r.output), 1) << r.output;
    EXPECT_THAT(r.output, HasSubstr("sw-volume: ")) << c.args;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.file(""))) << "a file was left behind";
}

}  // namespace
}  // namespace sw
