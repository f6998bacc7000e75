// Tests of describeVolume and streamSamples, the path that uploads a volume without holding
// it. The oracle throughout is loadVolume itself (whose own tests check it against values
// chosen by hand): a description must carry loadVolume's type, dims, spacing and info; the
// concatenated chunks must equal loadVolume(...).data() byte for byte (no tolerance: both
// convert with the same code, so even float32 from float64 is bit-identical); a volume
// rebuilt from the description, the chunks and finishVolume must equal the loaded one in
// every field; and every bad file must give loadVolume's error message, word for word.
// Inputs are written here byte by byte with the test's own encoders, in every format, stored
// type, byte order and encoding the readers support.
#include "volume/volume_stream.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <new>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume/synthetic.h"
#include "volume/volume_description.h"
#include "volume/volume_loader.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using test::writeBytes;
using test::writeText;
using testing::HasSubstr;

// Stored sample types as the test encodes them, with their names in NRRD and codes in NIfTI.
struct TypeCase {
  const char* name;  // also the NRRD type name
  int niftiCode;
  size_t width;
  bool isFloat;
  bool isSigned;
  bool converts;  // to float32 when loaded
};

const TypeCase kTypes[] = {
    {"uint8", 2, 1, false, false, false},   {"uint16", 512, 2, false, false, false},
    {"float", 16, 4, true, true, false},    {"int8", 256, 1, false, true, true},
    {"int16", 4, 2, false, true, true},     {"int32", 8, 4, false, true, true},
    {"uint32", 768, 4, false, false, true}, {"double", 64, 8, true, true, true},
};

// Sample i of a volume of type t: neighbours differ, every byte of the width is used, signed
// types go negative, and every value is exact in float32 (so converted types load exactly).
double sampleValue(const TypeCase& t, size_t i) {
  const double k = static_cast<double>(i);
  if (t.isFloat) return (k - 29.0) * 0.375 + (i % 5 == 0 ? 1e-3 : 0.0) * k;
  const double span = t.width == 1 ? 256.0 : (t.width == 2 ? 65536.0 : 16777216.0);
  const double u = std::fmod(k * 4099.0 + 258.0, span);
  return t.isSigned ? u - span / 2.0 : u;
}

void appendBits(std::vector<uint8_t>& out, uint64_t bits, size_t width, bool big) {
  for (size_t b = 0; b < width; ++b) {
    const size_t shift = 8 * (big ? width - 1 - b : b);
    out.push_back(static_cast<uint8_t>(bits >> shift));
  }
}

std::vector<uint8_t> encodeSamples(const TypeCase& t, size_t count, bool big) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i < count; ++i) {
    const double v = sampleValue(t, i);
    uint64_t bits = 0;
    if (t.isFloat && t.width == 4) {
      bits = std::bit_cast<uint32_t>(static_cast<float>(v));
    } else if (t.isFloat) {
      bits = std::bit_cast<uint64_t>(v);
    } else {
      bits = static_cast<uint64_t>(static_cast<int64_t>(v));
    }
    appendBits(out, bits, t.width, big);
  }
  return out;
}

std::vector<uint8_t> concat(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<uint8_t> textBytes(const std::string& text) { return {text.begin(), text.end()}; }

// The error message `action` throws, or "" when it throws none.
std::string errorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

struct Streamed {
  std::vector<uint8_t> bytes;
  std::vector<size_t> chunkSizes;
  SampleReport report;
};

Streamed streamAll(const VolumeDescription& description, const LoadOptions& options,
                   size_t chunkBytes) {
  Streamed streamed;
  streamed.report =
      streamSamples(description, options, chunkBytes, [&](const void* data, size_t bytes) {
        const auto* p = static_cast<const uint8_t*>(data);
        streamed.bytes.insert(streamed.bytes.end(), p, p + bytes);
        streamed.chunkSizes.push_back(bytes);
      });
  return streamed;
}

// The chunk contract: every chunk exactly chunkBytes except the last, which is not empty and
// at most chunkBytes; so every chunk is within the bound the uploader sized its buffers for.
void expectChunkSizes(const std::vector<size_t>& sizes, size_t chunkBytes, uint64_t total) {
  ASSERT_FALSE(sizes.empty());
  uint64_t sum = 0;
  for (size_t i = 0; i < sizes.size(); ++i) {
    sum += sizes[i];
    if (i + 1 < sizes.size()) {
      ASSERT_EQ(sizes[i], chunkBytes) << "chunk " << i;
    } else {
      ASSERT_GT(sizes[i], 0u);
      ASSERT_LE(sizes[i], chunkBytes);
    }
  }
  EXPECT_EQ(sum, total);
}

void expectSameInfo(const VolumeInfo& actual, const VolumeInfo& expected) {
  EXPECT_EQ(actual.source, expected.source);
  EXPECT_EQ(actual.format, expected.format);
  EXPECT_EQ(actual.orientation, expected.orientation);
  EXPECT_EQ(actual.note, expected.note);
}

// Chunk sizes: a single byte and 7 (every sample straddles chunks), a page, and more than
// the whole volume (one chunk; SIZE_MAX shows the buffer is not sized by the request).
std::vector<size_t> chunkSizesFor(uint64_t byteSize) {
  return {1, 7, 4096, static_cast<size_t>(byteSize) + 1, std::numeric_limits<size_t>::max()};
}

// The whole oracle for one readable spec: describe equals load, and streaming then
// rebuilding equals load.
void expectStreamsAsLoaded(const std::string& spec, const LoadOptions& options,
                           std::vector<size_t> chunkSizes = {}) {
  const Volume loaded = loadVolume(spec, options);
  const VolumeDescription description = describeVolume(spec, options);
  EXPECT_EQ(description.spec, spec);
  EXPECT_FALSE(description.synthetic);
  ASSERT_EQ(description.type, loaded.type());
  ASSERT_EQ(description.dims, loaded.dims());
  EXPECT_EQ(description.spacing, loaded.spacing());
  ASSERT_EQ(description.byteSize(), loaded.byteSize());
  // No NaN, Inf or float64 overflow here: the description's info is the loaded info.
  expectSameInfo(description.info, loaded.info);

  if (chunkSizes.empty()) chunkSizes = chunkSizesFor(loaded.byteSize());
  for (const size_t chunkBytes : chunkSizes) {
    SCOPED_TRACE("chunkBytes " + std::to_string(chunkBytes));
    const Streamed streamed = streamAll(description, options, chunkBytes);
    expectChunkSizes(streamed.chunkSizes, chunkBytes, loaded.byteSize());
    ASSERT_EQ(streamed.bytes.size(), loaded.byteSize());
    EXPECT_EQ(std::memcmp(streamed.bytes.data(), loaded.data(), loaded.byteSize()), 0);
  }
}

// --- NRRD: every stored type, both byte orders, raw / gzip / two gzip members, attached
// and detached. ---

enum class Encoding { kRaw, kGzip, kGzipTwoMembers };

using NrrdParam = std::tuple<TypeCase, bool, Encoding, bool>;

class VolumeStreamNrrd : public testing::TestWithParam<NrrdParam> {};

std::vector<uint8_t> encoded(const std::vector<uint8_t>& samples, Encoding encoding) {
  switch (encoding) {
    case Encoding::kRaw:
      return samples;
    case Encoding::kGzip:
      return gzipBytes(samples);
    case Encoding::kGzipTwoMembers: {
      // Split inside a sample, so that the member boundary falls mid-sample too.
      const auto middle = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2 + 1);
      return concat(gzipBytes({samples.begin(), middle}), gzipBytes({middle, samples.end()}));
    }
  }
  return {};
}

// Writes a 3-D NRRD of `dims` and returns the header's path.
std::string writeNrrdFile(const test::ScratchDir& dir, const TypeCase& t, bool big,
                          Encoding encoding, bool detached, int64_t nx, int64_t ny, int64_t nz) {
  const size_t count = static_cast<size_t>(nx * ny * nz);
  const std::vector<uint8_t> data = encoded(encodeSamples(t, count, big), encoding);
  std::string header = std::string("NRRD0004\ntype: ") + t.name +
                       "\ndimension: 3\nsizes: " + std::to_string(nx) + " " + std::to_string(ny) +
                       " " + std::to_string(nz) +
                       "\nspacings: 0.5 1.25 3\nspace origin: (1,2,3)\nencoding: " +
                       (encoding == Encoding::kRaw ? "raw" : "gzip") +
                       "\nendian: " + (big ? "big" : "little") + "\n";
  if (detached) {
    const std::string dataName = encoding == Encoding::kRaw ? "vol.raw" : "vol.raw.gz";
    writeBytes(dir.file(dataName), data);
    writeText(dir.file("vol.nhdr"), header + "data file: " + dataName + "\n");
    return dir.file("vol.nhdr");
  }
  writeBytes(dir.file("vol.nrrd"), concat(textBytes(header + "\n"), data));
  return dir.file("vol.nrrd");
}

TEST_P(VolumeStreamNrrd, DescribesAndStreamsAsLoaded) {
  const auto [type, big, encoding, detached] = GetParam();
  test::ScratchDir dir;
  const std::string path = writeNrrdFile(dir, type, big, encoding, detached, 7, 5, 3);
  expectStreamsAsLoaded(path, quiet());
  const VolumeDescription description = describeVolume(path, quiet());
  EXPECT_EQ(description.info.format, "nrrd");
  EXPECT_EQ(
      description.source.path,
      dir.file(detached ? (encoding == Encoding::kRaw ? "vol.raw" : "vol.raw.gz") : "vol.nrrd"));
  EXPECT_EQ(description.info.note.find("converted to float32") != std::string::npos, type.converts);
}

std::string nrrdName(const testing::TestParamInfo<NrrdParam>& info) {
  const auto [type, big, encoding, detached] = info.param;
  const char* encodingName = encoding == Encoding::kRaw    ? "raw"
                             : encoding == Encoding::kGzip ? "gzip"
                                                           : "gzip2";
  return std::string(type.name) + "_" + (big ? "big" : "little") + "_" + encodingName + "_" +
         (detached ? "detached" : "attached");
}

INSTANTIATE_TEST_SUITE_P(AllCombinations, VolumeStreamNrrd,
                         testing::Combine(testing::ValuesIn(kTypes), testing::Bool(),
                                          testing::Values(Encoding::kRaw, Encoding::kGzip,
                                                          Encoding::kGzipTwoMembers),
                                          testing::Bool()),
                         nrrdName);

TEST(VolumeStreamNrrdExtras, ByteAndLineSkipsFourDAndSpaceDirections) {
  // The header facts that move where samples start or what info says: a decoded byte skip
  // in gzip data, line skip, byte skip -1, a 4-D header and space directions.
  test::ScratchDir dir;
  const TypeCase& u16 = kTypes[1];
  const std::vector<uint8_t> samples = encodeSamples(u16, 4 * 3 * 2, true);
  const std::string common = "NRRD0005\ntype: ushort\nendian: big\n";
  writeBytes(dir.file("gzip_skip.nrrd"),
             concat(textBytes(common + "dimension: 3\nsizes: 4 3 2\nencoding: gzip\n"
                                       "byte skip: 5\n\n"),
                    gzipBytes(concat({1, 2, 3, 4, 5}, samples))));
  writeBytes(dir.file("line_skip.nrrd"),
             concat(textBytes(common + "dimension: 3\nsizes: 4 3 2\nencoding: raw\n"
                                       "line skip: 2\n\nfirst\nsecond\n"),
                    samples));
  writeBytes(dir.file("tail.nrrd"),
             concat(textBytes(common + "dimension: 4\nsizes: 1 4 3 2\nencoding: raw\n"
                                       "byte skip: -1\n\njunk"),
                    samples));
  writeBytes(dir.file("directions.nrrd"),
             concat(textBytes(common + "dimension: 3\nsizes: 4 3 2\nencoding: raw\n"
                                       "space: RAS\nspace directions: (0,2,0) (3,0,0) none\n\n"),
                    samples));
  for (const char* name : {"gzip_skip.nrrd", "line_skip.nrrd", "tail.nrrd", "directions.nrrd"}) {
    SCOPED_TRACE(name);
    expectStreamsAsLoaded(dir.file(name), quiet());
  }
}

TEST(VolumeStreamNrrdExtras, VolumesLargerThanTheReadersChunk) {
  // 5.2 MB of float64 (652k samples, converted to float32): more than the reader's 4 MiB
  // piece of stored bytes, streamed in chunks that never line up with its pieces.
  test::ScratchDir dir;
  const TypeCase& f64 = kTypes[7];
  for (const Encoding encoding : {Encoding::kRaw, Encoding::kGzipTwoMembers}) {
    SCOPED_TRACE(encoding == Encoding::kRaw ? "raw" : "gzip");
    const std::string path = writeNrrdFile(dir, f64, true, encoding, false, 161, 150, 27);
    expectStreamsAsLoaded(path, quiet(), {4093, (size_t{1} << 20) + 3, size_t{64} << 20});
  }
}

// --- NIfTI .nii and .nii.gz, every datatype, both byte orders. ---

void putBits(std::vector<uint8_t>& bytes, size_t offset, uint64_t bits, size_t width, bool big) {
  for (size_t b = 0; b < width; ++b) {
    const size_t shift = 8 * (big ? width - 1 - b : b);
    bytes[offset + b] = static_cast<uint8_t>(bits >> shift);
  }
}

// The 348-byte NIfTI-1 header (offsets of nifti1.h) and the 4-byte extension flag.
std::vector<uint8_t> niftiHeader(const TypeCase& t, bool big, int nx, int ny, int nz) {
  std::vector<uint8_t> b(352, 0);
  const auto i16 = [&](size_t offset, int value) {
    putBits(b, offset, static_cast<uint16_t>(value), 2, big);
  };
  const auto f32 = [&](size_t offset, float value) {
    putBits(b, offset, std::bit_cast<uint32_t>(value), 4, big);
  };
  putBits(b, 0, 348, 4, big);  // sizeof_hdr
  const int dim[8] = {3, nx, ny, nz, 1, 1, 1, 1};
  for (size_t i = 0; i < 8; ++i) i16(40 + 2 * i, dim[i]);
  i16(70, t.niftiCode);
  i16(72, static_cast<int>(8 * t.width));
  const float pixdim[4] = {-1.0f, 0.75f, 1.5f, 2.0f};  // qfac -1 shows in the orientation
  for (size_t i = 0; i < 4; ++i) f32(76 + 4 * i, pixdim[i]);
  f32(108, 352.0f);  // vox_offset
  f32(112, 2.0f);    // scl_slope, reported in the note
  b[123] = 2;        // mm
  i16(252, 1);       // qform_code
  f32(256, 0.5f);    // quatern_b
  std::memcpy(b.data() + 344, "n+1", 4);
  return b;
}

using NiftiParam = std::tuple<TypeCase, bool, bool>;

class VolumeStreamNifti : public testing::TestWithParam<NiftiParam> {};

TEST_P(VolumeStreamNifti, DescribesAndStreamsAsLoaded) {
  const auto [type, big, gz] = GetParam();
  test::ScratchDir dir;
  const std::vector<uint8_t> file =
      concat(niftiHeader(type, big, 6, 5, 4), encodeSamples(type, 6 * 5 * 4, big));
  const std::string path = dir.file(gz ? "vol.nii.gz" : "vol.nii");
  writeBytes(path, gz ? gzipBytes(file) : file);
  expectStreamsAsLoaded(path, quiet());
  EXPECT_EQ(describeVolume(path, quiet()).info.format, "nifti");
}

std::string niftiName(const testing::TestParamInfo<NiftiParam>& info) {
  const auto [type, big, gz] = info.param;
  return std::string(type.name) + "_" + (big ? "big" : "little") + (gz ? "_gz" : "");
}

INSTANTIATE_TEST_SUITE_P(AllCombinations, VolumeStreamNifti,
                         testing::Combine(testing::ValuesIn(kTypes), testing::Bool(),
                                          testing::Bool()),
                         niftiName);

// --- VolPack .den and headerless raw. ---

// A .den file as denfile.c lays it out: 29 int16 then the int32 map_length, then samples.
std::vector<uint8_t> denFile(bool big, int nx, int ny, int nz) {
  std::vector<uint8_t> bytes;
  const auto i16 = [&](int value) { appendBits(bytes, static_cast<uint16_t>(value), 2, big); };
  i16(1);  // map_version
  for (int triple = 0; triple < 9; ++triple) {
    const int scale = triple < 6 ? 2 : 1;  // orig_* and extr_* describe the original
    if (triple % 3 == 0) i16(0), i16(0), i16(0);
    if (triple % 3 == 1) i16(scale * nx - 1), i16(scale * ny - 1), i16(nz - 1);
    if (triple % 3 == 2) i16(scale * nx), i16(scale * ny), i16(nz);
  }
  i16(1);  // map_warps
  appendBits(bytes, static_cast<uint32_t>(nx * ny * nz), 4, big);
  return concat(bytes, encodeSamples(kTypes[0], static_cast<size_t>(nx * ny * nz), big));
}

TEST(VolumeStreamDen, BothHeaderByteOrders) {
  test::ScratchDir dir;
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big" : "little");
    writeBytes(dir.file("vol.den"), denFile(big, 9, 7, 5));
    expectStreamsAsLoaded(dir.file("vol.den"), quiet());
  }
}

TEST(VolumeStreamRaw, EveryTypeByteOrderAndOffset) {
  test::ScratchDir dir;
  const struct {
    SampleType type;
    const TypeCase& stored;
  } types[] = {{SampleType::kUint8, kTypes[0]},
               {SampleType::kUint16, kTypes[1]},
               {SampleType::kFloat32, kTypes[2]}};
  for (const auto& t : types) {
    for (const bool big : {false, true}) {
      for (const uint64_t offset : {uint64_t{0}, uint64_t{13}}) {
        SCOPED_TRACE(std::string(t.stored.name) + (big ? " big" : " little") + " offset " +
                     std::to_string(offset));
        LoadOptions options = quiet();
        options.raw.dims = Dims{8, 6, 5};
        options.raw.type = t.type;
        options.raw.byteOrder = big ? ByteOrder::kBig : ByteOrder::kLittle;
        options.raw.headerBytes = offset;
        options.raw.spacing = glm::dvec3(0.25, 0.5, 4.0);
        writeBytes(dir.file("vol.raw"), concat(std::vector<uint8_t>(offset, 0xee),
                                               encodeSamples(t.stored, 8 * 6 * 5, big)));
        expectStreamsAsLoaded(dir.file("vol.raw"), options);
      }
    }
  }
}

// --- Errors: a bad file gives loadVolume's message whether describing or streaming. ---

// The error of describing then streaming (in chunks of chunkBytes), or "" for none.
std::string streamError(const std::string& spec, const LoadOptions& options, size_t chunkBytes) {
  return errorOf([&] {
    const VolumeDescription description = describeVolume(spec, options);
    streamAll(description, options, chunkBytes);
  });
}

TEST(VolumeStreamErrors, EveryTruncationGivesTheLoadingError) {
  // Every length of each file from 0 bytes to one short, streamed in single bytes, odd
  // chunks and pages: the first error, and its text, are loadVolume's. For gzip files most
  // errors come while streaming, after chunks were sent (describing cannot know). Single
  // bytes also test that what the gzip decoder yields before the cut does not depend on
  // the size of the reads. A gzip file cut in its last bytes (the 8-byte trailer, the
  // end-of-block code after the last sample) still has all its samples and loads; then it
  // must stream, and equal the loaded volume.
  test::ScratchDir dir;
  const TypeCase& i16 = kTypes[4];
  const TypeCase& f64 = kTypes[7];
  const std::vector<uint8_t> nifti =
      concat(niftiHeader(f64, true, 4, 3, 3), encodeSamples(f64, 4 * 3 * 3, true));
  writeNrrdFile(dir, i16, true, Encoding::kGzipTwoMembers, false, 7, 5, 3);
  const std::vector<uint8_t> nrrdGzip = test::readBytes(dir.file("vol.nrrd"));
  writeNrrdFile(dir, f64, false, Encoding::kRaw, false, 4, 3, 2);
  const std::vector<uint8_t> nrrdRaw = test::readBytes(dir.file("vol.nrrd"));
  const struct {
    const char* name;
    std::vector<uint8_t> bytes;
    bool gzip;  // its samples are gzip data, ending with the file
  } files[] = {{"t.nii.gz", gzipBytes(nifti), true},
               {"t.nii", nifti, false},
               {"t.nrrd", nrrdGzip, true},
               {"r.nrrd", nrrdRaw, false},
               {"t.den", denFile(false, 5, 4, 3), false}};
  int streamingErrors = 0;
  for (const auto& file : files) {
    for (size_t length = 0; length < file.bytes.size(); ++length) {
      SCOPED_TRACE(std::string(file.name) + " cut to " + std::to_string(length) + " bytes");
      const std::string path = dir.file(file.name);
      writeBytes(path,
                 {file.bytes.begin(), file.bytes.begin() + static_cast<std::ptrdiff_t>(length)});
      const std::string loadError = errorOf([&] { loadVolume(path, quiet()); });
      if (loadError.empty()) {
        ASSERT_TRUE(file.gzip);  // only gzip files, cut near their end, may load
        ASSERT_GT(length + 16, file.bytes.size());
        expectStreamsAsLoaded(path, quiet(), {1, 7, 4096});
        continue;
      }
      for (const size_t chunkBytes : {size_t{1}, size_t{7}, size_t{4096}})
        ASSERT_EQ(streamError(path, quiet(), chunkBytes), loadError);
      if (errorOf([&] { describeVolume(path, quiet()); }).empty()) ++streamingErrors;
    }
  }
  EXPECT_GT(streamingErrors, 100);  // the gzip cuts inside the samples, found by streaming
}

TEST(VolumeStreamErrors, RawTruncatedOrWithWrongOptions) {
  test::ScratchDir dir;
  writeBytes(dir.file("vol.raw"), std::vector<uint8_t>(100, 7));
  LoadOptions options = quiet();
  options.raw.dims = Dims{5, 5, 2};
  options.raw.type = SampleType::kUint16;  // 100 bytes are needed, so 99 is one short
  for (const uint64_t offset : {uint64_t{0}, uint64_t{1}}) {
    options.raw.headerBytes = offset;
    const std::string loadError = errorOf([&] { loadVolume(dir.file("vol.raw"), options); });
    if (offset == 0) {
      EXPECT_EQ(loadError, "");
    } else {
      EXPECT_THAT(loadError, HasSubstr("header/size mismatch"));
    }
    EXPECT_EQ(streamError(dir.file("vol.raw"), options, 7), loadError);
  }
  writeBytes(dir.file("vol.raw"), std::vector<uint8_t>(99, 7));
  options.raw.headerBytes = 0;
  const std::string loadError = errorOf([&] { loadVolume(dir.file("vol.raw"), options); });
  EXPECT_THAT(loadError, HasSubstr("header/size mismatch"));
  EXPECT_EQ(streamError(dir.file("vol.raw"), options, 7), loadError);
}

TEST(VolumeStreamErrors, HeaderProblemsAndTheBudgetAreFoundByDescribing) {
  // describeVolume reads only headers but checks all that loading checks before reading
  // samples: each of these fails in describeVolume with loadVolume's message.
  test::ScratchDir dir;
  const TypeCase& u16 = kTypes[1];
  const std::string good = writeNrrdFile(dir, u16, false, Encoding::kRaw, false, 7, 5, 3);
  writeText(dir.file("magic.nrrd"), "NRRD0009\ntype: ushort\n\n");
  writeText(dir.file("type.nrrd"), "NRRD0004\ntype: complex\n\n");
  writeText(dir.file("missing_file.nhdr"),
            "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
            "data file: nowhere.raw\n");
  writeBytes(dir.file("short_header.nii"), std::vector<uint8_t>(100, 0));
  writeBytes(dir.file("long.nrrd"), concat(test::readBytes(good), {0}));
  writeText(dir.file("nothing.xyz"), "?");
  LoadOptions tight = quiet();
  tight.memoryBudgetBytes = 100;  // the 7x5x3 uint16 volume needs 210 bytes
  const struct {
    std::string spec;
    LoadOptions options;
  } cases[] = {{dir.file("magic.nrrd"), quiet()},
               {dir.file("type.nrrd"), quiet()},
               {dir.file("missing_file.nhdr"), quiet()},
               {dir.file("short_header.nii"), quiet()},
               {dir.file("long.nrrd"), quiet()},
               {good, tight},
               {dir.file("absent.nrrd"), quiet()},
               {dir.path(), quiet()},
               {"", quiet()},
               {dir.file("nothing.xyz"), quiet()},
               {"synthetic:nonesuch", quiet()},
               {"synthetic:sphere:0x4x4", quiet()},
               {"synthetic:engine", tight}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.spec);
    const std::string loadError = errorOf([&] { loadVolume(c.spec, c.options); });
    ASSERT_NE(loadError, "");
    EXPECT_EQ(errorOf([&] { describeVolume(c.spec, c.options); }), loadError);
  }
  EXPECT_THAT(errorOf([&] { describeVolume(good, tight); }),
              HasSubstr("more than the memory budget of 100 B"));
}

TEST(VolumeStreamErrors, CorruptGzipIsFoundByStreamingNotByDescribing) {
  // describeVolume does not decode the samples: a NRRD whose deflate data starts with the
  // invalid block type 3 (RFC 1951: BFINAL 1, BTYPE 11) describes fine, and streaming it
  // fails with loading's "corrupt gzip data: invalid block type" error.
  test::ScratchDir dir;
  const std::string path = writeNrrdFile(dir, kTypes[2], false, Encoding::kGzip, false, 7, 5, 3);
  std::vector<uint8_t> bytes = test::readBytes(path);
  const std::string text(bytes.begin(), bytes.end());
  const size_t gzipStart = text.find("\n\n") + 2;
  bytes[gzipStart + 10] = 0x07;  // after the 10-byte gzip header (zlib writes no options)
  writeBytes(path, bytes);
  const std::string loadError = errorOf([&] { loadVolume(path, quiet()); });
  EXPECT_THAT(loadError, HasSubstr("corrupt gzip data: invalid block type"));
  EXPECT_EQ(errorOf([&] { describeVolume(path, quiet()); }), "");
  EXPECT_EQ(streamError(path, quiet(), 7), loadError);
}

// --- What only the samples tell: float64 overflow, NaN and Inf. ---

TEST(VolumeStreamRebuild, OverflowNanAndInfNotesComeBackWhereLoadingPutsThem) {
  // The receiver's path: a Volume from the description's type, dims, spacing and info, the
  // chunks copied in, finishVolume with the returned report. It must equal loadVolume in
  // every field, including the note, whose clauses for 2 float64 samples beyond the float32
  // range and for NaN/Inf only reading reveals (the overflow clause sits between the
  // conversion clause and the reader's "spacing in mm").
  test::ScratchDir dir;
  const TypeCase& f64 = kTypes[7];
  std::vector<double> values(6 * 5 * 4);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<double>(i) * 0.5;
  values[3] = 1e300;
  values[9] = -1e300;
  values[11] = std::numeric_limits<double>::quiet_NaN();
  values[17] = -std::numeric_limits<double>::infinity();
  std::vector<uint8_t> samples;
  for (const double v : values) appendBits(samples, std::bit_cast<uint64_t>(v), 8, false);
  for (const bool gz : {false, true}) {
    SCOPED_TRACE(gz ? "nii.gz" : "nii");
    const std::vector<uint8_t> file = concat(niftiHeader(f64, false, 6, 5, 4), samples);
    const std::string path = dir.file(gz ? "ovf.nii.gz" : "ovf.nii");
    writeBytes(path, gz ? gzipBytes(file) : file);
    const Volume loaded = loadVolume(path, quiet());
    EXPECT_THAT(loaded.info.note,
                HasSubstr("float64 samples converted to float32; 2 float64 samples beyond the "
                          "float32 range became +-Inf; "));
    EXPECT_THAT(loaded.info.note, HasSubstr("1 NaN and 3 infinite samples"));

    const VolumeDescription description = describeVolume(path, quiet());
    EXPECT_EQ(description.info.note.find("beyond"), std::string::npos);
    EXPECT_EQ(description.info.note.find("NaN"), std::string::npos);
    for (const size_t chunkBytes : {size_t{1}, size_t{7}, size_t{4096}}) {
      const Streamed streamed = streamAll(description, quiet(), chunkBytes);
      EXPECT_EQ(streamed.report.overflowed, 2u);
      Volume rebuilt(description.type, description.dims, description.spacing);
      ASSERT_EQ(streamed.bytes.size(), rebuilt.byteSize());
      std::memcpy(rebuilt.data(), streamed.bytes.data(), rebuilt.byteSize());
      rebuilt.info = description.info;
      finishVolume(rebuilt, streamed.report);
      expectSameInfo(rebuilt.info, loaded.info);
      EXPECT_EQ(std::memcmp(rebuilt.data(), loaded.data(), loaded.byteSize()), 0);
      EXPECT_EQ(rebuilt.rangeMin(), loaded.rangeMin());
      EXPECT_EQ(rebuilt.rangeMax(), loaded.rangeMax());
      EXPECT_EQ(rebuilt.nanCount(), loaded.nanCount());
      EXPECT_EQ(rebuilt.infCount(), loaded.infCount());
    }
  }
}

// --- Real data and synthetic volumes. ---

// A missing file fails, naming the Debian package that ships it (tools/install-deps.sh).
void expectRealFileStreams(const std::string& path, const std::string& package) {
  ASSERT_TRUE(std::filesystem::is_regular_file(path))
      << path << " is missing: install the Debian package " << package << " (apt-get install "
      << package << ", tools/install-deps.sh)";
  // 1 MiB chunks, as an uploader would send them.
  expectStreamsAsLoaded(path, quiet(), {size_t{1} << 20});
}

TEST(VolumeStreamRealData, BrainsmallDen) {
  expectRealFileStreams(SW_BRAINSMALL_DEN, "libvolpack1-dev");
}

TEST(VolumeStreamRealData, Ch2NiftiGz) { expectRealFileStreams(SW_CH2_NII, "mricron-data"); }

TEST(VolumeStreamSynthetic, DescribesWhatMakeSyntheticGenerates) {
  for (const std::string spec :
       {"synthetic:engine", "synthetic:sphere:17x9x5", "synthetic:marschner-lobb:9x8x7"}) {
    SCOPED_TRACE(spec);
    const Volume loaded = loadVolume(spec, quiet());
    const Volume made = makeSynthetic(spec.substr(kSyntheticPrefix.size()), quiet());
    const VolumeDescription description = describeVolume(spec, quiet());
    EXPECT_TRUE(description.synthetic);
    EXPECT_EQ(description.spec, spec);
    for (const Volume* v : {&loaded, &made}) {
      EXPECT_EQ(description.type, v->type());
      EXPECT_EQ(description.dims, v->dims());
      EXPECT_EQ(description.spacing, v->spacing());
      EXPECT_EQ(description.byteSize(), v->byteSize());
      expectSameInfo(description.info, v->info);
    }
  }
  EXPECT_EQ(describeVolume("synthetic:sphere:17x9x5", quiet()).dims, (Dims{17, 9, 5}));
}

TEST(VolumeStreamSyntheticDeathTest, StreamingASyntheticVolumeIsAProgrammingError) {
  const VolumeDescription description = describeVolume("synthetic:sphere:8x8x8", quiet());
  EXPECT_DEATH(streamSamples(description, quiet(), 4096, [](const void*, size_t) {}),
               "description.synthetic");
}

// --- Memory: streaming never holds the volume. ---

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// Address space this process maps now, from /proc/self/statm (first field, in pages).
uint64_t mappedBytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (!statm) return 0;
  unsigned long long pages = 0;
  const int read = std::fscanf(statm, "%llu", &pages);
  std::fclose(statm);
  return read == 1 ? pages * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

TEST(VolumeStreamMemoryDeathTest, StreamsVolumesLargerThanTheMemoryLeftToIt) {
  // How streaming is bounded: streamSamples allocates one chunk buffer of
  // min(chunkBytes, byteSize()), its SampleReader at most 4 MiB for stored samples awaiting
  // conversion, and the gzip decoder 256 KiB plus zlib's state; it never allocates a Volume.
  // The oracle here is the address-space limit itself: in a child process, limited to what
  // it maps now plus 128 MiB, loading a 384 MiB volume must fail (std::bad_alloc, which
  // shows the limit bites) while streaming it (int8 converted to float32, and uint16 swapped
  // from big-endian, both from sparse files) must succeed with every byte zero.
  if (kAddressSanitizer) GTEST_SKIP() << "AddressSanitizer reserves more address space";
  test::ScratchDir dir;
  // Both volumes load as 384 MiB: 96 Mi int8 samples as float32, 192 Mi uint16 samples.
  writeBytes(dir.file("int8.raw"), {});
  std::filesystem::resize_file(dir.file("int8.raw"), uint64_t{4096} * 4096 * 6);
  writeText(dir.file("int8.nhdr"),
            "NRRD0004\ntype: int8\ndimension: 3\nsizes: 4096 4096 6\nencoding: raw\n"
            "data file: int8.raw\n");
  writeBytes(dir.file("uint16.raw"), {});
  std::filesystem::resize_file(dir.file("uint16.raw"), uint64_t{4096} * 4096 * 12 * 2);
  LoadOptions options = quiet();
  options.memoryBudgetBytes = uint64_t{4} << 30;
  LoadOptions rawOptions = options;
  rawOptions.raw.dims = Dims{4096, 4096, 12};
  rawOptions.raw.type = SampleType::kUint16;
  rawOptions.raw.byteOrder = ByteOrder::kBig;

  const auto child = [&] {
    const rlim_t limit = mappedBytes() + (rlim_t{128} << 20);
    const rlimit address{limit, limit};
    if (mappedBytes() == 0 || ::setrlimit(RLIMIT_AS, &address) != 0) std::_Exit(2);
    for (const auto& [spec, opts] : {std::pair{dir.file("int8.nhdr"), options},
                                     std::pair{dir.file("uint16.raw"), rawOptions}}) {
      try {
        loadVolume(spec, opts);
        std::fprintf(stderr, "loading %s fit under the limit\n", spec.c_str());
        std::_Exit(3);
      } catch (const std::bad_alloc&) {
      }
      const VolumeDescription description = describeVolume(spec, opts);
      uint64_t bytes = 0;
      unsigned char anyBits = 0;
      streamSamples(description, opts, size_t{1} << 20, [&](const void* data, size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (size_t i = 0; i < size; ++i) anyBits |= p[i];
        bytes += size;
      });
      if (bytes != uint64_t{384} << 20 || anyBits != 0) std::_Exit(4);
    }
    std::fprintf(stderr, "streamed both");
    std::_Exit(0);
  };
  EXPECT_EXIT(child(), testing::ExitedWithCode(0), "streamed both");
}

}  // namespace
}  // namespace sw::volume
