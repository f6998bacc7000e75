// Tests on real volumes from Debian packages: VolPack's brainsmall.den (libvolpack1-dev)
// and the Colin27 template ch2.nii.gz (mricron-data). Oracles: the sizes their documentation
// states (VolPack's README: "scaled down to 128x128x84 voxels"; ch2 is the 1 mm MNI Colin
// brain, 181x217x181), and every sample compared with the file's bytes after the header,
// read independently here (the .den samples are the bytes after its 62-byte header; ch2's
// are the bytes from vox_offset 352 of the stream zlib's gzread decodes).
// A missing file fails the test, naming the package: these checks must not silently vanish.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"
#include "volume/formats.h"
#include "volume_test_support.h"

namespace sw::volume {
namespace {

using testing::HasSubstr;

bool present(const std::string& path, const std::string& package) {
  if (std::filesystem::is_regular_file(path)) return true;
  ADD_FAILURE() << path << " is missing: install the Debian package " << package
                << " (apt-get install " << package << ")";
  return false;
}

int64_t nonzeroCount(const Volume& v) {
  const uint8_t* s = v.samples<uint8_t>();
  return std::count_if(s, s + v.voxelCount(), [](uint8_t x) { return x != 0; });
}

TEST(RealData, BrainsmallDen) {
  const std::string path = SW_BRAINSMALL_DEN;
  if (!present(path, "libvolpack1-dev")) return;
  const Volume v = readDen(path, quiet());
  ASSERT_EQ(v.type(), SampleType::kUint8);
  ASSERT_EQ(v.dims(), (Dims{128, 128, 84}));
  EXPECT_EQ(v.spacing(), glm::dvec3(1.0, 1.0, 1.0));
  EXPECT_GT(nonzeroCount(v), v.voxelCount() / 10);  // a head, not an empty box

  const std::vector<uint8_t> file = test::readBytes(path);
  ASSERT_EQ(file.size(), 62u + v.byteSize());
  EXPECT_EQ(std::memcmp(v.data(), file.data() + 62, v.byteSize()), 0);
}

TEST(RealData, Ch2NiftiGz) {
  const std::string path = SW_CH2_NII;
  if (!present(path, "mricron-data")) return;
  const Volume v = readNifti(path, quiet());
  ASSERT_EQ(v.type(), SampleType::kUint8);
  ASSERT_EQ(v.dims(), (Dims{181, 217, 181}));
  EXPECT_EQ(v.spacing(), glm::dvec3(1.0, 1.0, 1.0));
  EXPECT_GT(nonzeroCount(v), v.voxelCount() / 10);
  EXPECT_THAT(v.info.orientation, HasSubstr("form_code"));

  gzFile gz = gzopen(path.c_str(), "rb");
  ASSERT_NE(gz, nullptr);
  std::vector<uint8_t> decoded(352 + v.byteSize() + 1);
  const int got = gzread(gz, decoded.data(), static_cast<unsigned>(decoded.size()));
  gzclose(gz);
  ASSERT_EQ(got, static_cast<int>(352 + v.byteSize()));  // nothing after the samples
  EXPECT_EQ(std::memcmp(v.data(), decoded.data() + 352, v.byteSize()), 0);
}

}  // namespace
}  // namespace sw::volume
