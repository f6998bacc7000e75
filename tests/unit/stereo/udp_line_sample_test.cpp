// shearwall's udp-lines tracker datagram: "head T X Y Z QW QX QY QZ". Oracle: hand-written
// lines whose numbers come back exactly; the quaternion is renormalised, so a slightly long
// one comes back with length 1 (to 1e-15).

#include "stereo/udp_line_sample.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace sw::stereo {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseUdpLineSample(text);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(UdpLineSample, ReadsOneLine) {
  const UdpLineSample s = parseUdpLineSample("head 12.5 0.1 1.7\t-0.25 1 0 0 0\r\n");
  EXPECT_EQ(s.time, 12.5);
  EXPECT_EQ(s.position, glm::dvec3(0.1, 1.7, -0.25));
  EXPECT_EQ(s.trackerFromHead, glm::dquat(1, 0, 0, 0));
  const UdpLineSample long_ = parseUdpLineSample("head 0 0 0 0 1.0005 0 0 0");
  EXPECT_NEAR(glm::length(long_.trackerFromHead), 1.0, 1e-15);
}

TEST(UdpLineSample, BadLinesNameTheField) {
  const struct {
    std::string text, expected;
  } cases[] = {
      {"", "expected 'head T X Y Z QW QX QY QZ'"},
      {"hand 0 0 0 0 1 0 0 0", "got 'hand 0 0 0 0 1 0 0 0'"},
      {"head 0 0 0 0 1 0 0", "expected 8 numbers after 'head'"},
      {"head 0 0 0 0 1 0 0 0 0", "got 9"},
      {"head 0 nan 0 0 1 0 0 0", "X: 'nan' is not finite"},
      {"head 0 0 1e9 0 1 0 0 0", "Y: '1e9' is outside"},
      {"head 1e300 0 0 0 1 0 0 0", "T: '1e300' is outside"},
      {"head 0 0 0 0 0.5 0 0 0", "has length 0.5"},
      {"head 0 0 0 0 1 0 0 0\nhead 0 0 0 0 1 0 0 0", "one line a datagram"},
  };
  for (const auto& c : cases)
    EXPECT_NE(errorOf(c.text).find(c.expected), std::string::npos)
        << c.text << "\n  gave: " << errorOf(c.text);
}

}  // namespace
}  // namespace sw::stereo
