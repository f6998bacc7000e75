// Transfer functions (docs/rendering-contract.md): piecewise-linear interpolation of control
// points; the expected values are computed by hand from the points, so tolerances are double
// rounding.

#include "volume/transfer_function.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "test_support.h"

namespace sw::volume {
namespace {

using ::testing::HasSubstr;

TEST(TransferFunction, RampIsGreyWithLinearOpacity) {
  const TransferFunction ramp = TransferFunction::parse("ramp");
  for (double v : {0.0, 0.25, 0.5, 1.0}) {
    EXPECT_EQ(ramp.evaluate(v), glm::dvec4(v, v, v, v));
  }
}

TEST(TransferFunction, InterpolatesBetweenPointsAndHoldsTheEnds) {
  const TransferFunction tf = TransferFunction::parse("0.2:1:0:0:0.1, 0.6:0:1:0:0.5");
  EXPECT_EQ(tf.evaluate(0.0), glm::dvec4(1, 0, 0, 0.1));
  EXPECT_EQ(tf.evaluate(0.9), glm::dvec4(0, 1, 0, 0.5));
  const glm::dvec4 mid = tf.evaluate(0.3);  // a quarter of the way from 0.2 to 0.6
  EXPECT_NEAR(mid.r, 0.75, 1e-15);
  EXPECT_NEAR(mid.g, 0.25, 1e-15);
  EXPECT_NEAR(mid.a, 0.2, 1e-15);
  EXPECT_EQ(tf.evaluate(std::nan("")), glm::dvec4(0.0));
}

TEST(TransferFunction, TwoPointsAtOneValueMakeAStep) {
  const TransferFunction tf =
      TransferFunction::parse("0:0:0:0:0,0.5:0:0:0:0,0.5:1:1:1:1,1:1:1:1:1");
  EXPECT_EQ(tf.evaluate(0.4999).a, 0.0);
  EXPECT_EQ(tf.evaluate(0.5).a, 1.0);
}

TEST(TransferFunction, TableHitsEveryUint16ValueExactly) {
  const TransferFunction tf = TransferFunction::parse("0:0:0:0:0,0.3:0.5:0.2:0.1:0.4,1:1:1:1:1");
  const auto table = tf.sampleTable(65536);
  for (uint32_t x : {0u, 1u, 19660u, 19661u, 40000u, 65535u}) {
    const glm::vec4 want(tf.evaluate(x / 65535.0));
    EXPECT_EQ(table[x], want) << x;
  }
}

TEST(TransferFunction, FileWithCommentsMatchesInlineForm) {
  test::ScratchDir dir;
  test::writeText(dir.file("tf.txt"),
                  "# bone\n0:0:0:0:0\n\n0.4:1:0.8:0.7:0.2  # soft\n1:1:1:1:0.9\n");
  const TransferFunction fromFile = TransferFunction::fromFile(dir.file("tf.txt"));
  const TransferFunction inline_ =
      TransferFunction::parse("0:0:0:0:0,0.4:1:0.8:0.7:0.2,1:1:1:1:0.9");
  for (double v = 0.0; v <= 1.0; v += 0.01) EXPECT_EQ(fromFile.evaluate(v), inline_.evaluate(v));
}

TEST(TransferFunction, BadSpecsNameThePointAndTheProblem) {
  const auto message = [](const std::string& spec) {
    try {
      TransferFunction::parse(spec);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("0:0:0:0"), HasSubstr("five numbers"));
  EXPECT_THAT(message("0:0:0:0:x"), HasSubstr("finite number"));
  EXPECT_THAT(message("0:0:0:0:1.5"), HasSubstr("[0, 1]"));
  EXPECT_THAT(message("0.5:0:0:0:0,0.2:0:0:0:0"), HasSubstr("control point 2"));
  EXPECT_THAT(message(""), HasSubstr("five numbers"));
  EXPECT_THAT(message("0:0:0:0:nan"), HasSubstr("finite"));
}

TEST(TransferFunction, BadFileNamesTheLine) {
  test::ScratchDir dir;
  test::writeText(dir.file("tf.txt"), "0:0:0:0:0\n0.5:1:1:1\n");
  try {
    TransferFunction::fromFile(dir.file("tf.txt"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("tf.txt:2"));
  }
  EXPECT_THROW(TransferFunction::fromFile(dir.file("missing.txt")), Error);
}

}  // namespace
}  // namespace sw::volume
