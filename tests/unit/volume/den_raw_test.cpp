// Tests of the VolPack .den and headerless raw readers on files the test writes byte by byte.
// Oracles: the .den header layout of denfile.c (29 int16 then one int32, packed, in the byte
// order of the writing machine) and the sample values the test chose, compared exactly;
// raw files are the test's own encoding of chosen values in the requested byte order.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::writeBytes;
using testing::HasSubstr;

void appendValue(std::vector<uint8_t>& bytes, uint64_t value, int width, bool big) {
  for (int i = 0; i < width; ++i)
    bytes.push_back(static_cast<uint8_t>(value >> (8 * (big ? width - 1 - i : i))));
}

// A .den file as denfile.c's write_den lays it out, for a map of nx x ny x nz.
std::vector<uint8_t> denFile(bool big, int nx, int ny, int nz, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> bytes;
  const auto i16 = [&](int value) { appendValue(bytes, static_cast<uint16_t>(value), 2, big); };
  const auto triple = [&](int a, int b, int c) { i16(a), i16(b), i16(c); };
  i16(1);                                                           // map_version
  triple(0, 0, 0);                                                  // orig_min
  triple(2 * nx - 1, 2 * ny - 1, nz - 1);                           // orig_max
  triple(2 * nx, 2 * ny, nz);                                       // orig_len
  triple(0, 0, 0);                                                  // extr_min
  triple(2 * nx - 1, 2 * ny - 1, nz - 1);                           // extr_max
  triple(2 * nx, 2 * ny, nz);                                       // extr_len
  triple(0, 0, 0);                                                  // map_min
  triple(nx - 1, ny - 1, nz - 1);                                   // map_max
  triple(nx, ny, nz);                                               // map_len
  i16(1);                                                           // map_warps
  appendValue(bytes, static_cast<uint32_t>(nx * ny * nz), 4, big);  // map_length
  EXPECT_EQ(bytes.size(), 62u);
  bytes.insert(bytes.end(), data.begin(), data.end());
  return bytes;
}

std::vector<uint8_t> ramp(size_t count) {
  std::vector<uint8_t> data(count);
  for (size_t i = 0; i < count; ++i) data[i] = static_cast<uint8_t>(i * 7 + 3);
  return data;
}

class DenByteOrder : public testing::TestWithParam<bool> {};

TEST_P(DenByteOrder, HeaderAndSamples) {
  const bool big = GetParam();
  test::ScratchDir dir;
  const std::vector<uint8_t> data = ramp(5 * 4 * 3);
  writeBytes(dir.file("v.den"), denFile(big, 5, 4, 3, data));
  const Volume v = readDen(dir.file("v.den"), quiet());
  ASSERT_EQ(v.type(), SampleType::kUint8);
  ASSERT_EQ(v.dims(), (Dims{5, 4, 3}));
  EXPECT_EQ(v.spacing(), glm::dvec3(1.0, 1.0, 1.0));
  EXPECT_EQ(std::memcmp(v.data(), data.data(), data.size()), 0);
  EXPECT_EQ(v.info.format, "den");
  EXPECT_EQ(v.info.source, dir.file("v.den"));
  EXPECT_THAT(v.info.note, HasSubstr(big ? "big-endian header" : "little-endian header"));
  EXPECT_THAT(v.info.note, HasSubstr("original 10x8x3"));
}

INSTANTIATE_TEST_SUITE_P(BothOrders, DenByteOrder, testing::Bool(),
                         [](const testing::TestParamInfo<bool>& param) {
                           return std::string(param.param ? "big" : "little");
                         });

// Twelve values exact in every sample type, with distinct bytes in each uint16 and float32.
const std::vector<double> kValues = {0, 1, 258, 511, 1000, 4097, 7, 65535, 300, 12, 40000, 9};

std::vector<uint8_t> rawSamples(SampleType type, bool big) {
  std::vector<uint8_t> bytes;
  for (const double value : kValues) {
    switch (type) {
      case SampleType::kUint8:
        bytes.push_back(static_cast<uint8_t>(static_cast<int>(value) & 0xff));
        break;
      case SampleType::kUint16:
        appendValue(bytes, static_cast<uint16_t>(value), 2, big);
        break;
      case SampleType::kFloat32:
        appendValue(bytes, std::bit_cast<uint32_t>(static_cast<float>(value) / 8.0f), 4, big);
        break;
    }
  }
  return bytes;
}

double expectedValue(SampleType type, size_t i) {
  switch (type) {
    case SampleType::kUint8:
      return static_cast<int>(kValues[i]) & 0xff;
    case SampleType::kUint16:
      return kValues[i];
    case SampleType::kFloat32:
      return kValues[i] / 8.0;  // exact: a power-of-two divisor
  }
  return 0.0;
}

double sampleAt(const Volume& v, size_t i) {
  switch (v.type()) {
    case SampleType::kUint8:
      return v.samples<uint8_t>()[i];
    case SampleType::kUint16:
      return v.samples<uint16_t>()[i];
    case SampleType::kFloat32:
      return static_cast<double>(v.samples<float>()[i]);
  }
  return 0.0;
}

using RawParam = std::tuple<SampleType, bool, uint64_t>;  // type, big endian, header bytes

class RawFile : public testing::TestWithParam<RawParam> {};

TEST_P(RawFile, EveryTypeOrderAndOffset) {
  const auto [type, big, headerBytes] = GetParam();
  test::ScratchDir dir;
  std::vector<uint8_t> file(headerBytes, 0xee);
  const std::vector<uint8_t> samples = rawSamples(type, big);
  file.insert(file.end(), samples.begin(), samples.end());
  writeBytes(dir.file("v.raw"), file);

  LoadOptions options = quiet();
  options.raw.dims = Dims{2, 3, 2};
  options.raw.type = type;
  options.raw.byteOrder = big ? ByteOrder::kBig : ByteOrder::kLittle;
  options.raw.headerBytes = headerBytes;
  options.raw.spacing = glm::dvec3(0.5, 1.0, 2.0);
  const Volume v = readRaw(dir.file("v.raw"), options);
  ASSERT_EQ(v.type(), type);
  ASSERT_EQ(v.dims(), (Dims{2, 3, 2}));
  EXPECT_EQ(v.spacing(), glm::dvec3(0.5, 1.0, 2.0));
  for (size_t i = 0; i < kValues.size(); ++i)
    EXPECT_EQ(sampleAt(v, i), expectedValue(type, i)) << "sample " << i;
  EXPECT_EQ(v.info.format, "raw");
}

std::string rawName(const testing::TestParamInfo<RawParam>& info) {
  const auto [type, big, headerBytes] = info.param;
  return std::string(sampleTypeName(type)) + (big ? "_big" : "_little") + "_offset" +
         std::to_string(headerBytes);
}

INSTANTIATE_TEST_SUITE_P(
    AllCombinations, RawFile,
    testing::Combine(testing::Values(SampleType::kUint8, SampleType::kUint16, SampleType::kFloat32),
                     testing::Bool(), testing::Values(uint64_t{0}, uint64_t{13})),
    rawName);

TEST(Raw, DimsAndTypeAreRequired) {
  test::ScratchDir dir;
  writeBytes(dir.file("v.raw"), ramp(8));
  LoadOptions options = quiet();
  options.raw.dims = Dims{2, 2, 2};
  try {
    readRaw(dir.file("v.raw"), options);
    ADD_FAILURE() << "no sw::Error without --raw-type";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir.file("v.raw")));
    EXPECT_THAT(e.what(), HasSubstr("--raw-dims"));
    EXPECT_THAT(e.what(), HasSubstr("--raw-type"));
  }
}

}  // namespace
}  // namespace sw::volume
