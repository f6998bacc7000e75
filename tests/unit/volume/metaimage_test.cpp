// Tests of the MetaImage reader on .mha and .mhd files the test writes itself: the header as
// text, the samples encoded by the test's own little/big-endian encoder and, compressed, by
// zlib's compress2 (ITK's zlib stream, not the reader's code). Oracles: the sample values the
// test chose, exactly (all exact in float32), ElementSpacing as spacing, and for bad input
// the one message naming the file, the field's line and what is wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume/volume_loader.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::errorOf;
using test::writeBytes;
using test::writeText;
using testing::AllOf;
using testing::HasSubstr;

struct TypeCase {
  const char* metaType;
  size_t width;
  bool isSigned;
  bool isFloat;
  SampleType loaded;
};

const TypeCase kTypes[] = {
    {"MET_UCHAR", 1, false, false, SampleType::kUint8},
    {"MET_CHAR", 1, true, false, SampleType::kFloat32},
    {"MET_USHORT", 2, false, false, SampleType::kUint16},
    {"MET_SHORT", 2, true, false, SampleType::kFloat32},
    {"MET_UINT", 4, false, false, SampleType::kFloat32},
    {"MET_INT", 4, true, false, SampleType::kFloat32},
    {"MET_FLOAT", 4, true, true, SampleType::kFloat32},
    {"MET_DOUBLE", 8, true, true, SampleType::kFloat32},
};

// Values exact in every type that stores them: negative ones only for signed types.
std::vector<double> values(const TypeCase& t, size_t count) {
  std::vector<double> v;
  for (size_t i = 0; i < count; ++i) {
    const double x = static_cast<double>(i * 7 % 100 + 3);
    v.push_back(t.isSigned && i % 3 == 0 ? -x : x);
  }
  return v;
}

std::vector<uint8_t> encode(const TypeCase& t, const std::vector<double>& v, bool big) {
  std::vector<uint8_t> out(v.size() * t.width);
  for (size_t i = 0; i < v.size(); ++i) {
    uint64_t bits = 0;
    if (t.isFloat) {
      bits = t.width == 4 ? std::bit_cast<uint32_t>(static_cast<float>(v[i]))
                          : std::bit_cast<uint64_t>(v[i]);
    } else {
      bits = static_cast<uint64_t>(static_cast<int64_t>(v[i]));
    }
    for (size_t b = 0; b < t.width; ++b) {
      const size_t shift = 8 * (big ? t.width - 1 - b : b);
      out[i * t.width + b] = static_cast<uint8_t>(bits >> shift);
    }
  }
  return out;
}

std::vector<uint8_t> zlibBytes(const std::vector<uint8_t>& data) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::vector<uint8_t> out(size);
  EXPECT_EQ(compress2(out.data(), &size, data.data(), static_cast<uLong>(data.size()), 6), Z_OK);
  out.resize(size);
  return out;
}

std::vector<uint8_t> bytesOf(const std::string& text) {
  return std::vector<uint8_t>(text.begin(), text.end());
}

std::vector<uint8_t> concat(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

double sampleOf(const Volume& v, int64_t i) {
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

std::string header(const TypeCase& t, bool big, bool compressed, size_t compressedSize,
                   const std::string& dataFile) {
  std::string h = "ObjectType = Image\nNDims = 3\nBinaryData = True\n";
  h += std::string("BinaryDataByteOrderMSB = ") + (big ? "True" : "False") + "\n";
  h += std::string("CompressedData = ") + (compressed ? "True" : "False") + "\n";
  if (compressed) h += "CompressedDataSize = " + std::to_string(compressedSize) + "\n";
  h += "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = -10 5 2.5\nCenterOfRotation = 0 0 0\n";
  h += "AnatomicalOrientation = RAI\nElementSpacing = 0.5 1.25 2\nDimSize = 4 3 2\n";
  h += std::string("ElementType = ") + t.metaType + "\nElementDataFile = " + dataFile + "\n";
  return h;
}

// Every type, byte order, compression, attached (.mha) and detached (.mhd + .raw).
class MetaImageFile : public testing::TestWithParam<std::tuple<size_t, bool, bool, bool>> {};

TEST_P(MetaImageFile, SamplesSpacingAndOrientation) {
  const auto [typeIndex, big, compressed, detached] = GetParam();
  const TypeCase& t = kTypes[typeIndex];
  test::ScratchDir dir;
  const std::vector<double> v = values(t, 24);
  std::vector<uint8_t> samples = encode(t, v, big);
  if (compressed) samples = zlibBytes(samples);
  std::string path;
  if (detached) {
    path = dir.file("v.mhd");
    writeText(path, header(t, big, compressed, samples.size(), "v.raw"));
    writeBytes(dir.file("v.raw"), samples);
  } else {
    path = dir.file("v.mha");
    writeBytes(path, concat(bytesOf(header(t, big, compressed, samples.size(), "LOCAL")), samples));
  }
  const Volume volume = loadVolume(path, quiet());
  ASSERT_EQ(volume.type(), t.loaded);
  EXPECT_EQ(volume.dims(), (Dims{4, 3, 2}));
  EXPECT_EQ(volume.spacing(), glm::dvec3(0.5, 1.25, 2.0));
  for (int64_t i = 0; i < 24; ++i) EXPECT_EQ(sampleOf(volume, i), v[static_cast<size_t>(i)]) << i;
  EXPECT_EQ(volume.info.format, "metaimage");
  EXPECT_THAT(volume.info.orientation,
              AllOf(HasSubstr("TransformMatrix 0 1 0 -1 0 0 0 0 1"), HasSubstr("Offset -10 5 2.5"),
                    HasSubstr("CenterOfRotation 0 0 0"), HasSubstr("AnatomicalOrientation RAI")));
}

INSTANTIATE_TEST_SUITE_P(AllCombinations, MetaImageFile,
                         testing::Combine(testing::Range(size_t{0}, std::size(kTypes)),
                                          testing::Bool(), testing::Bool(), testing::Bool()));

// 2 timepoints of 2x2x2 uint8; T picks which.
std::string series(const test::ScratchDir& dir, bool compressed) {
  std::vector<uint8_t> samples;
  for (int i = 0; i < 16; ++i) samples.push_back(static_cast<uint8_t>(i * 10));
  if (compressed) samples = zlibBytes(samples);
  const std::string path = dir.file(compressed ? "s.z.mha" : "s.mha");
  writeBytes(path, concat(bytesOf(std::string("NDims = 4\nDimSize = 2 2 2 2\n") +
                                  "ElementSpacing = 1 1 1 0.5\nElementType = MET_UCHAR\n" +
                                  "CompressedData = " + (compressed ? "True" : "False") +
                                  "\nElementDataFile = LOCAL\n"),
                          samples));
  return path;
}

TEST(MetaImage, FourDimensionsAreASeriesOfWhichOneIsRead) {
  test::ScratchDir dir;
  for (const bool compressed : {false, true}) {
    const std::string path = series(dir, compressed);
    for (int64_t t = 0; t < 2; ++t) {
      LoadOptions options = quiet();
      options.timepoint = t;
      const Volume volume = loadVolume(path, options);
      EXPECT_EQ(volume.dims(), (Dims{2, 2, 2}));
      for (int64_t i = 0; i < 8; ++i)
        EXPECT_EQ(sampleOf(volume, i), static_cast<double>((t * 8 + i) * 10));
      EXPECT_THAT(volume.info.note, HasSubstr("timepoint " + std::to_string(t) + " of 2"));
      EXPECT_EQ(describeVolume(path, options).timepoints, 2);
    }
    LoadOptions past = quiet();
    past.timepoint = 2;
    EXPECT_THAT(errorOf([&] { loadVolume(path, past); }),
                AllOf(HasSubstr(path), HasSubstr("--timepoint 2 is out of range"),
                      HasSubstr("2 timepoints (0 to 1)")));
  }
}

TEST(MetaImage, HeaderSizeSkipsBytesAndMinusOneReadsTheEnd) {
  test::ScratchDir dir;
  const std::vector<uint8_t> samples = {1, 2, 3, 4, 5, 6, 7, 8};
  writeBytes(dir.file("d.raw"), concat({9, 9, 9}, samples));
  for (const char* size : {"3", "-1"}) {
    writeText(dir.file("d.mhd"),
              std::string("NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n") +
                  "HeaderSize = " + size + "\nElementDataFile = d.raw\n");
    const Volume volume = loadVolume(dir.file("d.mhd"), quiet());
    for (int64_t i = 0; i < 8; ++i)
      EXPECT_EQ(sampleOf(volume, i), static_cast<double>(i + 1)) << size;
  }
}

TEST(MetaImage, LoadsLikeTheNrrdFileOfTheSameSamples) {
  // The same big-endian uint16 samples behind a MetaImage header and a NRRD header.
  test::ScratchDir dir;
  const TypeCase& t = kTypes[2];
  const std::vector<uint8_t> samples = encode(t, values(t, 24), true);
  writeBytes(dir.file("v.mha"), concat(bytesOf(header(t, true, false, 0, "LOCAL")), samples));
  writeBytes(dir.file("v.nrrd"),
             concat(bytesOf("NRRD0004\ntype: ushort\ndimension: 3\nsizes: 4 3 2\n"
                            "spacings: 0.5 1.25 2\nendian: big\nencoding: raw\n\n"),
                    samples));
  const Volume meta = loadVolume(dir.file("v.mha"), quiet());
  const Volume nrrd = loadVolume(dir.file("v.nrrd"), quiet());
  ASSERT_EQ(meta.type(), nrrd.type());
  ASSERT_EQ(meta.dims(), nrrd.dims());
  EXPECT_EQ(meta.spacing(), nrrd.spacing());
  EXPECT_EQ(std::memcmp(meta.data(), nrrd.data(), nrrd.byteSize()), 0);
}

std::string metaError(const std::string& path, const LoadOptions& options = quiet()) {
  return errorOf([&] { readMetaImage(path, options); });
}

const std::string kBase = "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n";

TEST(MetaImageErrors, EachBadInputIsOneClearError) {
  test::ScratchDir dir;
  struct Case {
    std::string header;
    std::string expected;
  };
  const std::string local = "ElementDataFile = LOCAL\n";
  for (const Case& c : std::vector<Case>{
           {"NDims = 3\nDimSize = 2 2 2\nElementType = MET_LONG\n" + local,
            ":3: ElementType: unsupported element type 'MET_LONG'"},
           {"NDims = 5\nDimSize = 2 2 2 2 2\nElementType = MET_UCHAR\n" + local,
            ":1: NDims: NDims 5 is not supported"},
           {"NDims = 3\nDimSize = 2 -2 2\nElementType = MET_UCHAR\n" + local,
            ":2: DimSize: each size must be at least 1, got '-2'"},
           {"NDims = 3\nDimSize = 2 2\nElementType = MET_UCHAR\n" + local,
            ":2: DimSize: expected 3 sizes"},
           {kBase + "ElementSpacing = 1 0 1\n" + local,
            ":4: ElementSpacing: spacing '0' must be positive"},
           {kBase + "ElementNumberOfChannels = 3\n" + local,
            ":4: ElementNumberOfChannels: 3 channels per voxel"},
           {kBase + "ObjectType = Tube\n" + local, ":4: ObjectType: 'Tube' is not an image"},
           {kBase + "CompressedData = maybe\n" + local,
            ":4: CompressedData: expected True or False, got 'maybe'"},
           {kBase + "BinaryData = False\n" + local, ":4: BinaryData: ASCII sample data"},
           {kBase + "NDims = 3\n" + local, ":4: field 'NDims' given twice (first on line 1)"},
           {kBase + "this line has no equals sign\n" + local, ":4: malformed header line"},
           {kBase, "missing required field 'ElementDataFile'"},
           {"NDims = 3\nElementType = MET_UCHAR\n" + local, "missing required field 'DimSize'"},
           {kBase + "ElementDataFile = LIST\n", ":4: ElementDataFile: 'LIST' splits the samples"},
           {kBase + "ElementDataFile = s%03d.raw 1 2 1\n", "splits the samples over several"},
       }) {
    const std::string path = dir.file("bad.mha");
    const bool ended = c.header.find("ElementDataFile") != std::string::npos;
    writeBytes(path, concat(bytesOf(c.header), std::vector<uint8_t>(ended ? 8 : 0, 1)));
    EXPECT_THAT(metaError(path), AllOf(HasSubstr(path), HasSubstr(c.expected))) << c.header;
  }
}

TEST(MetaImageErrors, TruncatedAndOverlongDataAreRefused) {
  test::ScratchDir dir;
  const std::string path = dir.file("t.mha");
  writeBytes(path, concat(bytesOf(kBase + "ElementDataFile = LOCAL\n"), {1, 2, 3}));
  EXPECT_THAT(metaError(path),
              AllOf(HasSubstr(path + ": truncated data: expected 8 bytes"), HasSubstr("found 3")));
  writeBytes(path, concat(bytesOf(kBase + "ElementDataFile = LOCAL\n"), std::vector<uint8_t>(9)));
  EXPECT_THAT(metaError(path), HasSubstr(path + ": header/size mismatch"));
  // Compressed: the stream ends early.
  std::vector<uint8_t> z = zlibBytes(std::vector<uint8_t>(8, 5));
  z.resize(z.size() - 6);
  writeBytes(path, concat(bytesOf(kBase + "CompressedData = True\nElementDataFile = LOCAL\n"), z));
  EXPECT_THAT(metaError(path), HasSubstr(path + ": truncated data"));
  // CompressedDataSize larger than the file holds.
  writeBytes(path, concat(bytesOf(kBase + "CompressedData = True\nCompressedDataSize = 500\n" +
                                  "ElementDataFile = LOCAL\n"),
                          zlibBytes(std::vector<uint8_t>(8, 5))));
  EXPECT_THAT(metaError(path),
              AllOf(HasSubstr("CompressedDataSize is 500"), HasSubstr("truncated")));
}

TEST(MetaImageErrors, SizesOverTheBudgetAreRefusedBeforeAllocating) {
  test::ScratchDir dir;
  const std::string path = dir.file("big.mha");
  writeText(path,
            "NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_FLOAT\n"
            "CompressedData = True\nElementDataFile = LOCAL\n");
  LoadOptions options = quiet();
  options.memoryBudgetBytes = uint64_t{1} << 20;
  EXPECT_THAT(metaError(path, options),
              AllOf(HasSubstr(path), HasSubstr("more than the memory budget of 1.0 MiB")));
  // Within the budget, but a zlib stream of a few bytes cannot hold it (deflate's ratio).
  writeBytes(path, concat(bytesOf("NDims = 3\nDimSize = 1000 1000 100\nElementType = MET_UCHAR\n"
                                  "CompressedData = True\nElementDataFile = LOCAL\n"),
                          zlibBytes(std::vector<uint8_t>(100, 0))));
  EXPECT_THAT(metaError(path), AllOf(HasSubstr("truncated data"), HasSubstr("1032:1")));
}

TEST(MetaImageErrors, TheDataFileMustExistAndLieInTheHeadersFolder) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.file("sub"));
  writeBytes(dir.file("outside.raw"), std::vector<uint8_t>(8, 1));
  const std::string path = dir.file("sub/v.mhd");
  writeText(path, kBase + "ElementDataFile = missing.raw\n");
  EXPECT_THAT(metaError(path), AllOf(HasSubstr(path), HasSubstr(dir.file("sub/missing.raw")),
                                     HasSubstr("does not exist")));
  writeText(path, kBase + "ElementDataFile = ../outside.raw\n");
  EXPECT_THAT(metaError(path), AllOf(HasSubstr(path + ":4: ElementDataFile"),
                                     HasSubstr("outside the header's folder")));
  writeText(path, kBase + "ElementDataFile = " + dir.file("outside.raw") + "\n");
  EXPECT_THAT(metaError(path), HasSubstr("an absolute path"));
  std::filesystem::create_symlink("../outside.raw", dir.file("sub/link.raw"));
  writeText(path, kBase + "ElementDataFile = link.raw\n");
  EXPECT_THAT(metaError(path), AllOf(HasSubstr("link.raw"), HasSubstr("symbolic link")));
}

TEST(MetaImageErrors, AHeaderOverOneMiBIsRefused) {
  test::ScratchDir dir;
  const std::string path = dir.file("long.mha");
  std::string text = kBase;
  for (int i = 0; text.size() <= (size_t{1} << 20); ++i)
    text += "Comment" + std::to_string(i) + " = padding padding padding\n";
  writeText(path, text + "ElementDataFile = LOCAL\n");
  EXPECT_THAT(metaError(path), AllOf(HasSubstr(path), HasSubstr("header longer than 1 MiB")));
}

}  // namespace
}  // namespace sw::volume
