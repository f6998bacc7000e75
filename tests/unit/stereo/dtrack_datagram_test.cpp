// DTrack2 ASCII datagrams: the records shearwall reads (fr, ts, 6d, 6df2), the ones it skips,
// and malformed ones. Oracles: hand-written datagrams in DTrack's format (a 6d position of
// three values, as DTrack2 sends it, or of six with Euler angles, as older versions did)
// whose fields are known; the matrix is column-wise, so b0 b1 b2 must come back as the first
// column. Numbers are compared exactly (they are short decimals read by from_chars).

#include "stereo/dtrack_datagram.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace sw::stereo {
namespace {

// A body turned 90 degrees about the tracker's z axis: its x axis along the tracker's +y.
const std::string kTurned = "[0 1 0 -1 0 0 0 0 1]";

std::string errorOf(const std::string& text) {
  try {
    parseDTrackDatagram(text);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(DTrackDatagram, Reads6dBodiesFrameCounterAndTimeStamp) {
  const DTrackDatagram d = parseDTrackDatagram(
      "fr 21931\r\nts 39596.024292\r\n"
      "6dcal 2\r\n"
      "6d 2 [0 1.000][326.848 -187.216 109.503 -160.4704 -3.6963 -7.0913]" +
      kTurned + " [3 0.5][1 2 3][1 0 0 0 1 0 0 0 1]\r\n3d 0\r\n");
  ASSERT_TRUE(d.frameCounter);
  EXPECT_EQ(*d.frameCounter, 21931u);
  ASSERT_TRUE(d.timestampS);
  EXPECT_EQ(*d.timestampS, 39596.024292);
  ASSERT_EQ(d.bodies.size(), 2u);
  EXPECT_EQ(d.bodies[0].id, 0);
  EXPECT_EQ(d.bodies[0].quality, 1.0);
  EXPECT_EQ(d.bodies[0].positionMm, glm::dvec3(326.848, -187.216, 109.503));
  // Column-wise: the first three numbers are the image of the body's x axis.
  EXPECT_EQ(d.bodies[0].trackerFromBody[0], glm::dvec3(0, 1, 0));
  EXPECT_EQ(d.bodies[0].trackerFromBody[1], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(d.bodies[1].id, 3);
  EXPECT_EQ(d.bodies[1].quality, 0.5);
}

TEST(DTrackDatagram, Reads6df2FlysticksWithButtonsAndControllers) {
  const DTrackDatagram d =
      parseDTrackDatagram("6df2 2 1 [1 0.9 40 2][10 20 30][1 0 0 0 1 0 0 0 1][5 1 -0.5 0.25]\n");
  EXPECT_EQ(d.flysticksDefined, 2);
  ASSERT_EQ(d.flysticks.size(), 1u);
  const DTrackFlystick& f = d.flysticks[0];
  EXPECT_EQ(f.pose.id, 1);
  EXPECT_EQ(f.pose.positionMm, glm::dvec3(10, 20, 30));
  EXPECT_EQ(f.buttonCount, 40);
  EXPECT_EQ(f.buttonWords, (std::vector<uint32_t>{5, 1}));  // 40 buttons: two words
  EXPECT_EQ(f.controllers, (std::vector<double>{-0.5, 0.25}));
}

TEST(DTrackDatagram, AnEmpty6dAndAnUntrackedBodyAreValid) {
  const DTrackDatagram empty = parseDTrackDatagram("fr 1\n6d 0\n");
  EXPECT_TRUE(empty.hasBodies);
  EXPECT_TRUE(empty.bodies.empty());
  EXPECT_FALSE(parseDTrackDatagram("fr 1\n3d 0\n").hasBodies);
  const DTrackDatagram d = parseDTrackDatagram("6d 1 [2 -1][0 0 0 0 0 0][1 0 0 0 1 0 0 0 1]");
  ASSERT_EQ(d.bodies.size(), 1u);
  EXPECT_EQ(d.bodies[0].quality, -1.0);
}

TEST(DTrackDatagram, BadRecordsNameTheLineRecordAndField) {
  const std::string body = "[0 1][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1]";
  const struct {
    std::string text, expected;
  } cases[] = {
      {"6d 2 " + body, "line 1 ('6d'): body 2 of 2 [id qu]: expected '['"},
      {"6d 1 " + body + body, "unexpected text after the last field"},
      {"6d 1 [0 1][1 2 3 0 0][1 0 0 0 1 0 0 0 1]",
       "body 1 of 1 position: expected 3 or 6 values, got 5"},
      {"6d 1 [0 1][nan 2 3 0 0 0][1 0 0 0 1 0 0 0 1]", "position: 'nan' is not finite"},
      {"6d 1 [0 1][inf 2 3 0 0 0][1 0 0 0 1 0 0 0 1]", "position: 'inf' is not finite"},
      {"6d 1 [0 1][1e300 2 3 0 0 0][1 0 0 0 1 0 0 0 1]", "position: '1e300' is outside"},
      {"6d 1 [0 1][1 2 3 0 0 0][1 0 0 0 1 0 0 0 -1]", "is not a rotation matrix"},
      {"6d 1 [0 1][1 2 3 0 0 0][2 0 0 0 1 0 0 0 1]", "b0: '2' is outside"},
      {"6d 1 [0 7][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1]", "quality: '7' is outside -1 .. 1"},
      {"6d 1 [-3 1][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1]", "id: -3 is outside"},
      {"6d 99999 " + body, "the body count: 99999 is outside 0..256"},
      {"6d x", "the body count: expected an integer, got 'x'"},
      {"6d 1 [0 1][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1", "rotation: no closing ']'"},
      {"fr 1\nfr 2", "line 2 ('fr'): a second frame counter"},
      {"fr -1", "the frame counter: -1 is outside"},
      {"ts nan", "the time stamp: 'nan' is not finite"},
      {"6d 0\n6d 0", "line 2 ('6d'): a second 6d record"},
      {"6df2 1 2", "the flystick count: 2 is outside 0..1"},
      {"6df2 1 1 [0 1 40 1][1 2 3][1 0 0 0 1 0 0 0 1][1 0]",
       "buttons and controllers: expected 3 values, got 2"},
      {"6df2 1 1 [0 1 1 1][1 2 3][1 0 0 0 1 0 0 0 1][1 2]", "controller: '2' is outside -1 .. 1"},
      {"6df2 1 1 [0 1 0 0][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1][]", "expected 3 values, got 6"},
      {"6df2 1 1 [0 1 999 0][1 2 3][1 0 0 0 1 0 0 0 1][]", "nbt: 999 is outside 0..256"},
  };
  for (const auto& c : cases)
    EXPECT_NE(errorOf(c.text).find(c.expected), std::string::npos)
        << c.text << "\n  gave: " << errorOf(c.text);
}

TEST(DTrackDatagram, BinaryGarbageIsOneErrorQuotingPrintableText) {
  const std::string garbage = std::string("6d \x01\xff\x80", 6);
  const std::string error = errorOf(garbage);
  // Three non-printable bytes, each quoted as '?'.
  EXPECT_NE(error.find("expected an integer, got '" + std::string(3, '?') + "'"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace sw::stereo
