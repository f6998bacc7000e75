// Bad input to every reader gives one sw::Error naming the file and the problem, never a
// crash, a hang or a huge allocation (the sanitizer build runs these too). Oracle: the
// message, matched by the substrings a user needs (the path, what is wrong, and the numbers
// where there are some); the expected byte counts are worked out by hand from each file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::errorOf;
using test::readBytes;
using test::writeBytes;
using test::writeText;
using testing::AllOf;
using testing::HasSubstr;

constexpr uint64_t kOneMiB = uint64_t{1} << 20;

LoadOptions smallBudget() {
  LoadOptions options = quiet();
  options.memoryBudgetBytes = kOneMiB;
  return options;
}

std::string nrrdError(const std::string& path, const LoadOptions& options = quiet()) {
  return errorOf([&] { readNrrd(path, options); });
}
std::string niftiError(const std::string& path, const LoadOptions& options = quiet()) {
  return errorOf([&] { readNifti(path, options); });
}
std::string denError(const std::string& path, const LoadOptions& options = quiet()) {
  return errorOf([&] { readDen(path, options); });
}
std::string rawError(const std::string& path, const LoadOptions& options) {
  return errorOf([&] { readRaw(path, options); });
}

std::vector<uint8_t> bytesOf(const std::string& text, size_t zeros = 0) {
  std::vector<uint8_t> bytes(text.begin(), text.end());
  bytes.resize(bytes.size() + zeros, 0);
  return bytes;
}

const std::string kUchar444 = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n";

// A one-field variation of a valid 4x4x4 uchar header with its 64 samples attached.
std::string nrrdWith(const test::ScratchDir& dir, const std::string& fields, size_t samples = 64) {
  const std::string path = dir.file("v.nrrd");
  writeBytes(path, bytesOf("NRRD0004\n" + fields + "\n", samples));
  return path;
}

TEST(FormatErrors, NrrdTruncatedRawData) {
  test::ScratchDir dir;
  const std::string path = dir.file("v.nrrd");
  writeBytes(path, bytesOf(kUchar444 + "\n", 50));
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ": truncated data"),
                                     HasSubstr("expected 64 bytes of samples, found 50")));
}

TEST(FormatErrors, NrrdHeaderSizeMismatch) {
  // A 62-byte header (blank line included) and 70 bytes where 64 samples fit: the header
  // is wrong, not the data.
  test::ScratchDir dir;
  const std::string path = dir.file("v.nrrd");
  writeBytes(path, bytesOf(kUchar444 + "\n", 70));
  EXPECT_THAT(nrrdError(path),
              AllOf(HasSubstr(path + ": header/size mismatch"), HasSubstr("the file is 132 bytes"),
                    HasSubstr("add up to 126 bytes")));
}

Volume patterned(Dims dims) {
  Volume v(SampleType::kUint16, dims, {1.0, 1.0, 1.0});
  for (int64_t i = 0; i < v.voxelCount(); ++i)
    v.samples<uint16_t>()[i] = static_cast<uint16_t>((i * 2654435761u) >> 7);
  v.finalize();
  return v;
}

TEST(FormatErrors, NrrdTruncatedAndCorruptGzipData) {
  test::ScratchDir dir;
  const std::string path = dir.file("v.nrrd");
  NrrdWriteOptions options;
  options.encoding = NrrdEncoding::kGzip;
  writeNrrd(patterned(Dims{32, 32, 32}), path, options);
  const std::vector<uint8_t> whole = readBytes(path);
  const size_t dataStart = std::string(whole.begin(), whole.end()).find("\n\n") + 2;

  std::vector<uint8_t> cut(
      whole.begin(),
      whole.begin() + static_cast<std::ptrdiff_t>(dataStart + (whole.size() - dataStart) / 2));
  writeBytes(path, cut);
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ": truncated data"),
                                     HasSubstr("expected 65536 bytes of samples"),
                                     HasSubstr("gzip data ends early")));

  std::vector<uint8_t> badCrc = whole;
  badCrc[badCrc.size() - 8] ^= 0xff;  // the gzip trailer: CRC-32, then ISIZE
  writeBytes(path, badCrc);
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ": corrupt gzip data")));

  std::vector<uint8_t> notGzip = whole;
  std::fill(notGzip.begin() + static_cast<std::ptrdiff_t>(dataStart), notGzip.end(), 'z');
  writeBytes(path, notGzip);
  EXPECT_THAT(nrrdError(path), HasSubstr(path + ": corrupt gzip data"));
}

TEST(FormatErrors, NrrdUnsupportedEncoding) {
  test::ScratchDir dir;
  for (const std::string encoding : {"hex", "bzip2", "base64"}) {
    const std::string path =
        nrrdWith(dir, "type: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: " + encoding + "\n");
    EXPECT_THAT(nrrdError(path),
                AllOf(HasSubstr(path), HasSubstr("unsupported encoding '" + encoding +
                                                 "' (supported: raw, gzip, ascii)")));
  }
}

TEST(FormatErrors, NrrdUnsupportedType) {
  test::ScratchDir dir;
  for (const std::string type : {"block", "int64", "long long", "half"}) {
    const std::string path = nrrdWith(dir, "type: " + type +
                                               "\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n"
                                               "endian: little\n");
    EXPECT_THAT(nrrdError(path),
                AllOf(HasSubstr(path), HasSubstr("unsupported type '" + type + "'")));
  }
}

TEST(FormatErrors, SizesOverTheMemoryBudgetAreRejectedBeforeAllocating) {
  // 10^15 samples: allocating first would abort with bad_alloc, not report the budget.
  test::ScratchDir dir;
  const std::string nrrd =
      nrrdWith(dir, "type: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n");
  EXPECT_THAT(nrrdError(nrrd, smallBudget()),
              AllOf(HasSubstr(nrrd), HasSubstr("100000x100000x100000"),
                    HasSubstr("memory budget of 1.0 MiB")));

  // Products that overflow 64 bits (2^96, and (2^63 - 1)^3 which wraps even 128 bits).
  for (const std::string size : {"4294967296", "9223372036854775807"}) {
    const std::string path =
        nrrdWith(dir, "type: float\ndimension: 3\nsizes: " + size + " " + size + " " + size +
                          "\nencoding: raw\n"
                          "endian: little\n");
    EXPECT_THAT(nrrdError(path, smallBudget()),
                AllOf(HasSubstr(path), HasSubstr("more than 16 EiB"), HasSubstr("memory budget")));
    EXPECT_THAT(nrrdError(path), HasSubstr("more than 16 EiB"));  // the default budget too
  }

  LoadOptions raw = smallBudget();
  raw.raw.dims = Dims{100000, 100000, 100000};
  raw.raw.type = SampleType::kUint16;
  writeBytes(dir.file("v.raw"), bytesOf("", 16));
  EXPECT_THAT(rawError(dir.file("v.raw"), raw),
              AllOf(HasSubstr(dir.file("v.raw")), HasSubstr("memory budget")));
}

TEST(FormatErrors, NrrdBadMagic) {
  test::ScratchDir dir;
  for (const std::string first : {"NRRD0009", "NRRD", "P6", "nrrd0004", ""}) {
    const std::string path = dir.file("v.nrrd");
    writeBytes(path, bytesOf(first + "\ntype: uchar\n"));
    EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ": bad magic")));
  }
  writeBytes(dir.file("empty.nrrd"), {});
  EXPECT_THAT(nrrdError(dir.file("empty.nrrd")), HasSubstr("bad magic"));
}

TEST(FormatErrors, NrrdNonPositiveSpacing) {
  test::ScratchDir dir;
  const std::string base = "type: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n";
  for (const std::string spacings : {"1 0 1", "1 1 -2", "0.0 1 1"}) {
    const std::string path = nrrdWith(dir, base + "spacings: " + spacings + "\n");
    EXPECT_THAT(nrrdError(path),
                AllOf(HasSubstr(path + ":6: spacings"), HasSubstr("must be positive and finite")));
  }
  const std::string infinite = nrrdWith(dir, base + "spacings: 1 inf 1\n");
  EXPECT_THAT(nrrdError(infinite),
              AllOf(HasSubstr(infinite + ":6: spacings"), HasSubstr("finite number")));
  const std::string zero = nrrdWith(dir, base + "space directions: (1,0,0) (0,0,0) (0,0,1)\n");
  EXPECT_THAT(nrrdError(zero),
              AllOf(HasSubstr(zero + ":6: space directions"),
                    HasSubstr("axis 1 direction '(0,0,0)'"), HasSubstr("positive, finite length")));
}

TEST(FormatErrors, NrrdMissingEndian) {
  test::ScratchDir dir;
  const std::string path =
      nrrdWith(dir, "type: ushort\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n", 128);
  EXPECT_THAT(nrrdError(path),
              AllOf(HasSubstr(path), HasSubstr("missing 'endian' field"), HasSubstr("uint16")));
  const std::string bad = nrrdWith(
      dir, "type: ushort\ndimension: 3\nsizes: 4 4 4\nencoding: raw\nendian: middle\n", 128);
  EXPECT_THAT(nrrdError(bad), AllOf(HasSubstr(bad + ":6: endian"), HasSubstr("'middle'")));
}

TEST(FormatErrors, NrrdDetachedDataFile) {
  test::ScratchDir dir;
  const std::string path = dir.file("v.nhdr");
  writeText(path, kUchar444 + "data file: nowhere.raw\n");
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path), HasSubstr(dir.file("nowhere.raw")),
                                     HasSubstr("does not exist")));
  writeText(path, kUchar444 + "data file: LIST\nslice1.raw\nslice2.raw\n");
  EXPECT_THAT(nrrdError(path),
              AllOf(HasSubstr(path), HasSubstr("LIST form"), HasSubstr("not supported")));
  writeText(path, kUchar444 + "data file: slice%03d.raw 1 4 1 2\n");
  EXPECT_THAT(nrrdError(path),
              AllOf(HasSubstr(path), HasSubstr("format-string form"), HasSubstr("not supported")));
  writeText(path, kUchar444);  // neither a data file nor the blank line of attached data
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path), HasSubstr("no blank line")));
  std::filesystem::create_directories(dir.file("folder.raw"));
  writeText(path, kUchar444 + "data file: folder.raw\n");
  EXPECT_THAT(nrrdError(path),
              AllOf(HasSubstr(dir.file("folder.raw")), HasSubstr("not a regular file")));
}

TEST(FormatErrors, NrrdGarbageNumbers) {
  test::ScratchDir dir;
  struct Case {
    std::string fields;
    std::string expected;
  };
  const std::string tail = "encoding: raw\n";
  for (const Case& c : std::vector<Case>{
           {"type: uchar\ndimension: 3\nsizes: 4 4 4abc\n",
            ":4: sizes: expected an integer, got '4abc'"},
           {"type: uchar\ndimension: 3\nsizes: 4 x 4 4\n", ":4: sizes: expected 3 sizes"},
           {"type: uchar\ndimension: 3\nsizes: 4 0 4\n", ":4: sizes: each size must be at least 1"},
           {"type: uchar\ndimension: three\nsizes: 4 4 4\n", ":3: dimension: expected an integer"},
           {"type: uchar\ndimension: 5\nsizes: 4 4 4 1 1\n", "dimension 5 is not supported"},
           {"type: uchar\ndimension: 4\nsizes: 2 4 4 2\nkinds: vector domain domain domain\n",
            ":5: kinds: axis 0 (size 2, kind 'vector') interleaves its values"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nbyte skip: 1e3\n",
            ":5: byte skip: expected an integer, got '1e3'"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nbyte skip: -2\n",
            ":5: byte skip: must be at least -1"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nline skip: -1\n",
            ":5: line skip: must be at least 0"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nspacings: 1 foo 1\n",
            ":5: spacings: expected a finite number, got 'foo'"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nspacings: 1 1\n",
            ":5: spacings: expected 3 spacings"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nspace directions: (1,0,0) (0,1) (0,0,1)\n",
            "different lengths"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nspace directions: (1,0,0) (0,1,0\n",
            "expected '(x,y,z)'"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nspacings: 1 1 1\nspace directions: (1,0,0) "
            "(0,1,0) (0,0,1)\n",
            "both 'spacings' and 'space directions'"},
           {"type: uchar\nsizes: 4 4 4\n", "missing required field 'dimension'"},
           {"type: uchar\ndimension: 3\nsizes: 4 4 4\nsizes: 4 4 4\n",
            ":5: field 'sizes' given twice"},
           {"type: uchar\ndimension: 3\nsizes 4 4 4\n", ":4: malformed header line"},
       }) {
    SCOPED_TRACE(c.fields);
    const std::string path = nrrdWith(dir, c.fields + tail);
    EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path), HasSubstr(c.expected)));
  }
  const std::string gzipSkip =
      nrrdWith(dir, "type: uchar\ndimension: 3\nsizes: 4 4 4\nbyte skip: -1\nencoding: gzip\n");
  EXPECT_THAT(nrrdError(gzipSkip),
              AllOf(HasSubstr(gzipSkip + ":5: byte skip"), HasSubstr("only with raw encoding")));
}

TEST(FormatErrors, NrrdAbsurdlyLongHeader) {
  test::ScratchDir dir;
  const std::string path = dir.file("v.nrrd");
  writeText(path, "NRRD0004\n# " + std::string(100000, 'a') + "\n" + kUchar444.substr(9) + "\n");
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ":2: header line longer than 64 KiB")));

  std::string many = "NRRD0004\n";
  while (many.size() < 1200000) many += "# a comment line that is not very long at all\n";
  writeText(path, many);
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ": header longer than 1 MiB")));

  // A single line with no newline at all, as in a binary file that happens to start "NRRD".
  writeText(path, "NRRD0004\n" + std::string(200000, 'b'));
  EXPECT_THAT(nrrdError(path), HasSubstr("header line longer than 64 KiB"));
}

TEST(FormatErrors, MissingFileAndFolder) {
  test::ScratchDir dir;
  const std::string missing = dir.file("missing.nrrd");
  EXPECT_THAT(nrrdError(missing), AllOf(HasSubstr(missing + ": cannot open")));
  EXPECT_THAT(niftiError(missing), AllOf(HasSubstr(missing + ": cannot open")));
  EXPECT_THAT(denError(missing), AllOf(HasSubstr(missing + ": cannot open")));
  LoadOptions raw = quiet();
  raw.raw.dims = Dims{2, 2, 2};
  raw.raw.type = SampleType::kUint8;
  EXPECT_THAT(rawError(missing, raw), AllOf(HasSubstr(missing + ": cannot open")));
  EXPECT_THAT(niftiError(dir.path()), AllOf(HasSubstr(dir.path() + ": not a regular file")));
}

void put16(std::vector<uint8_t>& b, size_t at, int v) {
  b[at] = static_cast<uint8_t>(v & 0xff);
  b[at + 1] = static_cast<uint8_t>((v >> 8) & 0xff);
}
void putFloat(std::vector<uint8_t>& b, size_t at, float v) {
  const auto bits = std::bit_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i)
    b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(bits >> (8 * i));
}

// A minimal valid little-endian NIfTI-1 header for a 4x4x4 uint8 image (nifti1.h offsets).
std::vector<uint8_t> niftiHeader() {
  std::vector<uint8_t> b(352, 0);
  put16(b, 0, 348);
  const int dim[8] = {3, 4, 4, 4, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put16(b, 40 + 2 * static_cast<size_t>(i), dim[i]);
  put16(b, 70, 2);  // uint8
  put16(b, 72, 8);
  for (int i = 0; i < 4; ++i) putFloat(b, 76 + 4 * static_cast<size_t>(i), 1.0f);
  putFloat(b, 108, 352.0f);
  std::memcpy(b.data() + 344, "n+1", 4);
  return b;
}

std::string niftiWith(const test::ScratchDir& dir,
                      const std::function<void(std::vector<uint8_t>&)>& change,
                      size_t samples = 64) {
  std::vector<uint8_t> file = niftiHeader();
  change(file);
  file.resize(file.size() + samples, 7);
  const std::string path = dir.file("v.nii");
  writeBytes(path, file);
  return path;
}

TEST(FormatErrors, NiftiValidBaseHeaderLoads) {
  // The base of the cases below is valid: each case breaks exactly one thing.
  test::ScratchDir dir;
  EXPECT_EQ(readNifti(niftiWith(dir, [](auto&) {}), quiet()).dims(), (Dims{4, 4, 4}));
}

TEST(FormatErrors, NiftiBadMagic) {
  test::ScratchDir dir;
  const std::string wrongSize = niftiWith(dir, [](auto& b) { put16(b, 0, 349); });
  EXPECT_THAT(niftiError(wrongSize),
              AllOf(HasSubstr(wrongSize + ": bad magic"), HasSubstr("sizeof_hdr is 349")));
  const std::string pair = niftiWith(dir, [](auto& b) { std::memcpy(b.data() + 344, "ni1", 4); });
  EXPECT_THAT(niftiError(pair),
              AllOf(HasSubstr(pair), HasSubstr(".hdr/.img pair"), HasSubstr("single-file .nii")));
  const std::string analyze = niftiWith(dir, [](auto& b) { std::memset(b.data() + 344, 0, 4); });
  EXPECT_THAT(niftiError(analyze), AllOf(HasSubstr(analyze + ": bad magic")));
  const std::string nifti2 = niftiWith(dir, [](auto& b) { put16(b, 0, 540); });
  EXPECT_THAT(niftiError(nifti2), AllOf(HasSubstr(nifti2), HasSubstr("NIfTI-2")));
}

TEST(FormatErrors, NiftiUnsupportedDatatype) {
  test::ScratchDir dir;
  struct Case {
    int code;
    std::string name;
  };
  for (const Case& c : std::vector<Case>{{128, "RGB24"},
                                         {32, "complex64"},
                                         {1024, "int64"},
                                         {2304, "RGBA32"},
                                         {1, "binary"},
                                         {9999, "unknown"}}) {
    const std::string path = niftiWith(dir, [&](auto& b) { put16(b, 70, c.code); });
    EXPECT_THAT(niftiError(path),
                AllOf(HasSubstr(path),
                      HasSubstr("unsupported datatype " + std::to_string(c.code) + " (" + c.name)));
  }
}

TEST(FormatErrors, NiftiBadPixdimAndDims) {
  test::ScratchDir dir;
  const std::string zero = niftiWith(dir, [](auto& b) { putFloat(b, 76 + 8, 0.0f); });
  EXPECT_THAT(niftiError(zero), AllOf(HasSubstr(zero), HasSubstr("pixdim[2] is 0")));
  const std::string nan =
      niftiWith(dir, [](auto& b) { putFloat(b, 76 + 4, std::numeric_limits<float>::quiet_NaN()); });
  EXPECT_THAT(niftiError(nan),
              AllOf(HasSubstr(nan), HasSubstr("pixdim[1]"), HasSubstr("non-zero and finite")));
  const std::string inf =
      niftiWith(dir, [](auto& b) { putFloat(b, 76 + 12, std::numeric_limits<float>::infinity()); });
  EXPECT_THAT(niftiError(inf), AllOf(HasSubstr(inf), HasSubstr("pixdim[3]")));
  const std::string vectors = niftiWith(dir, [](auto& b) {
    put16(b, 40, 5);
    put16(b, 50, 3);
  });
  EXPECT_THAT(niftiError(vectors), AllOf(HasSubstr(vectors), HasSubstr("dim[5] is 3")));
  const std::string rank = niftiWith(dir, [](auto& b) { put16(b, 40, 9); });
  EXPECT_THAT(niftiError(rank), AllOf(HasSubstr(rank), HasSubstr("dim[0] is 9")));
  const std::string negative = niftiWith(dir, [](auto& b) { put16(b, 44, -4); });
  EXPECT_THAT(niftiError(negative), AllOf(HasSubstr(negative), HasSubstr("dim[2] is -4")));
  const std::string offset = niftiWith(dir, [](auto& b) { putFloat(b, 108, 100.0f); });
  EXPECT_THAT(niftiError(offset), AllOf(HasSubstr(offset), HasSubstr("vox_offset is 100")));
  const std::string fraction = niftiWith(dir, [](auto& b) { putFloat(b, 108, 352.5f); });
  EXPECT_THAT(niftiError(fraction), AllOf(HasSubstr(fraction), HasSubstr("vox_offset")));
}

TEST(FormatErrors, NiftiTruncatedAndOversized) {
  test::ScratchDir dir;
  const std::string header = dir.file("short.nii");
  const std::vector<uint8_t> full = niftiHeader();
  writeBytes(header, std::vector<uint8_t>(full.begin(), full.begin() + 100));
  EXPECT_THAT(niftiError(header), AllOf(HasSubstr(header + ": truncated header"),
                                        HasSubstr("expected 348 bytes"), HasSubstr("found 100")));
  const std::string data = niftiWith(
      dir, [](auto&) {}, 40);
  EXPECT_THAT(niftiError(data), AllOf(HasSubstr(data + ": truncated data"),
                                      HasSubstr("expected 64 bytes of samples, found 40")));
  const std::string excess = niftiWith(
      dir, [](auto&) {}, 65);
  EXPECT_THAT(niftiError(excess), AllOf(HasSubstr(excess + ": header/size mismatch"),
                                        HasSubstr("the file is 417 bytes")));
  const std::string huge = niftiWith(dir, [](auto& b) {
    for (int i = 1; i <= 3; ++i) put16(b, 40 + 2 * static_cast<size_t>(i), 32767);
  });
  EXPECT_THAT(niftiError(huge, smallBudget()),
              AllOf(HasSubstr(huge), HasSubstr("32767x32767x32767"), HasSubstr("memory budget")));
}

std::string writeGz(const test::ScratchDir& dir, const std::string& name,
                    const std::vector<uint8_t>& bytes) {
  writeBytes(dir.file(name), bytes);
  return dir.file(name);
}

TEST(FormatErrors, NiftiGzipTruncated) {
  test::ScratchDir dir;
  std::vector<uint8_t> file = niftiHeader();
  file.resize(file.size() + 64, 7);
  const std::vector<uint8_t> whole = gzipBytes(file);
  EXPECT_EQ(readNifti(writeGz(dir, "valid.nii.gz", whole), quiet()).dims(), (Dims{4, 4, 4}));

  const std::string headerOnly = dir.file("header-only.nii.gz");
  writeBytes(headerOnly, gzipBytes(niftiHeader()));
  EXPECT_THAT(niftiError(headerOnly), AllOf(HasSubstr(headerOnly + ": truncated data"),
                                            HasSubstr("expected 64 bytes of samples, found 0")));

  // Header and samples as two gzip members, the second cut in half: the gzip data itself
  // ends early. The samples vary so that deflate stores them nearly byte for byte.
  std::vector<uint8_t> samples(64);
  for (size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<uint8_t>(i * 97 + 13);
  const std::vector<uint8_t> second = gzipBytes(samples);
  std::vector<uint8_t> joined = gzipBytes(niftiHeader());
  joined.insert(joined.end(), second.begin(), second.begin() + 30);
  const std::string cut = dir.file("cut.nii.gz");
  writeBytes(cut, joined);
  EXPECT_THAT(niftiError(cut), AllOf(HasSubstr(cut + ": truncated data: expected 64 bytes"),
                                     HasSubstr("gzip data ends early")));

  const std::string garbage = dir.file("garbage.nii.gz");
  std::vector<uint8_t> broken = whole;
  std::fill(broken.begin() + 10, broken.end(), 0xff);  // keep the magic, break the rest
  writeBytes(garbage, broken);
  EXPECT_THAT(niftiError(garbage), AllOf(HasSubstr(garbage + ": corrupt gzip data")));
}

// A .den header (little endian) for a map of nx x ny x nz with the given map_length.
std::vector<uint8_t> denFile(int version, int nx, int ny, int nz, int64_t mapLength,
                             size_t samples) {
  // Sized once: GCC 12 at -O3 misreports resize() of a 62-byte vector (-Warray-bounds).
  std::vector<uint8_t> b(62 + samples, 9);
  std::fill_n(b.begin(), 62, uint8_t{0});
  put16(b, 0, version);
  put16(b, 50, nx);
  put16(b, 52, ny);
  put16(b, 54, nz);
  for (int i = 0; i < 4; ++i)
    b[58 + static_cast<size_t>(i)] =
        static_cast<uint8_t>(static_cast<uint64_t>(mapLength) >> (8 * i));
  return b;
}

TEST(FormatErrors, NrrdDetachedDataMustLieInTheHeadersFolder) {
  // A header from elsewhere must not make the renderer read (and show) any file it can name.
  test::ScratchDir dir;
  std::filesystem::create_directories(dir.file("sub/inner"));
  writeBytes(dir.file("outside.raw"), bytesOf("", 64));
  writeBytes(dir.file("sub/inner/d.raw"), bytesOf("", 64));
  const std::string path = dir.file("sub/v.nhdr");
  for (const std::string name : {"../outside.raw", "inner/../../outside.raw", "./../outside.raw"}) {
    writeText(path, kUchar444 + "data file: " + name + "\n");
    EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ":6: data file"), HasSubstr(name),
                                       HasSubstr("outside the header's folder")));
  }
  writeText(path, kUchar444 + "data file: " + dir.file("outside.raw") + "\n");
  EXPECT_THAT(nrrdError(path),
              AllOf(HasSubstr(path + ":6: data file"), HasSubstr("an absolute path")));
  writeText(path, kUchar444 + "data file: /etc/passwd\n");
  EXPECT_THAT(nrrdError(path), HasSubstr("an absolute path"));
  // A symbolic link in the folder that leads out of it is refused too.
  std::filesystem::create_symlink("../outside.raw", dir.file("sub/link.raw"));
  writeText(path, kUchar444 + "data file: link.raw\n");
  EXPECT_THAT(nrrdError(path), AllOf(HasSubstr(path + ":6: data file"), HasSubstr("link.raw"),
                                     HasSubstr("outside the header's folder")));
  // Below the folder is fine, and so is a link that stays inside it.
  writeText(path, kUchar444 + "data file: inner/d.raw\n");
  EXPECT_EQ(readNrrd(path, quiet()).dims(), (Dims{4, 4, 4}));
  std::filesystem::create_symlink("inner/d.raw", dir.file("sub/near.raw"));
  writeText(path, kUchar444 + "data file: near.raw\n");
  EXPECT_EQ(readNrrd(path, quiet()).dims(), (Dims{4, 4, 4}));
}

TEST(FormatErrors, NrrdHeaderOverOneMiBEndingAtALineEndIsReportedAsTooLong) {
  // 9 + 131071 * 8 = 2^20 + 1 bytes: the part read ends exactly at a newline, which once
  // looked like a complete header without its fields ("missing required field").
  test::ScratchDir dir;
  const std::string path = dir.file("v.nrrd");
  std::string text = "NRRD0004\n";
  for (int i = 0; i < 131071; ++i) text += "# aaaaa\n";
  ASSERT_EQ(text.size(), kOneMiB + 1);
  writeText(path, text + kUchar444.substr(9) + "\n");
  EXPECT_THAT(nrrdError(path), HasSubstr(path + ": header longer than 1 MiB"));
}

// The sw::Error of load() run in a child process, and that child's peak resident memory.
struct ChildLoad {
  std::string message;
  long maxRssKiB = -1;
};
ChildLoad loadInChild(const std::function<void()>& load) {
  const test::ChildResult child = test::runInChild([&] {
    std::string message = "no sw::Error";
    try {
      load();
    } catch (const Error& e) {
      message = e.what();
    }
    struct rusage usage {};
    ::getrusage(RUSAGE_SELF, &usage);
    return std::to_string(usage.ru_maxrss) + "|" + message;
  });
  ChildLoad result;
  const size_t bar = child.output.find('|');
  if (!child.exited() || bar == std::string::npos) {
    result.message = "the child died: " + child.output;
    return result;
  }
  result.maxRssKiB = std::stol(child.output.substr(0, bar));
  result.message = child.output.substr(bar + 1);
  return result;
}

TEST(FormatErrors, TinyGzipFilesClaimingHugeVolumesAreRefusedBeforeAllocating) {
  // A ~100-byte gzip file whose header claims 1024^3 voxels (1 GiB): deflate expands at most
  // 1032:1, so the data cannot be there; the volume must not be allocated and zero-filled
  // first. Peak memory is bounded generously (200 MB; the volume alone would be 1 GiB).
  test::ScratchDir dir;
  const std::string nrrd = dir.file("huge.nrrd");
  std::vector<uint8_t> file =
      bytesOf("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n");
  const std::vector<uint8_t> packed = gzipBytes(std::vector<uint8_t>(64, 0));
  file.insert(file.end(), packed.begin(), packed.end());
  writeBytes(nrrd, file);
  const ChildLoad fromNrrd = loadInChild([&] { readNrrd(nrrd, quiet()); });
  EXPECT_THAT(fromNrrd.message, AllOf(HasSubstr(nrrd + ": truncated data: expected 1073741824"),
                                      HasSubstr("at most")));
  EXPECT_GT(fromNrrd.maxRssKiB, 0);
  EXPECT_LT(fromNrrd.maxRssKiB, 200 * 1024);

  std::vector<uint8_t> header = niftiHeader();
  for (int axis = 1; axis <= 3; ++axis) put16(header, 40 + 2 * static_cast<size_t>(axis), 1024);
  header.resize(header.size() + 64, 0);
  const std::string nifti = dir.file("huge.nii.gz");
  writeBytes(nifti, gzipBytes(header));
  const ChildLoad fromNifti = loadInChild([&] { readNifti(nifti, quiet()); });
  EXPECT_THAT(fromNifti.message, AllOf(HasSubstr(nifti + ": truncated data: expected 1073741824"),
                                       HasSubstr("at most")));
  EXPECT_GT(fromNifti.maxRssKiB, 0);
  EXPECT_LT(fromNifti.maxRssKiB, 200 * 1024);

  // The same for a compressed MetaImage file, and for NRRD ascii data too short for its
  // values (each needs a character and a separator).
  const std::string mha = dir.file("huge.mha");
  std::vector<uint8_t> meta = bytesOf(
      "NDims = 3\nDimSize = 1024 1024 1024\nElementType = MET_UCHAR\nCompressedData = True\n"
      "ElementDataFile = LOCAL\n");
  meta.insert(meta.end(), packed.begin(), packed.end());
  writeBytes(mha, meta);
  const ChildLoad fromMeta = loadInChild([&] { readMetaImage(mha, quiet()); });
  EXPECT_THAT(fromMeta.message, AllOf(HasSubstr(mha + ": truncated data: expected 1073741824"),
                                      HasSubstr("at most")));
  EXPECT_GT(fromMeta.maxRssKiB, 0);
  EXPECT_LT(fromMeta.maxRssKiB, 200 * 1024);
  const std::string ascii = dir.file("huge-ascii.nrrd");
  writeBytes(ascii, bytesOf("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1024\n"
                            "encoding: ascii\n\n1 2 3\n"));
  const ChildLoad fromAscii = loadInChild([&] { readNrrd(ascii, quiet()); });
  EXPECT_THAT(fromAscii.message,
              HasSubstr(ascii + ": truncated data: 1073741824 values written as text"));
  EXPECT_GT(fromAscii.maxRssKiB, 0);
  EXPECT_LT(fromAscii.maxRssKiB, 200 * 1024);

  // Data that is plausible for its size but ends early: memory grows with the data, not
  // with the claim (1 MiB of random bytes could decode to 1 GiB, but holds only 1 MiB).
  std::vector<uint8_t> noise(kOneMiB);
  uint32_t state = 12345;
  for (uint8_t& b : noise) {
    state = state * 1664525u + 1013904223u;
    b = static_cast<uint8_t>(state >> 24);
  }
  file = bytesOf("NRRD0004\ntype: uchar\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n");
  const std::vector<uint8_t> noisy = gzipBytes(noise);
  file.insert(file.end(), noisy.begin(), noisy.end());
  writeBytes(nrrd, file);
  const ChildLoad partial = loadInChild([&] { readNrrd(nrrd, quiet()); });
  EXPECT_THAT(partial.message, HasSubstr(nrrd + ": truncated data: expected 1073741824 bytes of "
                                                "samples, found 1048576"));
  EXPECT_LT(partial.maxRssKiB, 200 * 1024);
}

TEST(FormatErrors, DenErrors) {
  test::ScratchDir dir;
  const std::string path = dir.file("v.den");
  writeBytes(path, denFile(1, 4, 4, 4, 64, 64));
  EXPECT_EQ(readDen(path, quiet()).dims(), (Dims{4, 4, 4}));  // the valid base

  writeBytes(path, denFile(2, 4, 4, 4, 64, 64));
  EXPECT_THAT(denError(path), AllOf(HasSubstr(path + ": bad magic"), HasSubstr(".den")));
  writeBytes(path, denFile(1, 4, 4, 4, 65, 64));
  EXPECT_THAT(denError(path), AllOf(HasSubstr(path + ": inconsistent header"),
                                    HasSubstr("map_length is 65"), HasSubstr("4x4x4")));
  writeBytes(path, denFile(1, 4, -4, 4, -64, 64));
  EXPECT_THAT(denError(path), AllOf(HasSubstr(path + ": inconsistent header")));
  writeBytes(path, denFile(1, 4, 4, 4, 64, 10));
  EXPECT_THAT(denError(path), AllOf(HasSubstr(path + ": truncated data"),
                                    HasSubstr("expected 64 bytes of samples, found 10")));
  writeBytes(path, denFile(1, 4, 4, 4, 64, 80));
  EXPECT_THAT(denError(path), AllOf(HasSubstr(path + ": header/size mismatch")));
  const std::vector<uint8_t> den = denFile(1, 4, 4, 4, 64, 0);
  writeBytes(path, std::vector<uint8_t>(den.begin(), den.begin() + 30));
  EXPECT_THAT(denError(path), AllOf(HasSubstr(path + ": truncated header"),
                                    HasSubstr("expected 62 bytes"), HasSubstr("found 30")));
  writeBytes(path, denFile(1, 1000, 1000, 1000, 1000000000, 0));
  EXPECT_THAT(denError(path, smallBudget()),
              AllOf(HasSubstr(path), HasSubstr("1000x1000x1000"), HasSubstr("memory budget")));
}

TEST(FormatErrors, RawErrors) {
  test::ScratchDir dir;
  const std::string path = dir.file("v.raw");
  LoadOptions options = quiet();
  options.raw.dims = Dims{4, 4, 4};
  options.raw.type = SampleType::kUint16;
  options.raw.headerBytes = 10;
  for (const size_t size : {size_t{100}, size_t{139}, size_t{139 + 2}}) {
    writeBytes(path, std::vector<uint8_t>(size, 1));
    EXPECT_THAT(rawError(path, options),
                AllOf(HasSubstr(path + ": header/size mismatch"),
                      HasSubstr("the file is " + std::to_string(size) + " bytes"),
                      HasSubstr("(128 bytes) need 138 bytes")));
  }
  writeBytes(path, std::vector<uint8_t>(138, 1));
  EXPECT_EQ(readRaw(path, options).dims(), (Dims{4, 4, 4}));  // the exact size loads

  LoadOptions noDims = quiet();
  noDims.raw.type = SampleType::kUint8;
  EXPECT_THAT(rawError(path, noDims), AllOf(HasSubstr(path), HasSubstr("--raw-dims")));
  LoadOptions flat = options;
  flat.raw.spacing = glm::dvec3(1.0, 0.0, 1.0);
  EXPECT_THAT(rawError(path, flat), AllOf(HasSubstr(path), HasSubstr("--raw-spacing")));
  LoadOptions huge = options;
  huge.raw.dims = Dims{std::numeric_limits<int64_t>::max(), 3, 3};
  EXPECT_THAT(rawError(path, huge), AllOf(HasSubstr(path), HasSubstr("more than 16 EiB")));
}

}  // namespace
}  // namespace sw::volume
