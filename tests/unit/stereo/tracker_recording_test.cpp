// Tracker CSV files: parsing, interpolation and errors. Oracles: hand-written files whose
// interpolated poses are known in closed form (linear position; slerp between rotations
// about one axis is the rotation by the interpolated angle); tolerance 1e-12 (a few
// roundings in slerp's sines). Every error must name file:line.

#include "stereo/tracker_recording.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <numbers>

#include "core/error.h"
#include "stereo/head_path.h"
#include "test_support.h"

namespace sw::stereo {
namespace {

std::string errorOf(const std::string& text, const std::string& name = "head.csv") {
  try {
    parseTrackerCsv(text, name);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(TrackerRecording, ParsesHeaderCommentsAndBlankLines) {
  const TrackerRecording r = parseTrackerCsv(
      "# recorded by hand\n"
      "time,x,y,z,qw,qx,qy,qz\n"
      "\n"
      "0.0, 0, 1.7, 0.5, 1, 0, 0, 0   # start\n"
      "1.0, 1, 1.7, 0.5, 1, 0, 0, 0\r\n",
      "head.csv");
  ASSERT_EQ(r.samples().size(), 2u);
  EXPECT_EQ(r.startTime(), 0.0);
  EXPECT_EQ(r.endTime(), 1.0);
  EXPECT_EQ(r.samples()[1].head.positionRoom, glm::dvec3(1.0, 1.7, 0.5));
}

TEST(TrackerRecording, HeaderIsOptionalAndScaledByTheUnit) {
  const TrackerRecording r = parseTrackerCsv("0,100,170,50,1,0,0,0\n", "head.csv", 0.01);
  EXPECT_NEAR(r.samples()[0].head.positionRoom.y, 1.7, 1e-15);
}

TEST(TrackerRecording, InterpolatesLinearlyAndBySlerpAndClampsOutside) {
  const double pi = std::numbers::pi;
  // Heading 0 at t = 1, heading 90 degrees at t = 3 (about +y).
  const glm::dquat q1 = glm::angleAxis(pi / 2, glm::dvec3(0, 1, 0));
  const std::string text = "1, 0, 0, 0, 1, 0, 0, 0\n3, 2, 4, -6, " + std::to_string(q1.w) +
                           ", 0, " + std::to_string(q1.y) + ", 0\n";
  const TrackerRecording r = parseTrackerCsv(text, "head.csv");
  const HeadPose mid = r.at(1.5);  // a quarter of the way
  EXPECT_NEAR(mid.positionRoom.x, 0.5, 1e-12);
  EXPECT_NEAR(mid.positionRoom.y, 1.0, 1e-12);
  EXPECT_NEAR(mid.positionRoom.z, -1.5, 1e-12);
  const glm::dquat expected = glm::angleAxis(pi / 8, glm::dvec3(0, 1, 0));
  // std::to_string keeps 6 decimals: the file's quaternion is q1 to 1e-6, renormalised.
  EXPECT_NEAR(std::abs(glm::dot(mid.roomFromHead, expected)), 1.0, 1e-11);
  EXPECT_EQ(r.at(0.0).positionRoom, glm::dvec3(0.0));
  EXPECT_EQ(r.at(10.0).positionRoom, glm::dvec3(2, 4, -6));
  EXPECT_EQ(r.at(3.0).positionRoom, glm::dvec3(2, 4, -6));
}

TEST(TrackerRecording, SlerpTakesTheShorterArc) {
  // q and -q are the same rotation; the file may flip signs between samples.
  const double h = std::sqrt(0.5);
  const TrackerRecording r = parseTrackerCsv(
      "0, 0,0,0, 1, 0, 0, 0\n"
      "1, 0,0,0, " +
          std::to_string(-h) + ", 0, " + std::to_string(-h) + ", 0\n",
      "head.csv");
  const glm::dquat mid = r.at(0.5).roomFromHead;
  // Halfway along the shorter arc: 45 degrees about +y (up to sign).
  const glm::dquat expected = glm::angleAxis(std::numbers::pi / 4, glm::dvec3(0, 1, 0));
  EXPECT_NEAR(std::abs(glm::dot(mid, expected)), 1.0, 1e-11);
}

TEST(TrackerRecording, ErrorsNameFileAndLine) {
  EXPECT_EQ(errorOf("0,0,0,0,1,0,0,0\n0.5,0,0\n"),
            "head.csv:2: expected 8 comma-separated values time,x,y,z,qw,qx,qy,qz, got 3 in "
            "'0.5,0,0'");
  EXPECT_NE(
      errorOf("# c\n0,0,zero,0,1,0,0,0\n").find("head.csv:2 (column y): expected a finite number"),
      std::string::npos);
  EXPECT_NE(errorOf("0,0,0,0,1,0,0,0\n\n0,1,0,0,1,0,0,0\n")
                .find("head.csv:3: time 0 does not increase (line 1 has time 0)"),
            std::string::npos);
  EXPECT_NE(
      errorOf("0,0,0,0,2,0,0,0\n").find("head.csv:1: the orientation qw,qx,qy,qz has length 2"),
      std::string::npos);
  EXPECT_NE(errorOf("time,x,y,z,qw,qx,qy,qz\n# nothing\n")
                .find("head.csv: the tracker file holds no samples"),
            std::string::npos);
  // A header anywhere but first is not a header.
  EXPECT_NE(errorOf("0,0,0,0,1,0,0,0\ntime,x,y,z,qw,qx,qy,qz\n").find("head.csv:2 (column time)"),
            std::string::npos);
  EXPECT_NE(errorOf("0,0,0,0,1,0,0,0,7\n").find("head.csv:1: expected 8"), std::string::npos);
}

TEST(TrackerRecording, LoadsFromAFile) {
  test::ScratchDir dir;
  test::writeText(dir.file("h.csv"), "0,0,1.7,0,1,0,0,0\n");
  EXPECT_EQ(loadTrackerCsv(dir.file("h.csv")).samples().size(), 1u);
  try {
    loadTrackerCsv(dir.file("missing.csv"));
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.csv: cannot open"), std::string::npos);
  }
}

TEST(TrackerRecording, TimesMustBeFiniteAndWithinTheDocumentedRange) {
  // 1e300 s once reached a double-to-int64 cast of duration * rate (undefined: it aborted).
  const std::string first = "0,0,1.7,1.2,1,0,0,0\n";
  for (const std::string time : {"1e300", "-1e300", "2e10", "1e10000", "nan", "inf"}) {
    const std::string message = errorOf(first + time + ",0,1.7,1.2,1,0,0,0\n");
    EXPECT_EQ(message.rfind("head.csv:2", 0), 0u) << message;
  }
  EXPECT_NE(errorOf(first + "1e300,0,1.7,1.2,1,0,0,0\n").find("outside [-1e+10, 1e+10] s"),
            std::string::npos)
      << errorOf(first + "1e300,0,1.7,1.2,1,0,0,0\n");
  // The ends of the range are allowed.
  EXPECT_EQ(parseTrackerCsv("-1e10,0,1.7,1.2,1,0,0,0\n1e10,0,1.7,1.2,1,0,0,0\n", "h.csv")
                .samples()
                .size(),
            2u);
}

TEST(TrackerRecording, ARecordingCoveringTooManyFramesIsRefused) {
  // 2e10 s at 10000 frames/s would be 2e14 frames; the frame count once wrapped to negative.
  const TrackerRecording r =
      parseTrackerCsv("-1e10,0,1.7,1.2,1,0,0,0\n1e10,0,1.7,1.2,1,0,0,0\n", "long.csv");
  try {
    HeadPath::tracked(r, VolumePlacement{}, 10000.0);
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("more than 10000000 frames"), std::string::npos)
        << error.what();
  }
  // Given a frame count, the recording's length does not matter.
  EXPECT_EQ(HeadPath::tracked(r, VolumePlacement{}, 10000.0, 5).frameCount(), 5);
  // 999.5 s at 10000 frames/s is 9995001 frames; 1000 s would be 10000001, one too many.
  const TrackerRecording longest =
      parseTrackerCsv("0,0,1.7,1.2,1,0,0,0\n999.5,0,1.7,1.2,1,0,0,0\n", "ok.csv");
  EXPECT_EQ(HeadPath::tracked(longest, VolumePlacement{}, 10000.0).frameCount(), 9995001);
  const TrackerRecording tooLong =
      parseTrackerCsv("0,0,1.7,1.2,1,0,0,0\n1000,0,1.7,1.2,1,0,0,0\n", "ok.csv");
  EXPECT_THROW(HeadPath::tracked(tooLong, VolumePlacement{}, 10000.0), Error);
}

TEST(TrackerRecording, ErrorsQuoteAShortPrintableExcerptOfTheLine) {
  // A tracker path pointing at some other file must not copy that file into the message.
  const std::string secret = "root:x:0:0:" + std::string(5000, 's') + "\x01\x02";
  const std::string message = errorOf(secret + "\n");
  EXPECT_EQ(message.rfind("head.csv:1", 0), 0u) << message;
  EXPECT_LT(message.size(), 300u) << message;
  EXPECT_EQ(message.find(std::string(100, 's')), std::string::npos);
  const std::string fields = errorOf("0," + std::string(5000, 'z') + ",0,0,1,0,0,0\n");
  EXPECT_LT(fields.size(), 300u) << fields;
}

}  // namespace
}  // namespace sw::stereo
