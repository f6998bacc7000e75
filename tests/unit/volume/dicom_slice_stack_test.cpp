// stackSlices, the order and spacing of a DICOM series' slices. Oracle: positions built here
// from a known origin, normal and spacing, in a known shuffled order, so the sorted order and
// the spacing are known in closed form; the error cases break one gap or one step.

#include "volume/dicom_slice_stack.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "test_support.h"

namespace sw::volume {
namespace {

using sw::test::errorOf;
using ::testing::HasSubstr;

// An oblique, gantry-free stack: slice k at origin + offsets[k] * normal, listed in the order
// `listing` gives.
struct Stack {
  std::vector<glm::dvec3> positions;
  std::vector<std::string> paths;
};

const glm::dvec3 kNormal = glm::normalize(glm::dvec3(0.3, -0.5, 0.81));
const glm::dvec3 kOrigin(-120.25, 33.5, 17.0);

// Files are named by their place in the listing, so that neither the listing nor the names
// give the position order.
Stack stackOf(const std::vector<double>& offsets, const std::vector<size_t>& listing) {
  Stack s;
  for (const size_t k : listing) {
    s.positions.push_back(kOrigin + offsets[k] * kNormal);
    s.paths.push_back("/series/IM" + std::to_string(s.paths.size()));
  }
  return s;
}

TEST(DicomSliceStack, SortsAlongTheNormalWhateverTheListingOrder) {
  const std::vector<double> offsets = {0.0, 1.25, 2.5, 3.75, 5.0};
  const std::vector<size_t> listing = {3, 0, 4, 1, 2};
  const Stack s = stackOf(offsets, listing);
  const SliceStack stack = stackSlices(s.positions, s.paths, kNormal, "/series");
  ASSERT_EQ(stack.order.size(), 5u);
  for (size_t k = 0; k < 5; ++k) EXPECT_EQ(listing[stack.order[k]], k) << "slice " << k;
  // Positions are exact to about 1e-14 mm; the spacing is their mean gap.
  EXPECT_NEAR(stack.spacing, 1.25, 1e-12);
}

TEST(DicomSliceStack, ReversedNormalReversesTheOrder) {
  const Stack s = stackOf({0.0, 2.0, 4.0}, {0, 1, 2});
  const SliceStack stack = stackSlices(s.positions, s.paths, -kNormal, "/series");
  EXPECT_EQ(stack.order, (std::vector<size_t>{2, 1, 0}));
  EXPECT_NEAR(stack.spacing, 2.0, 1e-12);
}

TEST(DicomSliceStack, SingleSliceHasNoSpacing) {
  const Stack s = stackOf({0.0}, {0});
  EXPECT_EQ(stackSlices(s.positions, s.paths, kNormal, "/series").spacing, 0.0);
}

TEST(DicomSliceStack, GapsWithinToleranceAreEven) {
  // 0.5% off, inside kSliceGapTolerance (1%).
  const Stack s = stackOf({0.0, 1.0, 2.005, 3.0}, {0, 1, 2, 3});
  EXPECT_NEAR(stackSlices(s.positions, s.paths, kNormal, "/series").spacing, 1.0, 1e-12);
}

TEST(DicomSliceStack, MissingSliceNamesTheFilesAround) {
  const Stack s = stackOf({0.0, 1.0, 2.0, 4.0, 5.0}, {4, 2, 0, 1, 3});
  EXPECT_EQ(errorOf([&] { stackSlices(s.positions, s.paths, kNormal, "/series"); }),
            "/series: missing slice: 1 slice(s) missing between IM1 and IM4 (2 mm apart, 1 mm "
            "elsewhere)");
}

TEST(DicomSliceStack, UnevenSpacingIsRefused) {
  const Stack s = stackOf({0.0, 1.0, 2.0, 3.5, 4.5}, {0, 1, 2, 3, 4});
  EXPECT_EQ(errorOf([&] { stackSlices(s.positions, s.paths, kNormal, "/series"); }),
            "/series: uneven slice spacing: IM2 and IM3 are 1.5 mm apart, 1 mm elsewhere (only "
            "evenly spaced series are read)");
}

TEST(DicomSliceStack, DuplicatePositionIsRefused) {
  const Stack s = stackOf({0.0, 1.0, 1.0, 2.0}, {0, 1, 2, 3});
  EXPECT_THAT(errorOf([&] { stackSlices(s.positions, s.paths, kNormal, "/series"); }),
              HasSubstr("two slices at the same position"));
}

TEST(DicomSliceStack, ShearedStackIsRefused) {
  // Each slice also moves 0.2 mm along a direction perpendicular to the normal (gantry tilt).
  Stack s = stackOf({0.0, 1.0, 2.0}, {0, 1, 2});
  const glm::dvec3 across = glm::normalize(glm::cross(kNormal, glm::dvec3(1.0, 0.0, 0.0)));
  for (size_t k = 0; k < 3; ++k) s.positions[k] += 0.2 * static_cast<double>(k) * across;
  EXPECT_THAT(errorOf([&] { stackSlices(s.positions, s.paths, kNormal, "/series"); }),
              HasSubstr("slices are sheared: from IM0 and IM1 the position moves 0.2 mm"));
}

}  // namespace
}  // namespace sw::volume
