// The binned opacity correction of opacity_tables.h against the exact transparency
// exp(e ln(1 - a)) computed in double. Oracle: std::exp on the unbinned exponent. The bound
// 2e-7 is the header's: 1.3e-8 from the cubic for |d| <= 1/64 plus the float rounding of
// T0, d, d L0 and P (a few ulps of values <= 1; 1.1e-7 measured), below the 3e-7 of the
// exponential it replaces. The sweep covers every ray length from 1 (no correction) to 16
// (a 176-degree field of view) and every ln(1 - a) from 0 to the clamp.

#include "compositor/opacity_tables.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "volume/transfer_function.h"

namespace sw::compositor {
namespace {

TEST(OpacityTables, BinsAreWithinA64thOfTheirCentre) {
  EXPECT_EQ(OpacityTables::centreOf(OpacityTables::binOf(1.0f)), 1.0f);
  EXPECT_EQ(OpacityTables::centreOf(OpacityTables::binOf(2.0f)), 2.0f);
  double worst = 0.0;
  for (int i = 0; i <= 400000; ++i) {
    const float e = 1.0f + 15.0f * static_cast<float>(i) / 400000.0f;
    const float c = OpacityTables::centreOf(OpacityTables::binOf(e));
    worst = std::max(worst, std::abs(static_cast<double>(e) / static_cast<double>(c) - 1.0));
  }
  EXPECT_LE(worst, 1.0 / 64.0 + 1e-6);
  EXPECT_GT(worst, 1.0 / 70.0);  // the bins are as wide as said, not narrower by accident
}

TEST(OpacityTables, TransparencyMatchesTheExponential) {
  double worst = 0.0;
  for (int i = 0; i <= 3000; ++i) {
    const float e = 1.0f + 15.0f * static_cast<float>(i) / 3000.0f;
    const int b = OpacityTables::binOf(e);
    const float c = OpacityTables::centreOf(b);
    const float delta = e / c - 1.0f;
    const double cd = c;
    for (int k = 0; k <= 2000; ++k) {
      // ln(1 - a) over [-10, 0] densely and on to the clamp at -80 / c.
      const double l =
          k <= 1000 ? -10.0 * k / 1000.0 : -10.0 - (80.0 / cd - 10.0) * (k - 1000) / 1000.0;
      const double l0 = std::max(-80.0, cd * l);
      const OpacityEntry entry{static_cast<float>(std::exp(l0)), static_cast<float>(l0)};
      const double exact = std::exp(static_cast<double>(e) * l);
      const double got = transparencyFromBin(entry, delta);
      ASSERT_GE(got, 0.0);
      worst = std::max(worst, std::abs(got - exact));
      ASSERT_NEAR(got, exact, 2e-7) << "e " << e << " ln(1-a) " << l;
    }
  }
  std::printf("worst absolute transparency error %.3g\n", worst);
}

// The shade table of a one-hue TF: every entry's intensity is its colour in the hue channel and
// its opacity 1 - (1 - a)^e within the bins' bound, for a ray length e off its bin's centre.
TEST(OpacityTables, ShadeTableGivesTheHueAndTheCorrectedOpacity) {
  const volume::TransferFunction tf =
      volume::TransferFunction::parse("0:0:0:0:0,0.4:0:0.2:0.1:0.05,1:0:1:0.5:0.9");
  const TfTable table(tf, tableSizeFor(volume::SampleType::kUint8));
  ASSERT_TRUE(table.oneHue);
  ASSERT_EQ(table.hueChannel, 1);
  const float e = 1.2345f;  // a rotated parallel view: between bin centres
  OpacityTables tables;
  tables.build(table, e, e);
  const int b = OpacityTables::binOf(e);
  ASSERT_GE(tables.offsetOf(b), 0);
  const float delta = e / OpacityTables::centreOf(b) - 1.0f;
  ASSERT_NE(delta, 0.0f);
  std::vector<ShadeEntry> shades;
  buildShadeTable(table, table.hueChannel, tables.entries() + tables.offsetOf(b), delta, shades);
  ASSERT_EQ(shades.size(), static_cast<size_t>(table.size) + 1);
  for (int i = 0; i < table.size; ++i) {
    const double v = static_cast<double>(i) / (table.size - 1);
    const glm::dvec4 c = tf.evaluate(v);
    ASSERT_NEAR(shades[static_cast<size_t>(i)].intensity, c.g, 1e-6) << "entry " << i;
    const double exact = 1.0 - std::pow(1.0 - c.a, static_cast<double>(e));
    ASSERT_NEAR(shades[static_cast<size_t>(i)].opacity, exact, 3e-7) << "entry " << i;
  }
}

TEST(OpacityTables, BuildsOnlyTheBinsAskedForAndReusesThem) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const TfTable table(tf, tableSizeFor(volume::SampleType::kUint8));
  OpacityTables tables;
  tables.build(table, 1.0f, 1.0f);
  EXPECT_EQ(tables.offsetOf(OpacityTables::binOf(1.0f)), 0);
  EXPECT_EQ(tables.offsetOf(OpacityTables::binOf(1.5f)), -1);
  const size_t one = tables.memoryBytes();
  EXPECT_EQ(one, (static_cast<size_t>(table.size) + 1) * sizeof(OpacityEntry));
  tables.build(table, 1.0f, 2.0f);  // one octave: 32 bins plus its upper edge
  EXPECT_EQ(tables.memoryBytes(), 33 * one);
  tables.build(table, 1.2f, 1.8f);  // inside: nothing new
  EXPECT_EQ(tables.memoryBytes(), 33 * one);
  // Transparent entries stay exactly transparent, opaque ones exactly 0 after correction.
  ASSERT_GE(tables.offsetOf(OpacityTables::binOf(1.5f)), 0);
  const OpacityEntry* bin = tables.entries() + tables.offsetOf(OpacityTables::binOf(1.5f));
  EXPECT_EQ(transparencyFromBin(bin[0], 0.01f), 1.0f);
  EXPECT_LT(transparencyFromBin(bin[table.size - 1], 0.01f), 1e-30f);
}

TEST(OpacityTables, MemoryBudgetLeavesRaysToTheExponential) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const TfTable table(tf, kFullTableSize);
  OpacityTables tables;
  tables.build(table, 1.0f, 1000.0f);  // ten octaves of 512 KiB bins: more than the budget
  EXPECT_LE(tables.memoryBytes(), OpacityTables::kMemoryBudget);
  EXPECT_GE(tables.offsetOf(OpacityTables::binOf(1.0f)), 0);
  EXPECT_EQ(tables.offsetOf(OpacityTables::binOf(900.0f)), -1);
}

TEST(TfTable, ByteVolumesGetSixteenEntriesPerValue) {
  const volume::TransferFunction tf = volume::TransferFunction::parse("ramp");
  const TfTable table(tf, tableSizeFor(volume::SampleType::kUint8));
  EXPECT_EQ(table.size, 4081);
  for (int x = 0; x < 256; ++x) EXPECT_EQ(table.indexOf(x / 255.0), 16 * x);
  EXPECT_EQ(table.indexOf(std::nan("")), table.nanIndex());
  EXPECT_EQ(tableSizeFor(volume::SampleType::kUint16), 65535);
  EXPECT_EQ(tableSizeFor(volume::SampleType::kFloat32), 65535);
}

}  // namespace
}  // namespace sw::compositor
