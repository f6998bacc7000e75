// Session files (tools/common/session_file.h, docs/sessions.md). The round trip's oracle is
// the session written: every field read back equals it exactly (JSON numbers are written in
// their shortest round-trip form), with values chosen unlike the defaults so that a field the
// writer or reader dropped would show. The errors are checked by their text: the file and the
// field named, one line.

#include "common/session_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.h"

namespace sw::tools {
namespace {

using ::testing::HasSubstr;

Session unusualSession() {
  Session s;
  s.volume = "synthetic:engine:32x32x14";
  s.camera.projection = Projection::kParallel;
  s.camera.eye = {0.1 / 3.0, 1.7, -2.9};
  s.camera.center = {0.05, -0.1, 0.2};
  s.camera.up = {0.0, 0.0, 1.0};
  s.camera.fovyDeg = 41.5;
  s.camera.orthoHeight = 1.0 / 7.0;
  s.width = 37;
  s.height = 23;
  s.render.transferFunction =
      volume::TransferFunction::parse("0:0:0:0:0,0.3:0.1:0.2:0.3:0.4,1:1:1:1:0.7");
  s.render.quality = 1.75;
  s.render.interpolation = compositor::Interpolation::kNearest;
  s.render.earlyTermination = 0.95;
  s.render.opacityCorrection = compositor::OpacityCorrection::kPerFrame;
  s.render.classification = compositor::Classification::kPreIntegrated;
  s.render.sliceSamples = 7;
  s.render.background = {0.25, 0.5, 1.0 / 3.0};
  s.stereo = "anaglyph";
  s.eyeSeparation = 0.045;
  return s;
}

TEST(SessionFile, RoundTripKeepsEveryField) {
  test::ScratchDir scratch;
  const Session written = unusualSession();
  writeSession(written, scratch.file("s.json"));
  const Session read = readSession(scratch.file("s.json"));
  EXPECT_EQ(read.volume, written.volume);
  EXPECT_EQ(read.camera.projection, written.camera.projection);
  EXPECT_EQ(read.camera.eye, written.camera.eye);
  EXPECT_EQ(read.camera.center, written.camera.center);
  EXPECT_EQ(read.camera.up, written.camera.up);
  EXPECT_EQ(read.camera.fovyDeg, written.camera.fovyDeg);
  EXPECT_EQ(read.camera.orthoHeight, written.camera.orthoHeight);
  EXPECT_EQ(read.width, written.width);
  EXPECT_EQ(read.height, written.height);
  EXPECT_EQ(read.render.transferFunction.text(), written.render.transferFunction.text());
  EXPECT_EQ(read.render.quality, written.render.quality);
  EXPECT_EQ(read.render.interpolation, written.render.interpolation);
  EXPECT_EQ(read.render.earlyTermination, written.render.earlyTermination);
  EXPECT_EQ(read.render.opacityCorrection, written.render.opacityCorrection);
  EXPECT_EQ(read.render.classification, written.render.classification);
  EXPECT_EQ(read.render.sliceSamples, written.render.sliceSamples);
  EXPECT_EQ(read.render.background, written.render.background);
  EXPECT_EQ(read.stereo, written.stereo);
  EXPECT_EQ(read.eyeSeparation, written.eyeSeparation);
  EXPECT_EQ(sessionText(read), sessionText(written));
}

TEST(SessionFile, AShortFileTakesTheDefaultsAndARelativeVolumeIsBesideIt) {
  const Session s =
      parseSession(R"({"shearwall_session": 1, "volume": "data/head.nrrd"})", "/tmp/views/s.json");
  EXPECT_EQ(s.volume, "/tmp/views/data/head.nrrd");
  EXPECT_EQ(s.camera.projection, Projection::kPerspective);
  EXPECT_EQ(s.width, 512);
  EXPECT_EQ(s.render.transferFunction.text(), volume::TransferFunction::ramp().text());
}

TEST(SessionFile, ErrorsNameTheFileAndTheField) {
  const auto error = [](const std::string& text) {
    return test::errorOf([&] { parseSession(text, "v.json"); });
  };
  EXPECT_THAT(error("{"), HasSubstr("v.json: not a JSON session file"));
  EXPECT_THAT(error(R"({"volume": "x"})"), HasSubstr("v.json: shearwall_session: missing"));
  EXPECT_THAT(error(R"({"shearwall_session": 2})"), HasSubstr("shearwall_session: expected"));
  EXPECT_THAT(error(R"({"shearwall_session": 1, "camra": {}})"),
              HasSubstr("v.json: camra: unknown key"));
  EXPECT_THAT(error(R"({"shearwall_session": 1, "camera": {"eye": [1, 2]}})"),
              HasSubstr("v.json: camera.eye: expected three numbers"));
  EXPECT_THAT(error(R"({"shearwall_session": 1, "camera": {"eye": [0, 0, 0]}})"),
              HasSubstr("v.json: camera: --center: the center equals the eye"));
  EXPECT_THAT(
      error(R"({"shearwall_session": 1, "render": {"quality": 20}})"),
      HasSubstr(
          "v.json: render.quality: expected intermediate pixels per voxel in (0, 16], got 20"));
  EXPECT_THAT(error(R"({"shearwall_session": 1, "image": {"width": 0}})"),
              HasSubstr("v.json: image.width: expected a whole number in [1, 16384]"));
  EXPECT_THAT(error(R"({"shearwall_session": 1, "transfer_function": "0:1:1"})"),
              HasSubstr("v.json: transfer_function: a control point is v:r:g:b:a"));
  EXPECT_THAT(error(R"({"shearwall_session": 1, "render": {"background": [0, 2, 0]}})"),
              HasSubstr("v.json: render.background: expected three numbers"));
}

TEST(SessionFile, AnOversizedFileIsRefusedBeforeItIsRead) {
  test::ScratchDir scratch;
  test::writeText(scratch.file("big.json"), std::string((1 << 20) + 1, ' '));
  EXPECT_THAT(test::errorOf([&] { readSession(scratch.file("big.json")); }),
              HasSubstr("larger than"));
}

}  // namespace
}  // namespace sw::tools
