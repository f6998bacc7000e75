// The transfer-function file writer against the file reader (TransferFunction::fromFile, the
// format's definition): a written file reads back to the very same control points, bit for
// bit, since every number is written in its shortest round-trip form. The points are random
// doubles (no short decimal form) with a step, so a writer that printed fewer digits, dropped
// a point or swapped channels would fail.

#include "volume/transfer_function_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "test_support.h"

namespace sw::volume {
namespace {

std::vector<TfPoint> randomPoints(unsigned seed, int count) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> vs(static_cast<size_t>(count));
  for (double& v : vs) v = unit(random);
  std::sort(vs.begin(), vs.end());
  std::vector<TfPoint> points;
  for (double v : vs) points.push_back({v, unit(random), unit(random), unit(random), unit(random)});
  points[2].v = points[1].v;  // a step: two points at one v
  return points;
}

bool samePoints(const std::vector<TfPoint>& a, const std::vector<TfPoint>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].v != b[i].v || a[i].r != b[i].r || a[i].g != b[i].g || a[i].b != b[i].b ||
        a[i].a != b[i].a)
      return false;
  return true;
}

TEST(TransferFunctionWriter, AWrittenFileReadsBackToTheSamePointsExactly) {
  test::ScratchDir scratch;
  for (unsigned seed : {1u, 2u, 3u}) {
    const TransferFunction tf(randomPoints(seed, 7));
    const std::string path = scratch.file("tf" + std::to_string(seed) + ".txt");
    writeTransferFunctionFile(tf, path);
    EXPECT_TRUE(samePoints(TransferFunction::fromFile(path).points(), tf.points())) << seed;
  }
}

TEST(TransferFunctionWriter, WritesOnePointPerLineAfterAComment) {
  const TransferFunction tf = TransferFunction::parse("0:0:0:0:0,0.25:1:0.5:0:0.125");
  const std::string text = transferFunctionFileText(tf);
  EXPECT_EQ(text.substr(0, 1), "#");
  EXPECT_NE(text.find("\n0:0:0:0:0\n0.25:1:0.5:0:0.125\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace sw::volume
