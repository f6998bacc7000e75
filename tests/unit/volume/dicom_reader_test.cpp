// The DICOM reader through its entry points (describeVolume, loadVolume, streamSamples), on
// series written here byte by byte (dicom_part10_writer.h). Oracle: the samples are a closed
// form of (i, j, k) with k the position order, written in a file order that differs from it;
// the python test (tests/formats/dicom_series_test.py) checks the same against pydicom.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "dicom_part10_writer.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume/volume_loader.h"
#include "volume/volume_stream.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using sw::test::errorOf;
using sw::test::ScratchDir;
using sw::test::writeBytes;
using ::testing::HasSubstr;

// Large enough that one file is well under the budget that refuses the volume (three slices).
constexpr int kColumns = 40, kRows = 30, kSlices = 3;
constexpr double kSliceSpacing = 2.5;

// Stored value of voxel (i, j, k), k counted along the normal.
uint16_t sampleAt(int i, int j, int k) {
  return static_cast<uint16_t>(1000 + 100 * k + 10 * j + i);
}

struct SliceOptions {
  std::string series = "1.2.3.100";
  std::string slope, intercept;  // written when not empty
  size_t pixelCount = kColumns * kRows;
};

std::vector<uint8_t> sliceFile(int k, const SliceOptions& o) {
  test::DicomPart10Writer w;
  w.text(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2");
  w.text(0x0008, 0x0018, "UI", "1.2.3.4.5.6." + std::to_string(k));
  w.text(0x0008, 0x0060, "CS", "CT");
  w.text(0x0020, 0x000d, "UI", "1.2.3.99");
  w.text(0x0020, 0x000e, "UI", o.series);
  w.text(0x0020, 0x0013, "IS", std::to_string(k + 1));
  // Positions descend along z while k ascends: the normal of this orientation is -z.
  w.text(0x0020, 0x0032, "DS", "-10\\20\\" + std::to_string(30.0 - kSliceSpacing * k));
  w.text(0x0020, 0x0037, "DS", "1\\0\\0\\0\\-1\\0");
  w.us(0x0028, 0x0002, 1);
  w.text(0x0028, 0x0004, "CS", "MONOCHROME2");
  w.us(0x0028, 0x0010, kRows);
  w.us(0x0028, 0x0011, kColumns);
  w.text(0x0028, 0x0030, "DS", "0.5\\0.75");
  w.us(0x0028, 0x0100, 16);
  w.us(0x0028, 0x0101, 16);
  w.us(0x0028, 0x0102, 15);
  w.us(0x0028, 0x0103, 0);
  if (!o.slope.empty()) {
    w.text(0x0028, 0x1052, "DS", o.intercept);
    w.text(0x0028, 0x1053, "DS", o.slope);
  }
  std::vector<uint16_t> pixels;
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i) pixels.push_back(sampleAt(i, j, k));
  pixels.resize(o.pixelCount);
  w.pixels(pixels);
  return w.bytes();
}

// Slice k as file "s<2-k>" in `folder`: names run against the position order.
void writeSeries(const std::string& folder, const SliceOptions& o = {}) {
  for (int k = 0; k < kSlices; ++k)
    writeBytes(folder + "/s" + std::to_string(kSlices - 1 - k), sliceFile(k, o));
}

TEST(DicomReader, LoadsTheSeriesInPositionOrder) {
  ScratchDir dir;
  writeSeries(dir.path());
  const Volume v = loadVolume(dir.path(), quiet());
  EXPECT_EQ(v.info.format, "dicom");
  ASSERT_EQ(v.type(), SampleType::kUint16);
  ASSERT_EQ(v.dims(), (Dims{kColumns, kRows, kSlices}));
  // Pixel Spacing is (rows, columns): x 0.75, y 0.5.
  EXPECT_EQ(v.spacing(), glm::dvec3(0.75, 0.5, kSliceSpacing));
  for (int k = 0; k < kSlices; ++k)
    for (int j = 0; j < kRows; ++j)
      for (int i = 0; i < kColumns; ++i)
        ASSERT_EQ(v.samples<uint16_t>()[v.index(i, j, k)], sampleAt(i, j, k)) << i << j << k;
}

TEST(DicomReader, StreamingGivesTheLoadedSamplesInAnyChunking) {
  ScratchDir dir;
  SliceOptions rescaled;
  rescaled.slope = "0.5";
  rescaled.intercept = "-3";
  writeSeries(dir.path(), rescaled);
  const Volume loaded = loadVolume(dir.path(), quiet());
  ASSERT_EQ(loaded.type(), SampleType::kFloat32);
  // 0.5 * x - 3 is exact in float32 for these x.
  EXPECT_EQ(loaded.samples<float>()[loaded.index(2, 1, 2)], 0.5f * sampleAt(2, 1, 2) - 3.0f);
  const VolumeDescription description = describeVolume(dir.path() + "/s0", quiet());
  for (const size_t chunk : {size_t{1}, size_t{7}, size_t{100000}}) {
    std::vector<unsigned char> streamed;
    streamSamples(description, quiet(), chunk, [&](const void* data, size_t bytes) {
      const auto* p = static_cast<const unsigned char*>(data);
      streamed.insert(streamed.end(), p, p + bytes);
    });
    ASSERT_EQ(streamed.size(), loaded.byteSize()) << "chunk " << chunk;
    EXPECT_EQ(std::memcmp(streamed.data(), loaded.data(), streamed.size()), 0) << "chunk " << chunk;
  }
}

TEST(DicomReader, OverBudgetIsRefusedBeforeAnySampleIsDecoded) {
  ScratchDir dir;
  writeSeries(dir.path());
  LoadOptions tight = quiet();
  tight.memoryBudgetBytes = kColumns * kRows * kSlices * 2 - 1;
  EXPECT_THAT(errorOf([&] { describeVolume(dir.path(), tight); }),
              HasSubstr("more than the memory budget"));
}

TEST(DicomReader, ShortPixelDataNamesTheFile) {
  ScratchDir dir;
  writeSeries(dir.path());
  SliceOptions shortPixels;
  shortPixels.pixelCount = kColumns * kRows - 2;
  writeBytes(dir.path() + "/s1", sliceFile(1, shortPixels));
  // GDCM alone would decode it as a zero-filled image (the reader checks the length).
  EXPECT_EQ(errorOf([&] { loadVolume(dir.path(), quiet()); }),
            dir.path() +
                "/s1: truncated pixel data: the file holds 2396 bytes of it, the image "
                "needs 2400");
}

TEST(DicomReader, FolderWithoutImagesIsOneError) {
  ScratchDir dir;
  sw::test::writeText(dir.file("README"), "not a slice\n");
  EXPECT_EQ(errorOf([&] { loadVolume(dir.path(), quiet()); }),
            dir.path() + ": no DICOM images in the folder");
}

TEST(DicomReader, MissingPositionIsOneError) {
  ScratchDir dir;
  writeSeries(dir.path());
  std::vector<uint8_t> broken = sliceFile(0, {});
  // Retag Image Position (Patient) (0020,0032) as (0020,0030), a retired tag nothing reads.
  const uint8_t tag[] = {0x20, 0x00, 0x32, 0x00};
  auto at = std::search(broken.begin(), broken.end(), std::begin(tag), std::end(tag));
  ASSERT_NE(at, broken.end());
  at[2] = 0x30;
  writeBytes(dir.path() + "/s2", broken);
  EXPECT_EQ(errorOf([&] { loadVolume(dir.path(), quiet()); }),
            dir.path() +
                "/s2: no Image Position (Patient) (0020,0032) (it is needed to stack the "
                "slices)");
}

}  // namespace
}  // namespace sw::volume
