// Tests of NRRD 4-D series (a 4th axis longer than 1: --timepoint picks a volume) and of the
// ascii encoding, on headers and samples the test writes by hand. Oracles: the values the
// test chose, exactly; for bad ascii data, the one message naming the file and the value's
// index, worked out by hand.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume/volume_description.h"
#include "volume/volume_loader.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::errorOf;
using test::writeBytes;
using test::writeText;
using testing::AllOf;
using testing::HasSubstr;

std::vector<uint8_t> concat(const std::string& text, const std::vector<uint8_t>& b) {
  std::vector<uint8_t> a(text.begin(), text.end());
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

LoadOptions at(int64_t timepoint) {
  LoadOptions options = quiet();
  options.timepoint = timepoint;
  return options;
}

// Three 2x2x2 big-endian uint16 volumes along a 4th axis: sample i of volume t is 1000 t + i.
std::vector<uint8_t> seriesSamples() {
  std::vector<uint8_t> out;
  for (int t = 0; t < 3; ++t)
    for (int i = 0; i < 8; ++i) {
      const int value = 1000 * t + i;
      out.push_back(static_cast<uint8_t>(value >> 8));
      out.push_back(static_cast<uint8_t>(value & 0xff));
    }
  return out;
}

const std::string kSeriesHeader =
    "NRRD0004\ntype: ushort\ndimension: 4\nsizes: 2 2 2 3\nendian: big\n"
    "space directions: (1,0,0) (0,2,0) (0,0,3) none\nkinds: domain domain domain list\n";

void expectVolume(const Volume& volume, int64_t t) {
  ASSERT_EQ(volume.type(), SampleType::kUint16);
  EXPECT_EQ(volume.dims(), (Dims{2, 2, 2}));
  EXPECT_EQ(volume.spacing(), glm::dvec3(1.0, 2.0, 3.0));
  for (int64_t i = 0; i < 8; ++i) EXPECT_EQ(volume.samples<uint16_t>()[i], 1000 * t + i) << t;
}

TEST(NrrdSeries, TimepointPicksOneVolumeRawGzipAndDetached) {
  test::ScratchDir dir;
  writeBytes(dir.file("raw.nrrd"), concat(kSeriesHeader + "encoding: raw\n\n", seriesSamples()));
  writeBytes(dir.file("gz.nrrd"),
             concat(kSeriesHeader + "encoding: gzip\n\n", gzipBytes(seriesSamples())));
  writeBytes(dir.file("d.raw"), seriesSamples());
  writeText(dir.file("d.nhdr"), kSeriesHeader + "encoding: raw\ndata file: d.raw\n");
  writeBytes(dir.file("end.nrrd"),
             concat(kSeriesHeader + "encoding: raw\nbyte skip: -1\n\nxyz", seriesSamples()));
  for (const char* name : {"raw.nrrd", "gz.nrrd", "d.nhdr", "end.nrrd"}) {
    for (int64_t t = 0; t < 3; ++t) {
      const Volume volume = loadVolume(dir.file(name), at(t));
      expectVolume(volume, t);
      EXPECT_THAT(volume.info.note, HasSubstr("timepoint " + std::to_string(t) + " of 3"));
    }
    EXPECT_EQ(describeVolume(dir.file(name), quiet()).timepoints, 3);
    EXPECT_THAT(errorOf([&] { loadVolume(dir.file(name), at(5)); }),
                AllOf(HasSubstr(dir.file(name)), HasSubstr("--timepoint 5 is out of range"),
                      HasSubstr("3 timepoints (0 to 2)")));
  }
}

TEST(NrrdSeries, AMissingLastVolumeIsTruncatedData) {
  test::ScratchDir dir;
  std::vector<uint8_t> samples = seriesSamples();
  samples.pop_back();  // the last timepoint two bytes short
  samples.pop_back();
  writeBytes(dir.file("cut.nrrd"), concat(kSeriesHeader + "encoding: raw\n\n", samples));
  EXPECT_THAT(errorOf([&] { loadVolume(dir.file("cut.nrrd"), at(0)); }),
              HasSubstr(dir.file("cut.nrrd") + ": truncated data"));
}

std::string asciiFile(const test::ScratchDir& dir, const std::string& type,
                      const std::string& sizes, const std::string& data,
                      const std::string& encoding = "ascii") {
  const std::string path = dir.file("a.nrrd");
  const int dimension = static_cast<int>(std::count(sizes.begin(), sizes.end(), ' ')) + 1;
  writeText(path, "NRRD0004\ntype: " + type + "\ndimension: " + std::to_string(dimension) +
                      "\nsizes: " + sizes + "\nencoding: " + encoding + "\n\n" + data);
  return path;
}

TEST(NrrdAscii, ValuesOfEachTypeLoad) {
  test::ScratchDir dir;
  for (const char* encoding : {"ascii", "text", "txt"}) {
    const Volume bytes =
        loadVolume(asciiFile(dir, "uchar", "2 2 1", "0 17\n255\t3\n", encoding), quiet());
    ASSERT_EQ(bytes.type(), SampleType::kUint8);
    EXPECT_EQ(std::vector<uint8_t>(bytes.samples<uint8_t>(), bytes.samples<uint8_t>() + 4),
              (std::vector<uint8_t>{0, 17, 255, 3}));
  }
  const Volume shorts = loadVolume(asciiFile(dir, "ushort", "3 1 1", "65535 0 1024"), quiet());
  EXPECT_EQ(shorts.samples<uint16_t>()[0], 65535);
  EXPECT_EQ(shorts.samples<uint16_t>()[2], 1024);
  const Volume ints = loadVolume(asciiFile(dir, "short", "3 1 1", "-32768 5 32767"), quiet());
  EXPECT_EQ(ints.samples<float>()[0], -32768.0f);
  EXPECT_EQ(ints.samples<float>()[2], 32767.0f);
  const Volume floats = loadVolume(asciiFile(dir, "float", "2 2 1", "0.5 -1.25e2 3 nan"), quiet());
  EXPECT_EQ(floats.samples<float>()[1], -125.0f);
  EXPECT_TRUE(std::isnan(floats.samples<float>()[3]));
  const Volume doubles = loadVolume(asciiFile(dir, "double", "2 1 1", "0.25 8"), quiet());
  EXPECT_EQ(doubles.samples<float>()[0], 0.25f);
}

TEST(NrrdAscii, ASeriesStreamsPastTheEarlierVolumes) {
  test::ScratchDir dir;
  const std::string path = asciiFile(dir, "uchar", "2 1 1 3", "1 2\n3 4\n5 6\n");
  const Volume volume = loadVolume(path, at(2));
  EXPECT_EQ(volume.samples<uint8_t>()[0], 5);
  EXPECT_EQ(volume.samples<uint8_t>()[1], 6);
}

TEST(NrrdAscii, BadValuesAreOneErrorNamingTheirIndex) {
  test::ScratchDir dir;
  struct Case {
    std::string type, sizes, data, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"uchar", "2 2 1", "1 2 3\n\n", "ascii data: expected 4 values, found only 3"},
           {"uchar", "2 2 1", "1 2 3 4 5",
            "more values than the 4 the sizes give (value 4 is '5')"},
           {"uchar", "2 2 1", "1 2 x 4", "value 2 'x' is not an integer in the range of uint8"},
           {"uchar", "2 2 1", "1 2 256 4", "value 2 '256' is not an integer in the range of uint8"},
           {"ushort", "2 1 1", "1 -1", "value 1 '-1' is not an integer in the range of uint16"},
           {"short", "2 1 1", "1.5 2", "value 0 '1.5' is not an integer"},
           {"float", "2 1 1", "1 1e40", "value 1 '1e40' is not a number in the range of float32"},
           {"float", "2 1 1", "1 " + std::string(80, '7'), "value 1 is longer than 64 characters"},
           {"uchar", "2 1 1 2", "1 2 3\n\n", "ascii data: expected 4 values, found only 3"},
       }) {
    const std::string path = asciiFile(dir, c.type, c.sizes, c.data);
    EXPECT_THAT(errorOf([&] { loadVolume(path, quiet()); }),
                AllOf(HasSubstr(path + ": "), HasSubstr(c.expected)))
        << c.data;
  }
}

TEST(NrrdAscii, AFileTooShortForItsValuesIsRefusedBeforeAllocating) {
  test::ScratchDir dir;
  const std::string path = asciiFile(dir, "float", "1000 1000 100", "1 2 3");
  EXPECT_THAT(errorOf([&] { loadVolume(path, quiet()); }),
              AllOf(HasSubstr(path + ": truncated data: 100000000 values written as text need at "
                                     "least 199999999 bytes, the file holds 5")));
}

}  // namespace
}  // namespace sw::volume
