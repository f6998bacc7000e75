// Tests of the NIfTI-1 reader on files the test writes byte by byte from the nifti1.h field
// offsets, in either byte order, with its own encoders (not the reader's byte_order.h) and
// zlib's gzip for .nii.gz. Oracles: the sample values the test chose, exactly (all are
// exact in float32, so converted types need no tolerance either), and pixdim as spacing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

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

// Appends or overwrites little- or big-endian integers in a byte buffer.
void put(std::vector<uint8_t>& bytes, size_t offset, uint64_t value, int width, bool big) {
  for (int i = 0; i < width; ++i) {
    const int shift = 8 * (big ? width - 1 - i : i);
    bytes[offset + static_cast<size_t>(i)] = static_cast<uint8_t>(value >> shift);
  }
}
void put16(std::vector<uint8_t>& b, size_t offset, int value, bool big) {
  put(b, offset, static_cast<uint16_t>(value), 2, big);
}
void putFloat(std::vector<uint8_t>& b, size_t offset, float value, bool big) {
  put(b, offset, std::bit_cast<uint32_t>(value), 4, big);
}

struct NiftiSpec {
  bool big = false;
  int dim[8] = {3, 3, 2, 2, 1, 1, 1, 1};
  int datatype = 2;
  int bitpix = 8;
  float pixdim[8] = {1.0f, 0.5f, 1.5f, 2.5f, 0.0f, 0.0f, 0.0f, 0.0f};
  float voxOffset = 352.0f;
  float sclSlope = 0.0f;
  float sclInter = 0.0f;
  uint8_t xyztUnits = 2 | 8;  // mm and s
  int qformCode = 0;
  int sformCode = 0;
  const char* magic = "n+1";
};

// The 348-byte header and the 4-byte extension flag (all zero: no extensions).
std::vector<uint8_t> header(const NiftiSpec& s) {
  std::vector<uint8_t> b(352, 0);
  put(b, 0, 348, 4, s.big);  // sizeof_hdr
  for (int i = 0; i < 8; ++i) put16(b, 40 + 2 * static_cast<size_t>(i), s.dim[i], s.big);
  put16(b, 70, s.datatype, s.big);
  put16(b, 72, s.bitpix, s.big);
  for (int i = 0; i < 8; ++i) putFloat(b, 76 + 4 * static_cast<size_t>(i), s.pixdim[i], s.big);
  putFloat(b, 108, s.voxOffset, s.big);
  putFloat(b, 112, s.sclSlope, s.big);
  putFloat(b, 116, s.sclInter, s.big);
  b[123] = s.xyztUnits;
  put16(b, 252, s.qformCode, s.big);
  put16(b, 254, s.sformCode, s.big);
  putFloat(b, 256, 0.5f, s.big);    // quatern_b
  putFloat(b, 268, -90.0f, s.big);  // qoffset_x
  for (int i = 0; i < 12; ++i)      // srow_x, srow_y, srow_z: 2 on the diagonal
    putFloat(b, 280 + 4 * static_cast<size_t>(i), i % 5 == 0 ? 2.0f : 0.0f, s.big);
  std::memcpy(b.data() + 344, s.magic, std::strlen(s.magic) + 1);
  return b;
}

std::vector<uint8_t> concat(std::vector<uint8_t> a, const std::vector<uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Twelve values, each exact in every type that stores it (int8 included); negative ones
// only for signed types.
std::vector<double> values(bool signedType) {
  std::vector<double> v;
  for (int i = 0; i < 12; ++i)
    v.push_back(signedType ? (i % 3 == 0 ? -(i * 11 + 3) : i * 9 + 4) : i * 21 + 4);
  return v;
}

struct TypeCase {
  const char* name;
  int datatype;
  int bitpix;
  SampleType loaded;
  bool signedType;
};

std::vector<uint8_t> encode(const TypeCase& t, const std::vector<double>& v, bool big) {
  const size_t width = static_cast<size_t>(t.bitpix / 8);
  std::vector<uint8_t> bytes(v.size() * width);
  for (size_t i = 0; i < v.size(); ++i) {
    uint64_t bits = 0;
    switch (t.datatype) {
      case 2:
        bits = static_cast<uint8_t>(v[i]);
        break;
      case 256:
        bits = static_cast<uint8_t>(static_cast<int8_t>(v[i]));
        break;
      case 512:
        bits = static_cast<uint16_t>(v[i]);
        break;
      case 4:
        bits = static_cast<uint16_t>(static_cast<int16_t>(v[i]));
        break;
      case 8:
        bits = static_cast<uint32_t>(static_cast<int32_t>(v[i]));
        break;
      case 768:
        bits = static_cast<uint32_t>(v[i]);
        break;
      case 16:
        bits = std::bit_cast<uint32_t>(static_cast<float>(v[i]));
        break;
      case 64:
        bits = std::bit_cast<uint64_t>(v[i]);
        break;
      default:
        ADD_FAILURE() << "no encoder for datatype " << t.datatype;
    }
    put(bytes, i * width, bits, static_cast<int>(width), big);
  }
  return bytes;
}

double sampleAt(const Volume& volume, int64_t i) {
  switch (volume.type()) {
    case SampleType::kUint8:
      return volume.samples<uint8_t>()[i];
    case SampleType::kUint16:
      return volume.samples<uint16_t>()[i];
    case SampleType::kFloat32:
      return static_cast<double>(volume.samples<float>()[i]);
  }
  return 0.0;
}

void expectValues(const Volume& volume, const std::vector<double>& expected) {
  ASSERT_EQ(volume.voxelCount(), static_cast<int64_t>(expected.size()));
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_EQ(sampleAt(volume, static_cast<int64_t>(i)), expected[i]) << "sample " << i;
}

const TypeCase kUint8{"uint8", 2, 8, SampleType::kUint8, false};
const TypeCase kUint16{"uint16", 512, 16, SampleType::kUint16, false};
const TypeCase kFloat32{"float32", 16, 32, SampleType::kFloat32, true};
const TypeCase kInt16{"int16", 4, 16, SampleType::kFloat32, true};

using FileParam = std::tuple<bool, bool, TypeCase>;  // gzip, big endian, type

class NiftiFile : public testing::TestWithParam<FileParam> {};

TEST_P(NiftiFile, SamplesAndSpacing) {
  const auto [gzip, big, type] = GetParam();
  test::ScratchDir dir;
  NiftiSpec spec;
  spec.big = big;
  spec.datatype = type.datatype;
  spec.bitpix = type.bitpix;
  const std::vector<double> expected = values(type.signedType);
  std::vector<uint8_t> file = concat(header(spec), encode(type, expected, big));
  if (gzip) file = gzipBytes(file);
  const std::string path = dir.file(gzip ? "v.nii.gz" : "v.nii");
  writeBytes(path, file);

  const Volume v = readNifti(path, quiet());
  EXPECT_EQ(v.type(), type.loaded);
  EXPECT_EQ(v.dims(), (Dims{3, 2, 2}));
  EXPECT_EQ(v.spacing(), glm::dvec3(0.5, 1.5, 2.5));
  expectValues(v, expected);
  EXPECT_EQ(v.info.format, "nifti");
  EXPECT_EQ(v.info.source, path);
  EXPECT_THAT(v.info.note, HasSubstr("spacing in mm"));
  if (type.datatype == kInt16.datatype) {
    EXPECT_THAT(v.info.note, HasSubstr("int16 samples converted to float32"));
  }
}

std::string fileName(const testing::TestParamInfo<FileParam>& info) {
  const auto [gzip, big, type] = info.param;
  return std::string(gzip ? "nii_gz" : "nii") + "_" + (big ? "big" : "little") + "_" + type.name;
}

INSTANTIATE_TEST_SUITE_P(AllCombinations, NiftiFile,
                         testing::Combine(testing::Bool(), testing::Bool(),
                                          testing::Values(kUint8, kUint16, kFloat32, kInt16)),
                         fileName);

TEST(Nifti, OtherTypesConvertToFloat32) {
  test::ScratchDir dir;
  for (const TypeCase& type : {TypeCase{"int8", 256, 8, SampleType::kFloat32, true},
                               TypeCase{"int32", 8, 32, SampleType::kFloat32, true},
                               TypeCase{"uint32", 768, 32, SampleType::kFloat32, false},
                               TypeCase{"float64", 64, 64, SampleType::kFloat32, true}}) {
    SCOPED_TRACE(type.name);
    NiftiSpec spec;
    spec.big = true;
    spec.datatype = type.datatype;
    spec.bitpix = type.bitpix;
    const std::vector<double> expected = values(type.signedType);
    writeBytes(dir.file("v.nii"), concat(header(spec), encode(type, expected, true)));
    const Volume v = readNifti(dir.file("v.nii"), quiet());
    EXPECT_EQ(v.type(), SampleType::kFloat32);
    expectValues(v, expected);
    EXPECT_THAT(v.info.note, HasSubstr(std::string(type.name) + " samples converted to float32"));
  }
}

TEST(Nifti, NegativePixdimGivesItsAbsoluteValue) {
  // pixdim should be positive (the sign of the axis lives in qfac and the matrices); some
  // writers store it negative, and spacing is its magnitude.
  test::ScratchDir dir;
  NiftiSpec spec;
  spec.pixdim[1] = -0.75f;
  writeBytes(dir.file("v.nii"), concat(header(spec), encode(kUint8, values(false), false)));
  EXPECT_EQ(readNifti(dir.file("v.nii"), quiet()).spacing(), glm::dvec3(0.75, 1.5, 2.5));
}

TEST(Nifti, FewerDimensionsArePaddedAndASizeOneFourthIsDropped) {
  test::ScratchDir dir;
  NiftiSpec flat;
  flat.dim[0] = 2;
  flat.dim[1] = 4;
  flat.dim[2] = 3;
  flat.pixdim[3] = 0.0f;  // unused for a 2-D image: spacing 1
  writeBytes(dir.file("flat.nii"), concat(header(flat), encode(kUint8, values(false), false)));
  const Volume f = readNifti(dir.file("flat.nii"), quiet());
  EXPECT_EQ(f.dims(), (Dims{4, 3, 1}));
  EXPECT_EQ(f.spacing(), glm::dvec3(0.5, 1.5, 1.0));

  NiftiSpec timed;
  timed.dim[0] = 4;
  timed.dim[4] = 1;
  writeBytes(dir.file("t.nii"), concat(header(timed), encode(kUint8, values(false), false)));
  const Volume t = readNifti(dir.file("t.nii"), quiet());
  EXPECT_EQ(t.dims(), (Dims{3, 2, 2}));
  expectValues(t, values(false));
}

TEST(Nifti, VoxOffsetSkipsExtensions) {
  test::ScratchDir dir;
  NiftiSpec spec;
  spec.voxOffset = 384.0f;
  std::vector<uint8_t> head = header(spec);
  head[348] = 1;  // an extension follows: esize 32, ecode 6 (comment), then text
  std::vector<uint8_t> extension(32, 'x');
  put(extension, 0, 32, 4, false);
  put(extension, 4, 6, 4, false);
  const std::vector<uint8_t> file =
      concat(concat(head, extension), encode(kUint8, values(false), false));
  writeBytes(dir.file("v.nii"), file);
  expectValues(readNifti(dir.file("v.nii"), quiet()), values(false));
  writeBytes(dir.file("v.nii.gz"), gzipBytes(file));
  expectValues(readNifti(dir.file("v.nii.gz"), quiet()), values(false));
}

TEST(Nifti, GzipIsDetectedByContentAndMembersMayBeConcatenated) {
  // "cat header.gz data.gz" is a valid gzip file whose data is both members in turn.
  test::ScratchDir dir;
  NiftiSpec spec;
  spec.big = true;
  spec.datatype = kUint16.datatype;
  spec.bitpix = 16;
  writeBytes(dir.file("v.nii"),
             concat(gzipBytes(header(spec)), gzipBytes(encode(kUint16, values(false), true))));
  const Volume v = readNifti(dir.file("v.nii"), quiet());
  EXPECT_EQ(v.type(), SampleType::kUint16);
  expectValues(v, values(false));
}

TEST(Nifti, OrientationAndScalingAreReportedNotApplied) {
  test::ScratchDir dir;
  NiftiSpec spec;
  spec.qformCode = 1;
  spec.sformCode = 4;
  spec.pixdim[0] = -1.0f;
  spec.sclSlope = 2.0f;
  spec.sclInter = -10.0f;
  writeBytes(dir.file("v.nii"), concat(header(spec), encode(kUint8, values(false), false)));
  const Volume v = readNifti(dir.file("v.nii"), quiet());
  expectValues(v, values(false));  // scl_slope not applied: the stored values
  EXPECT_THAT(v.info.orientation, HasSubstr("qform_code 1 (scanner)"));
  EXPECT_THAT(v.info.orientation, HasSubstr("qoffset (-90,0,0)"));
  EXPECT_THAT(v.info.orientation, HasSubstr("qfac -1"));
  EXPECT_THAT(v.info.orientation, HasSubstr("sform_code 4 (mni_152): srow_x (2,0,0,0)"));
  EXPECT_THAT(v.info.note, HasSubstr("scl_slope 2, scl_inter -10 (not applied)"));
}

}  // namespace
}  // namespace sw::volume
