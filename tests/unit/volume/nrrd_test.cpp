// Tests of the NRRD reader and writer. Oracles: round trips through writeNrrd compare every
// sample bit for bit (no tolerance: nothing is converted) and the spacing exactly (it is
// written in the shortest text that reads back to the same double); the bytes on disk are
// checked against the byte order the options ask for, worked out here by hand. Hand-written
// headers carry samples whose values the test chose, and spacings worked out by hand (the
// Euclidean length of each space direction).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::readBytes;
using test::writeBytes;
using test::writeText;
using testing::HasSubstr;

// A volume whose samples all differ from their neighbours and use both bytes (uint16) or
// sign, fraction and exponent (float32), so any swap, shift or offset shows.
Volume patterned(SampleType type, Dims dims, glm::dvec3 spacing) {
  Volume volume(type, dims, spacing);
  const int64_t n = volume.voxelCount();
  for (int64_t i = 0; i < n; ++i) {
    switch (type) {
      case SampleType::kUint8:
        volume.samples<uint8_t>()[i] = static_cast<uint8_t>((i * 37 + 11) & 0xff);
        break;
      case SampleType::kUint16:
        volume.samples<uint16_t>()[i] = static_cast<uint16_t>((i * 4099 + 258) & 0xffff);
        break;
      case SampleType::kFloat32:
        volume.samples<float>()[i] =
            static_cast<float>(i - 29) * 0.37f + 1e-3f * static_cast<float>(i * i);
        break;
    }
  }
  volume.finalize();
  return volume;
}

void expectSameSamples(const Volume& actual, const Volume& expected) {
  ASSERT_EQ(actual.type(), expected.type());
  ASSERT_EQ(actual.dims(), expected.dims());
  EXPECT_EQ(std::memcmp(actual.data(), expected.data(), expected.byteSize()), 0);
}

std::vector<uint8_t> textBytes(const std::string& text) { return {text.begin(), text.end()}; }

std::vector<uint8_t> concat(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

using RoundTripParam = std::tuple<NrrdEncoding, ByteOrder, bool, SampleType>;

class NrrdRoundTrip : public testing::TestWithParam<RoundTripParam> {};

TEST_P(NrrdRoundTrip, EverySampleAndTheSpacingSurvive) {
  const auto [encoding, order, detached, type] = GetParam();
  test::ScratchDir dir;
  // 0.1 and 0.7 have no exact binary form: they test the shortest round-trip text.
  const glm::dvec3 spacing(0.1, 0.7, 2.5);
  const Volume original = patterned(type, Dims{7, 5, 3}, spacing);
  const std::string path = dir.file(detached ? "vol.nhdr" : "vol.nrrd");
  NrrdWriteOptions options;
  options.encoding = encoding;
  options.byteOrder = order;
  options.detached = detached;
  writeNrrd(original, path, options);

  const Volume loaded = readNrrd(path, quiet());
  expectSameSamples(loaded, original);
  EXPECT_EQ(loaded.spacing(), spacing);
  EXPECT_EQ(loaded.info.format, "nrrd");
  EXPECT_EQ(loaded.info.source, path);

  const std::string dataName = encoding == NrrdEncoding::kGzip ? "vol.raw.gz" : "vol.raw";
  EXPECT_EQ(std::filesystem::exists(dir.file(dataName)), detached);
  const std::vector<uint8_t> dataFile = readBytes(detached ? dir.file(dataName) : path);
  if (encoding == NrrdEncoding::kGzip) {
    const std::vector<uint8_t> header = readBytes(path);
    // The gzip wrapper (RFC 1952 magic), not a bare zlib stream.
    const size_t start = detached ? 0 : std::string(header.begin(), header.end()).find("\n\n") + 2;
    ASSERT_GE(dataFile.size(), start + 2);
    EXPECT_EQ(dataFile[start], 0x1f);
    EXPECT_EQ(dataFile[start + 1], 0x8b);
  } else if (type == SampleType::kUint16) {
    // Sample 0 is 258 = 0x0102: its bytes on disk are the requested byte order.
    const size_t start = dataFile.size() - original.byteSize();
    const uint8_t first = order == ByteOrder::kBig ? 0x01 : 0x02;
    EXPECT_EQ(dataFile[start], first);
    EXPECT_EQ(dataFile[start + 1], 0x03 - first);
  }
  // Nothing temporary is left beside the output.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
}

std::string roundTripName(const testing::TestParamInfo<RoundTripParam>& info) {
  const auto [encoding, order, detached, type] = info.param;
  return std::string(encoding == NrrdEncoding::kGzip ? "gzip" : "raw") + "_" +
         (order == ByteOrder::kBig ? "big" : "little") + "_" +
         (detached ? "detached" : "attached") + "_" + sampleTypeName(type);
}

INSTANTIATE_TEST_SUITE_P(AllCombinations, NrrdRoundTrip,
                         testing::Combine(testing::Values(NrrdEncoding::kRaw, NrrdEncoding::kGzip),
                                          testing::Values(ByteOrder::kLittle, ByteOrder::kBig),
                                          testing::Bool(),
                                          testing::Values(SampleType::kUint8, SampleType::kUint16,
                                                          SampleType::kFloat32)),
                         roundTripName);

TEST(NrrdWriter, VolumesLargerThanOneChunkRoundTrip) {
  // 5.2 MB of float32: more than the 4 MiB chunk of reader and writer, and an odd size.
  test::ScratchDir dir;
  const Volume original = patterned(SampleType::kFloat32, Dims{161, 160, 51}, {1.0, 1.0, 1.0});
  for (const NrrdEncoding encoding : {NrrdEncoding::kRaw, NrrdEncoding::kGzip}) {
    NrrdWriteOptions options;
    options.encoding = encoding;
    options.byteOrder = ByteOrder::kBig;
    const std::string path = dir.file("big.nrrd");
    writeNrrd(original, path, options);
    expectSameSamples(readNrrd(path, quiet()), original);
  }
}

TEST(NrrdWriter, NonFiniteFloatSamplesAreKept) {
  // The contract's NaN/Inf rule belongs to normalisation: files keep them bit for bit.
  test::ScratchDir dir;
  Volume original(SampleType::kFloat32, Dims{2, 2, 1}, {1.0, 1.0, 1.0});
  float* s = original.samples<float>();
  s[0] = std::numeric_limits<float>::quiet_NaN();
  s[1] = std::numeric_limits<float>::infinity();
  s[2] = -std::numeric_limits<float>::infinity();
  s[3] = 4.5f;
  original.finalize();
  writeNrrd(original, dir.file("nan.nrrd"), NrrdWriteOptions{});
  const Volume loaded = readNrrd(dir.file("nan.nrrd"), quiet());
  expectSameSamples(loaded, original);
  EXPECT_EQ(loaded.nanCount(), 1);
  EXPECT_EQ(loaded.infCount(), 2);
  EXPECT_THAT(loaded.info.note, HasSubstr("1 NaN and 2 infinite"));
}

TEST(NrrdWriter, FailureLeavesNoFile) {
  test::ScratchDir dir;
  const Volume original = patterned(SampleType::kUint8, Dims{2, 2, 2}, {1.0, 1.0, 1.0});
  const std::string path = dir.file("missing-folder/vol.nrrd");
  EXPECT_THROW(writeNrrd(original, path, NrrdWriteOptions{}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing-folder")));
}

TEST(NrrdWriter, DetachedHeaderNamesItsDataFile) {
  test::ScratchDir dir;
  const Volume original = patterned(SampleType::kUint16, Dims{3, 2, 2}, {1.0, 2.0, 3.0});
  NrrdWriteOptions options;
  options.detached = true;
  options.encoding = NrrdEncoding::kGzip;
  writeNrrd(original, dir.file("scan.nhdr"), options);
  const std::vector<uint8_t> header = readBytes(dir.file("scan.nhdr"));
  const std::string text(header.begin(), header.end());
  EXPECT_THAT(text, HasSubstr("data file: scan.raw.gz\n"));
  EXPECT_THAT(text, HasSubstr("encoding: gzip\n"));
  EXPECT_THAT(text, HasSubstr("spacings: 1 2 3\n"));
  EXPECT_EQ(text.rfind("NRRD0004\n", 0), 0u);
}

// A header around samples the test chose: 3 x 2 x 2 uint8 values 1..12.
const std::vector<uint8_t> kTwelve = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};

void expectTwelve(const Volume& v) {
  ASSERT_EQ(v.type(), SampleType::kUint8);
  ASSERT_EQ(v.voxelCount(), 12);
  for (int64_t i = 0; i < 12; ++i) EXPECT_EQ(v.samples<uint8_t>()[i], i + 1) << i;
}

TEST(NrrdHeader, SpacingsField) {
  test::ScratchDir dir;
  writeBytes(dir.file("a.nrrd"),
             concat(textBytes("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 3 2 2\n"
                              "spacings: 0.25 1.5 3\nencoding: raw\n\n"),
                    kTwelve));
  const Volume v = readNrrd(dir.file("a.nrrd"), quiet());
  expectTwelve(v);
  EXPECT_EQ(v.dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(v.spacing(), glm::dvec3(0.25, 1.5, 3.0));
  EXPECT_TRUE(v.info.orientation.empty());
}

TEST(NrrdHeader, SpaceDirectionsGiveSpacingByLength) {
  // Lengths: |(0.6,0.8,0)| = 1, |(0,0,2)| = 2, |(3,0,4)| = 5 (Pythagorean triples: exact).
  test::ScratchDir dir;
  writeBytes(dir.file("a.nrrd"),
             concat(textBytes("NRRD0005\ntype: unsigned char\ndimension: 3\n"
                              "space: right-anterior-superior\nsizes: 3 2 2\n"
                              "space directions: (0.6,0.8,0) (0, 0, 2) (3,0,4)\n"
                              "space origin: (10,20,30)\nencoding: raw\n\n"),
                    kTwelve));
  const Volume v = readNrrd(dir.file("a.nrrd"), quiet());
  expectTwelve(v);
  EXPECT_DOUBLE_EQ(v.spacing().x, 1.0);
  EXPECT_DOUBLE_EQ(v.spacing().y, 2.0);
  EXPECT_DOUBLE_EQ(v.spacing().z, 5.0);
  EXPECT_THAT(v.info.orientation, HasSubstr("space: right-anterior-superior"));
  EXPECT_THAT(v.info.orientation, HasSubstr("space origin: (10,20,30)"));
  EXPECT_THAT(v.info.orientation, HasSubstr("(0.6,0.8,0)"));
}

TEST(NrrdHeader, ByteSkipInAttachedData) {
  test::ScratchDir dir;
  writeBytes(dir.file("a.nrrd"),
             concat(textBytes("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\n"
                              "byte skip: 5\nencoding: raw\n\nJUNK!"),
                    kTwelve));
  expectTwelve(readNrrd(dir.file("a.nrrd"), quiet()));
}

TEST(NrrdHeader, ByteSkipMinusOneReadsTheEndOfTheFile) {
  test::ScratchDir dir;
  writeBytes(dir.file("d.raw"), concat(textBytes("prefix of unknown length"), kTwelve));
  writeText(dir.file("a.nhdr"),
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\nbyte skip: -1\n"
            "encoding: raw\ndata file: d.raw\n");
  expectTwelve(readNrrd(dir.file("a.nhdr"), quiet()));
}

TEST(NrrdHeader, LineSkipThenByteSkipInDetachedData) {
  // Relative data file names are relative to the header's folder, not the working folder.
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.file("sub"));
  writeBytes(dir.file("sub/d.raw"), concat(textBytes("line one\nline two\r\nXY"), kTwelve));
  writeText(dir.file("a.nhdr"),
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\nline skip: 2\nbyte skip: 2\n"
            "encoding: raw\ndatafile: sub/d.raw\n");
  expectTwelve(readNrrd(dir.file("a.nhdr"), quiet()));
}

TEST(NrrdHeader, GzipByteSkipCountsDecodedBytes) {
  // The NRRD format (and teem) apply byte skip after decompression; line skip before it.
  test::ScratchDir dir;
  writeBytes(dir.file("d.raw.gz"),
             concat(textBytes("text line\n"), gzipBytes(concat(textBytes("1234567"), kTwelve))));
  writeText(dir.file("a.nhdr"),
            "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\nline skip: 1\nbyte skip: 7\n"
            "encoding: gz\ndata file: d.raw.gz\n");
  expectTwelve(readNrrd(dir.file("a.nhdr"), quiet()));
}

TEST(NrrdHeader, ConcatenatedGzipMembersAreOneStream) {
  test::ScratchDir dir;
  const std::vector<uint8_t> first(kTwelve.begin(), kTwelve.begin() + 5);
  const std::vector<uint8_t> rest(kTwelve.begin() + 5, kTwelve.end());
  writeBytes(dir.file("a.nrrd"),
             concat(textBytes("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 3 2 2\n"
                              "encoding: gzip\n\n"),
                    concat(gzipBytes(first), gzipBytes(rest))));
  expectTwelve(readNrrd(dir.file("a.nrrd"), quiet()));
}

TEST(NrrdHeader, DimensionTwoAndOneArePadded) {
  test::ScratchDir dir;
  writeBytes(dir.file("two.nrrd"),
             concat(textBytes("NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 3\n"
                              "spacings: 0.5 2\nencoding: raw\n\n"),
                    kTwelve));
  const Volume two = readNrrd(dir.file("two.nrrd"), quiet());
  expectTwelve(two);
  EXPECT_EQ(two.dims(), (Dims{4, 3, 1}));
  EXPECT_EQ(two.spacing(), glm::dvec3(0.5, 2.0, 1.0));

  writeBytes(dir.file("one.nrrd"),
             concat(textBytes("NRRD0004\ntype: uint8\ndimension: 1\nsizes: 12\nencoding: raw\n\n"),
                    kTwelve));
  const Volume one = readNrrd(dir.file("one.nrrd"), quiet());
  expectTwelve(one);
  EXPECT_EQ(one.dims(), (Dims{12, 1, 1}));
}

TEST(NrrdHeader, FourDimensionsWithASizeOneAxis) {
  test::ScratchDir dir;
  writeBytes(dir.file("last.nrrd"),
             concat(textBytes("NRRD0004\ntype: uint8\ndimension: 4\nsizes: 3 2 2 1\n"
                              "spacings: 1 2 3 nan\nencoding: raw\n\n"),
                    kTwelve));
  const Volume last = readNrrd(dir.file("last.nrrd"), quiet());
  expectTwelve(last);
  EXPECT_EQ(last.dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(last.spacing(), glm::dvec3(1.0, 2.0, 3.0));

  writeBytes(dir.file("first.nrrd"),
             concat(textBytes("NRRD0004\ntype: uint8\ndimension: 4\nsizes: 1 3 2 2\n"
                              "space directions: none (2,0,0) (0,2,0) (0,0,2)\n"
                              "encoding: raw\n\n"),
                    kTwelve));
  const Volume first = readNrrd(dir.file("first.nrrd"), quiet());
  expectTwelve(first);
  EXPECT_EQ(first.dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(first.spacing(), glm::dvec3(2.0, 2.0, 2.0));
}

TEST(NrrdHeader, CommentsKeyValuePairsUnusedFieldsAndCrlfAreAccepted) {
  test::ScratchDir dir;
  writeBytes(dir.file("a.nrrd"),
             concat(textBytes("NRRD0004\r\n# a comment: with a colon\r\nType: uchar\r\n"
                              "dimension: 3\r\nsizes: 3 2 2\r\nkinds: domain domain domain\r\n"
                              "content: test\r\nmodality:=CT\r\nencoding: raw\r\n\r\n"),
                    kTwelve));
  expectTwelve(readNrrd(dir.file("a.nrrd"), quiet()));
}

TEST(NrrdHeader, WiderAndSignedTypesConvertToFloat) {
  // Values chosen to be exact in float32, so the oracle is exact equality.
  test::ScratchDir dir;
  const std::vector<uint8_t> int16Big = {0xff, 0xfe, 0x00, 0x07, 0x80, 0x00, 0x7f, 0xff};
  writeBytes(dir.file("s.nrrd"),
             concat(textBytes("NRRD0004\ntype: short\ndimension: 1\nsizes: 4\nendian: big\n"
                              "encoding: raw\n\n"),
                    int16Big));
  const Volume s = readNrrd(dir.file("s.nrrd"), quiet());
  ASSERT_EQ(s.type(), SampleType::kFloat32);
  EXPECT_EQ(s.samples<float>()[0], -2.0f);
  EXPECT_EQ(s.samples<float>()[1], 7.0f);
  EXPECT_EQ(s.samples<float>()[2], -32768.0f);
  EXPECT_EQ(s.samples<float>()[3], 32767.0f);
  EXPECT_THAT(s.info.note, HasSubstr("int16 samples converted to float32"));

  std::vector<uint8_t> doubles;
  for (const double value : {-1.5, 1e300}) {
    const auto bits = std::bit_cast<uint64_t>(value);
    for (int byte = 0; byte < 8; ++byte)
      doubles.push_back(static_cast<uint8_t>(bits >> (8 * byte)));
  }
  writeBytes(dir.file("d.nrrd"),
             concat(textBytes("NRRD0004\ntype: double\ndimension: 1\nsizes: 2\nendian: little\n"
                              "encoding: raw\n\n"),
                    doubles));
  const Volume d = readNrrd(dir.file("d.nrrd"), quiet());
  EXPECT_EQ(d.samples<float>()[0], -1.5f);
  EXPECT_EQ(d.samples<float>()[1], std::numeric_limits<float>::infinity());
  EXPECT_THAT(d.info.note, HasSubstr("float64 samples converted to float32"));
  EXPECT_THAT(d.info.note, HasSubstr("beyond the float32 range"));

  const std::vector<uint8_t> uint32Little = {0x01, 0x00, 0x00, 0x01, 0xff, 0x00, 0x00, 0x00};
  writeBytes(dir.file("u.nrrd"),
             concat(textBytes("NRRD0004\ntype: unsigned int\ndimension: 1\nsizes: 2\n"
                              "endian: little\nencoding: raw\n\n"),
                    uint32Little));
  const Volume u = readNrrd(dir.file("u.nrrd"), quiet());
  EXPECT_EQ(u.samples<float>()[0], 16777216.0f);  // 2^24 + 1 rounds to 2^24 in float32
  EXPECT_EQ(u.samples<float>()[1], 255.0f);
  EXPECT_EQ(u.rangeMax(), 16777216.0f);

  writeBytes(dir.file("c.nrrd"),
             concat(textBytes("NRRD0004\ntype: signed char\ndimension: 1\nsizes: 2\n"
                              "encoding: raw\n\n"),
                    std::vector<uint8_t>{0x80, 0x7f}));
  const Volume c = readNrrd(dir.file("c.nrrd"), quiet());
  EXPECT_EQ(c.samples<float>()[0], -128.0f);
  EXPECT_EQ(c.samples<float>()[1], 127.0f);
}

}  // namespace
}  // namespace sw::volume
