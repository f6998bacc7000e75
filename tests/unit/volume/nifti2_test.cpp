// Tests of NIfTI-2 and of 4-D NIfTI series on files the test writes byte by byte from the
// nifti2.h / nifti1.h field offsets, with its own encoder (not the reader's byte_order.h) and
// zlib's gzip for .nii.gz. Oracles: the sample values the test chose, exactly; pixdim as
// spacing; for a NIfTI-2 file, the NIfTI-1 file of the same samples loaded by the same call.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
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
using testing::AllOf;
using testing::HasSubstr;

void put(std::vector<uint8_t>& bytes, size_t offset, uint64_t value, int width, bool big) {
  for (int i = 0; i < width; ++i) {
    const int shift = 8 * (big ? width - 1 - i : i);
    bytes[offset + static_cast<size_t>(i)] = static_cast<uint8_t>(value >> shift);
  }
}
void putDouble(std::vector<uint8_t>& b, size_t offset, double value, bool big) {
  put(b, offset, std::bit_cast<uint64_t>(value), 8, big);
}

struct Nifti2Spec {
  bool big = false;
  int64_t dim[8] = {3, 3, 2, 2, 1, 1, 1, 1};
  int datatype = 4;  // int16
  int bitpix = 16;
  double pixdim[8] = {1.0, 0.5, 1.5, 2.5, 1.0, 0.0, 0.0, 0.0};
  int64_t voxOffset = 544;
  std::string magic = std::string("n+2\0\r\n\x1a\n", 8);
  int sformCode = 1;
};

// The 540-byte header and the 4-byte extension flag.
std::vector<uint8_t> header2(const Nifti2Spec& s) {
  std::vector<uint8_t> b(544, 0);
  put(b, 0, 540, 4, s.big);
  std::memcpy(b.data() + 4, s.magic.data(), 8);
  put(b, 12, static_cast<uint16_t>(s.datatype), 2, s.big);
  put(b, 14, static_cast<uint16_t>(s.bitpix), 2, s.big);
  for (size_t i = 0; i < 8; ++i) {
    put(b, 16 + 8 * i, static_cast<uint64_t>(s.dim[i]), 8, s.big);
    putDouble(b, 104 + 8 * i, s.pixdim[i], s.big);
  }
  put(b, 168, static_cast<uint64_t>(s.voxOffset), 8, s.big);
  put(b, 348, static_cast<uint32_t>(s.sformCode), 4, s.big);
  for (size_t i = 0; i < 12; ++i) putDouble(b, 400 + 8 * i, i % 5 == 0 ? 2.0 : 0.25, s.big);
  put(b, 500, 2, 4, s.big);  // xyzt_units: mm
  return b;
}

// The same samples as a NIfTI-1 file (348-byte header, little-endian).
std::vector<uint8_t> header1(const Nifti2Spec& s) {
  std::vector<uint8_t> b(352, 0);
  put(b, 0, 348, 4, false);
  for (size_t i = 0; i < 8; ++i) {
    put(b, 40 + 2 * i, static_cast<uint16_t>(s.dim[i]), 2, false);
    put(b, 76 + 4 * i, std::bit_cast<uint32_t>(static_cast<float>(s.pixdim[i])), 4, false);
  }
  put(b, 70, static_cast<uint16_t>(s.datatype), 2, false);
  put(b, 72, static_cast<uint16_t>(s.bitpix), 2, false);
  put(b, 108, std::bit_cast<uint32_t>(352.0f), 4, false);
  std::memcpy(b.data() + 344, "n+1", 4);
  return b;
}

// int16 samples -40, -27, ... in the given byte order.
std::vector<uint8_t> int16Samples(size_t count, bool big) {
  std::vector<uint8_t> out(count * 2);
  for (size_t i = 0; i < count; ++i)
    put(out, 2 * i, static_cast<uint16_t>(static_cast<int16_t>(static_cast<int>(i) * 13 - 40)), 2,
        big);
  return out;
}

std::vector<uint8_t> concat(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class Nifti2File : public testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(Nifti2File, SamplesSpacingAndOrientationLikeItsNifti1Twin) {
  const auto [big, gzip] = GetParam();
  test::ScratchDir dir;
  Nifti2Spec spec;
  spec.big = big;
  std::vector<uint8_t> file = concat(header2(spec), int16Samples(12, big));
  const std::string path = dir.file(gzip ? "v.nii.gz" : "v.nii");
  writeBytes(path, gzip ? gzipBytes(file) : file);
  const Volume volume = loadVolume(path, quiet());
  ASSERT_EQ(volume.type(), SampleType::kFloat32);
  EXPECT_EQ(volume.dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(volume.spacing(), glm::dvec3(0.5, 1.5, 2.5));
  for (int64_t i = 0; i < 12; ++i)
    EXPECT_EQ(volume.samples<float>()[i], static_cast<float>(i * 13 - 40)) << i;
  EXPECT_THAT(volume.info.orientation,
              HasSubstr("sform_code 1 (scanner): srow_x (2,0.25,0.25,0.25)"));
  EXPECT_THAT(volume.info.note, AllOf(HasSubstr("NIfTI-2"), HasSubstr("spacing in mm")));

  const std::string twin = dir.file("twin.nii");
  writeBytes(twin, concat(header1(spec), int16Samples(12, false)));
  const Volume one = loadVolume(twin, quiet());
  ASSERT_EQ(one.byteSize(), volume.byteSize());
  EXPECT_EQ(std::memcmp(one.data(), volume.data(), one.byteSize()), 0);
  EXPECT_EQ(one.spacing(), volume.spacing());
}

INSTANTIATE_TEST_SUITE_P(ByteOrderAndGzip, Nifti2File,
                         testing::Combine(testing::Bool(), testing::Bool()));

TEST(Nifti2, Float64AndUint8Load) {
  test::ScratchDir dir;
  Nifti2Spec spec;
  spec.datatype = 64;
  spec.bitpix = 64;
  spec.big = true;
  std::vector<uint8_t> samples(12 * 8);
  for (size_t i = 0; i < 12; ++i) putDouble(samples, 8 * i, 0.25 * static_cast<double>(i), true);
  writeBytes(dir.file("d.nii"), concat(header2(spec), samples));
  const Volume doubles = loadVolume(dir.file("d.nii"), quiet());
  for (int64_t i = 0; i < 12; ++i)
    EXPECT_EQ(doubles.samples<float>()[i], 0.25f * static_cast<float>(i));
  spec.datatype = 2;
  spec.bitpix = 8;
  writeBytes(dir.file("u.nii"), concat(header2(spec), std::vector<uint8_t>(12, 77)));
  const Volume bytes = loadVolume(dir.file("u.nii"), quiet());
  ASSERT_EQ(bytes.type(), SampleType::kUint8);
  EXPECT_EQ(bytes.samples<uint8_t>()[11], 77);
}

std::string nifti2With(const test::ScratchDir& dir, const std::function<void(Nifti2Spec&)>& change,
                       size_t sampleBytes = 24) {
  Nifti2Spec spec;
  change(spec);
  const std::string path = dir.file("bad.nii");
  writeBytes(path, concat(header2(spec), std::vector<uint8_t>(sampleBytes, 1)));
  return path;
}

TEST(Nifti2Errors, EachBadHeaderIsOneClearError) {
  test::ScratchDir dir;
  const std::string magic =
      nifti2With(dir, [](auto& s) { s.magic = std::string("n+2\0\n\n\x1a\n", 8); });
  EXPECT_THAT(errorOf([&] { readNifti(magic, quiet()); }),
              AllOf(HasSubstr(magic + ": bad magic"), HasSubstr("not a single-file NIfTI-2")));
  const std::string pair =
      nifti2With(dir, [](auto& s) { s.magic = std::string("ni2\0\r\n\x1a\n", 8); });
  EXPECT_THAT(errorOf([&] { readNifti(pair, quiet()); }), HasSubstr(".hdr/.img pair"));
  const std::string negative = nifti2With(dir, [](auto& s) { s.dim[2] = -5; });
  EXPECT_THAT(errorOf([&] { readNifti(negative, quiet()); }),
              AllOf(HasSubstr(negative), HasSubstr("dim[2] is -5, must be at least 1")));
  const std::string offset = nifti2With(dir, [](auto& s) { s.voxOffset = 352; });
  EXPECT_THAT(errorOf([&] { readNifti(offset, quiet()); }),
              AllOf(HasSubstr("vox_offset is 352"), HasSubstr("at least 544")));
  // 64-bit dims whose product overflows: over the budget, nothing allocated.
  const std::string huge = nifti2With(dir, [](auto& s) {
    s.dim[1] = int64_t{1} << 40;
    s.dim[2] = int64_t{1} << 40;
  });
  EXPECT_THAT(errorOf([&] { readNifti(huge, quiet()); }),
              AllOf(HasSubstr(huge), HasSubstr("more than the memory budget")));
  const std::string truncated = dir.file("short.nii");
  std::vector<uint8_t> part = header2(Nifti2Spec{});
  part.resize(400);
  writeBytes(truncated, part);
  EXPECT_THAT(errorOf([&] { readNifti(truncated, quiet()); }),
              HasSubstr("truncated header: expected 540 bytes of NIfTI-2 header, found 400"));
  const std::string data = nifti2With(
      dir, [](auto&) {}, 10);
  EXPECT_THAT(errorOf([&] { readNifti(data, quiet()); }),
              AllOf(HasSubstr("truncated data: expected 24 bytes"), HasSubstr("found 10")));
}

// A 4-D series of three 3x2x2 int16 volumes, NIfTI-1 (dim[4] = 3), plain and gzip: each
// timepoint is its own block of samples; past the last is an error naming the count.
TEST(NiftiSeries, TimepointPicksOneVolume) {
  test::ScratchDir dir;
  Nifti2Spec spec;
  spec.dim[0] = 4;
  spec.dim[4] = 3;
  const std::vector<uint8_t> file = concat(header1(spec), int16Samples(36, false));
  for (const bool gzip : {false, true}) {
    const std::string path = dir.file(gzip ? "s.nii.gz" : "s.nii");
    writeBytes(path, gzip ? gzipBytes(file) : file);
    for (int64_t t = 0; t < 3; ++t) {
      LoadOptions options = quiet();
      options.timepoint = t;
      const Volume volume = loadVolume(path, options);
      EXPECT_EQ(volume.dims(), (Dims{3, 2, 2}));
      for (int64_t i = 0; i < 12; ++i)
        EXPECT_EQ(volume.samples<float>()[i], static_cast<float>((t * 12 + i) * 13 - 40));
      EXPECT_THAT(volume.info.note, HasSubstr("timepoint " + std::to_string(t) + " of 3"));
    }
    LoadOptions past = quiet();
    past.timepoint = 3;
    EXPECT_THAT(errorOf([&] { loadVolume(path, past); }),
                AllOf(HasSubstr(path), HasSubstr("--timepoint 3 is out of range: the volume has 3 "
                                                 "timepoints (0 to 2)")));
  }
  // A series missing its last volume is truncated, whichever volume is asked for.
  const std::string cut = dir.file("cut.nii");
  writeBytes(cut, concat(header1(spec), int16Samples(30, false)));
  EXPECT_THAT(errorOf([&] { loadVolume(cut, quiet()); }), HasSubstr(cut + ": truncated data"));
}

TEST(NiftiSeries, AThreeDVolumeHasOneTimepoint) {
  test::ScratchDir dir;
  writeBytes(dir.file("v.nii"), concat(header1(Nifti2Spec{}), int16Samples(12, false)));
  LoadOptions options = quiet();
  options.timepoint = 1;
  EXPECT_THAT(errorOf([&] { loadVolume(dir.file("v.nii"), options); }),
              HasSubstr("--timepoint 1 is out of range: the volume has 1 timepoint (0)"));
  EXPECT_THAT(errorOf([&] { loadVolume("synthetic:sphere:4x4x4", options); }),
              HasSubstr("the volume has 1 timepoint"));
}

}  // namespace
}  // namespace sw::volume
