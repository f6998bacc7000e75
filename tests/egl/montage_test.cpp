// The montage as a picture for a person (src/pipes/montage.h): opaque by default, grey
// gaps, each tile labelled with its pipe name by the 5x7 font of label_font.h; alpha kept
// only on request. No GL is used: montage and font are plain image code in the pipes
// module. Oracles are positions worked out by hand from the layout rules in montage.h
// (a CAVE unfolded into a cross, 2-pixel gaps) and glyph bitmaps read off label_font.cpp's
// table; colours are compared exactly (they are copied, not computed).

#include "pipes/montage.h"

#include <gtest/gtest.h>

#include <glm/vec4.hpp>

#include "core/image.h"
#include "pipes/label_font.h"

namespace sw::pipes {
namespace {

Image filled(int width, int height, const glm::vec4& value) {
  Image image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) image.at(x, y) = value;
  return image;
}

MontageTile tileFacing(const Image& image, const glm::dvec3& normal, std::string label = {}) {
  MontageTile t;
  t.image = &image;
  t.normalRoom = normal;
  t.label = std::move(label);
  return t;
}

const glm::vec4 kPixel(0.2f, 0.4f, 0.6f, 0.5f);

TEST(Montage, OneTileIsTheTileMadeOpaque) {
  const Image front = filled(40, 30, kPixel);
  const Image out = montage({tileFacing(front, {0, 0, 1})});
  ASSERT_EQ(out.width(), 40);
  ASSERT_EQ(out.height(), 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) EXPECT_EQ(out.at(x, y), glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
}

TEST(Montage, KeepAlphaGivesTheTileAsItIs) {
  const Image front = filled(40, 30, kPixel);
  const Image out = montage({tileFacing(front, {0, 0, 1})}, MontageStyle{.keepAlpha = true});
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) EXPECT_EQ(out.at(x, y), kPixel);
}

// A left wall (normal +x) goes in the cross's first column, the front wall in the second,
// with a 2-pixel gap between them: left wall x in [0, 20), gap [20, 22), front [22, 62).
TEST(Montage, GapsBetweenWallsAreOpaqueGreyOrTransparentWithKeepAlpha) {
  const Image left = filled(20, 30, glm::vec4(1, 0, 0, 0.25f));
  const Image front = filled(40, 30, kPixel);
  const std::vector<MontageTile> tiles{tileFacing(left, {1, 0, 0}), tileFacing(front, {0, 0, 1})};
  const MontageStyle grey;
  const Image out = montage(tiles, grey);
  ASSERT_EQ(out.width(), 62);
  ASSERT_EQ(out.height(), 30);
  for (int y = 0; y < 30; ++y) {
    EXPECT_EQ(out.at(19, y), glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(out.at(20, y), glm::vec4(grey.gapColour, 1.0f));
    EXPECT_EQ(out.at(21, y), glm::vec4(grey.gapColour, 1.0f));
    EXPECT_EQ(out.at(22, y), glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
  }
  const Image kept = montage(tiles, MontageStyle{.keepAlpha = true});
  for (int y = 0; y < 30; ++y) {
    EXPECT_EQ(kept.at(20, y), glm::vec4(0.0f));
    EXPECT_EQ(kept.at(19, y), glm::vec4(1, 0, 0, 0.25f));
  }
}

// Tiles under 160 pixels high get scale 1: the label's backing box starts one pixel into
// the tile, the first glyph one more pixel in. 'I' is rows 0x0E, 0x04, ...: its top row
// lights glyph columns 1..3, its second row column 2 only.
TEST(Montage, LabelsSayThePipeNameInTheTopLeftCorner) {
  const Image front = filled(60, 40, kPixel);
  const glm::vec4 ink(1.0f, 0.85f, 0.2f, 1.0f), box(0.05f, 0.05f, 0.05f, 1.0f);
  const Image out = montage({tileFacing(front, {0, 0, 1}, "I")});
  const int gx = 2, gy = 2;  // the glyph's top-left pixel
  EXPECT_EQ(out.at(1, 1), box);
  EXPECT_EQ(out.at(gx + 0, gy), box);
  EXPECT_EQ(out.at(gx + 1, gy), ink);
  EXPECT_EQ(out.at(gx + 2, gy), ink);
  EXPECT_EQ(out.at(gx + 3, gy), ink);
  EXPECT_EQ(out.at(gx + 4, gy), box);
  EXPECT_EQ(out.at(gx + 1, gy + 1), box);
  EXPECT_EQ(out.at(gx + 2, gy + 1), ink);
  // The box ends labelWidth("I", 1) = 7 pixels after it starts, 9 rows high.
  EXPECT_EQ(out.at(1 + 6, 1 + 8), box);
  EXPECT_EQ(out.at(1 + 7, 1), glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
  EXPECT_EQ(out.at(1, 1 + 9), glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));

  const Image unlabelled =
      montage({tileFacing(front, {0, 0, 1}, "I")}, MontageStyle{.labels = false});
  EXPECT_EQ(unlabelled.at(gx + 1, gy), glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
}

TEST(Montage, LabelsGrowWithTallTilesAndStayInsideSmallImages) {
  EXPECT_EQ(labelWidth("AB", 1), 13);  // 2 glyphs of 5 + 1 spacing + 1 border each side
  EXPECT_EQ(labelWidth("AB", 3), 39);
  EXPECT_EQ(labelWidth("", 2), 0);
  // 480 high: scale 3, so the glyph of 'I' starts at 3 + 3 = 6 and its top row is 3 high.
  const Image tall = filled(100, 480, kPixel);
  const Image out = montage({tileFacing(tall, {0, 0, 1}, "I")});
  const glm::vec4 ink(1.0f, 0.85f, 0.2f, 1.0f);
  EXPECT_EQ(out.at(6 + 3, 6), ink);
  EXPECT_EQ(out.at(6 + 3 + 2, 6 + 2), ink);
  EXPECT_NE(out.at(6 + 2, 6), ink);
  // A label longer than a tiny image is clipped, not written out of bounds.
  Image tiny = filled(4, 3, kPixel);
  drawLabel(tiny, 1, 1, "A LONG LABEL", 2, glm::vec3(ink));
  EXPECT_EQ(tiny.at(0, 0), kPixel);
}

TEST(Montage, OpaqueCopyKeepsColourAndSetsAlphaToOne) {
  Image image = filled(3, 2, kPixel);
  image.at(1, 1) = glm::vec4(0.0f);
  const Image out = opaqueCopy(image);
  EXPECT_EQ(out.at(0, 0), glm::vec4(0.2f, 0.4f, 0.6f, 1.0f));
  EXPECT_EQ(out.at(1, 1), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(image.at(0, 0), kPixel);
}

}  // namespace
}  // namespace sw::pipes
