// Loading and validating display configurations. Each kind of problem gets a small bad
// file, derived from a valid two-wall CAVE corner by one edit, and the test checks that the
// error names the file, the line of the offending key (the oracle: the line where the test
// put it) and the key, and says what is wrong. Geometry read back from good files is
// compared with the values written (exact, or 1e-15 m where a unit is scaled).

#include "stereo/display_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "test_support.h"

namespace sw::stereo {
namespace {

const std::string kBase = R"(units = "m"

[observer]
position = [0.0, 1.7, 1.2]
iod = 0.064

[volume]
centre = [0.0, 1.2, 0.0]
size = 1.0

[[screen]]
name = "front"
lower_left = [-1.5, 0.0, -1.5]
lower_right = [1.5, 0.0, -1.5]
upper_left = [-1.5, 3.0, -1.5]

[[screen]]
name = "left"
lower_left = [-1.5, 0.0, 1.5]
lower_right = [-1.5, 0.0, -1.5]
upper_left = [-1.5, 3.0, 1.5]

[[pipe]]
name = "front-left"
screen = "front"
eye = "left"
size = [1024, 1024]
group = 0

[[pipe]]
name = "left-left"
screen = "left"
eye = "left"
size = [1024, 1024]
group = 1
)";

// kBase with the first occurrence of `from` replaced by `to` (which must exist).
std::string edit(const std::string& from, const std::string& to, std::string text = kBase) {
  return test::replacedFirst(std::move(text), from, to);
}

using test::lineOf;

class DisplayConfigTest : public ::testing::Test {
 protected:
  std::string load(const std::string& text) {
    const std::string path = mDir.file("display.toml");
    test::writeText(path, text);
    try {
      loadDisplayConfig(path);
    } catch (const Error& error) {
      return error.what();
    }
    return "no error";
  }

  // The error for `text` starts with "<file>:<line of marker>:", names 'key' and says
  // `phrase`.
  void expectError(const std::string& text, const std::string& marker, const std::string& key,
                   const std::string& phrase) {
    const std::string message = load(text);
    const std::string where =
        mDir.file("display.toml") + ":" + std::to_string(lineOf(text, marker)) + ":";
    EXPECT_EQ(message.rfind(where, 0), 0u) << message << "\n  expected to start with " << where;
    if (!key.empty()) {
      EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
    }
    EXPECT_NE(message.find(phrase), std::string::npos) << message << "\n  expected: " << phrase;
  }

  test::ScratchDir mDir;
};

// [volume] axes names the volume's orientation (docs/orientation.md): voxel by default.
TEST_F(DisplayConfigTest, VolumeAxesAreVoxelOrHeader) {
  EXPECT_FALSE(parseDisplayConfig(kBase, "base.toml").volumeAxesFromHeader);
  EXPECT_TRUE(parseDisplayConfig(edit("size = 1.0", "size = 1.0\naxes = \"header\""), "h.toml")
                  .volumeAxesFromHeader);
  EXPECT_FALSE(parseDisplayConfig(edit("size = 1.0", "size = 1.0\naxes = \"voxel\""), "v.toml")
                   .volumeAxesFromHeader);
  expectError(edit("size = 1.0", "size = 1.0\naxes = \"ras\""), "axes = \"ras\"", "volume.axes",
              "expected \"voxel\" or \"header\", got \"ras\"");
}

TEST_F(DisplayConfigTest, BaseLoads) {
  const std::string path = mDir.file("good.toml");
  test::writeText(path, kBase);
  const DisplayConfig c = loadDisplayConfig(path);
  ASSERT_EQ(c.screens.size(), 2u);
  ASSERT_EQ(c.pipes.size(), 2u);
  EXPECT_EQ(c.groupCount, 2);
  EXPECT_EQ(c.screens[1].lowerRightRoom, glm::dvec3(-1.5, 0.0, -1.5));
  EXPECT_EQ(c.pipes[1].screenIndex, 1u);
  EXPECT_EQ(c.pipes[0].eye, Eye::kLeft);
  EXPECT_EQ(c.pipes[0].outputFile, "front-left.png");
  EXPECT_EQ(c.observer.head.positionRoom, glm::dvec3(0.0, 1.7, 1.2));
  EXPECT_EQ(c.path.kind(), PathKind::kFixed);
}

TEST_F(DisplayConfigTest, SyntaxError) {
  expectError(edit("size = 1.0", "size = = 1.0"), "size = = 1.0", "", "TOML syntax error");
}

TEST_F(DisplayConfigTest, UnknownKeys) {
  expectError(edit("units = \"m\"", "units = \"m\"\nscreens = 3"), "screens = 3", "screens",
              "unknown key");
  expectError(edit("upper_left = [-1.5, 3.0, -1.5]", "upper_lef = [-1.5, 3.0, -1.5]"), "upper_lef",
              "upper_lef", "unknown key");
  expectError(edit("iod = 0.064", "iod = 0.064\nipd = 0.064"), "ipd", "observer.ipd",
              "unknown key");
}

TEST_F(DisplayConfigTest, MissingKeysAndTables) {
  expectError(edit("position = [0.0, 1.7, 1.2]\n", ""), "[observer]", "observer.position",
              "missing");
  expectError(edit("[observer]\nposition = [0.0, 1.7, 1.2]\niod = 0.064\n", ""), "units",
              "observer", "missing");
  expectError(edit("eye = \"left\"\nsize = [1024, 1024]\ngroup = 0", "size = [1024, 1024]"),
              "[[pipe]]", "eye", "missing");
  expectError(edit("lower_right = [1.5, 0.0, -1.5]\n", ""), "[[screen]]", "lower_right", "missing");
}

TEST_F(DisplayConfigTest, WrongTypes) {
  expectError(edit("iod = 0.064", "iod = \"wide\""), "iod = \"wide\"", "observer.iod",
              "expected a number, got a string");
  expectError(edit("position = [0.0, 1.7, 1.2]", "position = [0.0, 1.7]"),
              "position =", "observer.position",
              "an array of three numbers [x, y, z], got an array of 2");
  expectError(edit("size = [1024, 1024]", "size = [1024.0, 768]"), "size = [1024.0", "size",
              "two integers");
  expectError(edit("group = 1", "group = \"one\""), "group = \"one\"", "group",
              "expected an integer, got a string");
  expectError(edit("name = \"front\"", "name = 7"), "name = 7", "name", "expected a string");
}

TEST_F(DisplayConfigTest, Units) {
  expectError(edit("units = \"m\"", "units = \"ft\""), "units", "units", "not a unit");
  // Millimetres written without units = "mm": the first length is 1500 m away.
  std::string mm = edit("position = [0.0, 1.7, 1.2]", "position = [0.0, 1700, 1200]");
  mm = edit("centre = [0.0, 1.2, 0.0]", "centre = [0.0, 1200, 0.0]", mm);
  mm = edit("size = 1.0", "size = 1000", mm);
  mm = edit("lower_left = [-1.5, 0.0, -1.5]", "lower_left = [-1500, 0.0, -1500]", mm);
  expectError(mm, "position = [0.0, 1700", "observer.position", "implausible");
  expectError(edit("iod = 0.064", "iod = 64"), "iod = 64", "observer.iod", "implausible");
  expectError(edit("iod = 0.064", "iod = 0.0064"), "iod = 0.0064", "observer.iod", "implausible");
  expectError(edit("size = 1.0", "size = 500.0"), "size = 500.0", "volume.size", "implausible");
}

TEST_F(DisplayConfigTest, UnitsScaleEveryLength) {
  std::string cm = edit("units = \"m\"", "units = \"cm\"");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"position = [0.0, 1.7, 1.2]", "position = [0, 170, 120]"},
           {"iod = 0.064", "iod = 6.4"},
           {"centre = [0.0, 1.2, 0.0]", "centre = [0, 120, 0]"},
           {"size = 1.0", "size = 100"},
           {"lower_left = [-1.5, 0.0, -1.5]", "lower_left = [-150, 0, -150]"},
           {"lower_right = [1.5, 0.0, -1.5]", "lower_right = [150, 0, -150]"},
           {"upper_left = [-1.5, 3.0, -1.5]", "upper_left = [-150, 300, -150]"},
           {"lower_left = [-1.5, 0.0, 1.5]", "lower_left = [-150, 0, 150]"},
           {"lower_right = [-1.5, 0.0, -1.5]", "lower_right = [-150, 0, -150]"},
           {"upper_left = [-1.5, 3.0, 1.5]", "upper_left = [-150, 300, 150]"}})
    cm = edit(from, to, cm);
  const std::string path = mDir.file("cm.toml");
  test::writeText(path, cm);
  const DisplayConfig c = loadDisplayConfig(path);
  EXPECT_EQ(c.metresPerUnit, 0.01);
  EXPECT_NEAR(c.observer.iod, 0.064, 1e-15);
  EXPECT_NEAR(c.volume.size, 1.0, 1e-15);
  EXPECT_NEAR(c.screens[0].upperLeftRoom.y, 3.0, 1e-15);
  EXPECT_NEAR(c.observer.head.positionRoom.z, 1.2, 1e-15);
}

TEST_F(DisplayConfigTest, NotARectangle) {
  expectError(edit("upper_left = [-1.5, 3.0, -1.5]", "upper_left = [-1.4, 3.0, -1.5]"),
              "upper_left = [-1.4", "upper_left", "not perpendicular");
  expectError(edit("lower_right = [1.5, 0.0, -1.5]", "lower_right = [-1.5, 0.0, -1.5]"),
              "lower_right = [-1.5, 0.0, -1.5]", "lower_right", "zero length");
  expectError(edit("lower_right = [1.5, 0.0, -1.5]", "lower_right = [-1.495, 0.0, -1.5]"),
              "lower_right = [-1.495", "lower_right", "screen width of 0.005");
}

TEST_F(DisplayConfigTest, ObserverBehindAScreen) {
  // The front wall's LR and UL swapped: its front faces -z, away from the observer.
  std::string text = edit("lower_right = [1.5, 0.0, -1.5]", "lower_right = [-1.5, 3.0, -1.5]");
  text = edit("upper_left = [-1.5, 3.0, -1.5]", "upper_left = [1.5, 0.0, -1.5]", text);
  expectError(text, "upper_left = [1.5, 0.0, -1.5]", "upper_left", "stands behind the screen");
  expectError(text, "upper_left = [1.5, 0.0, -1.5]", "upper_left",
              "swap lower_right and upper_left");
  // The centre form suggests turning it with heading.
  std::string centred = edit(
      "lower_left = [-1.5, 0.0, -1.5]\nlower_right = [1.5, 0.0, -1.5]\nupper_left = [-1.5, 3.0, "
      "-1.5]",
      "centre = [0.0, 1.5, -1.5]\nsize = [3.0, 3.0]\nheading = 180");
  expectError(centred, "centre = [0.0, 1.5, -1.5]", "centre", "add 180 to heading");
}

TEST_F(DisplayConfigTest, GapsAndOverlapsBetweenWalls) {
  // The left wall stops 3 mm short of the front wall.
  expectError(edit("lower_right = [-1.5, 0.0, -1.5]\nupper_left = [-1.5, 3.0, 1.5]",
                   "lower_right = [-1.5, 0.0, -1.497]\nupper_left = [-1.5, 3.0, 1.5]"),
              "lower_left = [-1.5, 0.0, 1.5]", "lower_left", "leave a gap of 3 mm");
  // ... or runs 5 mm past it.
  expectError(edit("lower_right = [-1.5, 0.0, -1.5]\nupper_left = [-1.5, 3.0, 1.5]",
                   "lower_right = [-1.5, 0.0, -1.505]\nupper_left = [-1.5, 3.0, 1.5]"),
              "lower_left = [-1.5, 0.0, 1.5]", "lower_left", "overlap by 5 mm");
  // Two coplanar screens overlapping in area.
  const std::string third =
      kBase + "\n[[screen]]\nname = \"patch\"\ncentre = [0.5, 1.5, -1.5]\nsize = [1.0, 1.0]\n";
  expectError(third, "centre = [0.5, 1.5, -1.5]", "centre", "lie in one plane and overlap");
}

TEST_F(DisplayConfigTest, WallBezelsAreNotSeamsButTilesMeetOtherScreens) {
  // The front wall as 2 x 2 tiles with 3 mm bezels: gaps in the seam check's range, on
  // purpose, so they are not reported; the left wall still meets the tiles' outer edges.
  const std::string tiled =
      edit("upper_left = [-1.5, 3.0, -1.5]",
           "upper_left = [-1.5, 3.0, -1.5]\nwall = { rows = 2, cols = 2, bezel = 0.003 }");
  std::string text = edit("screen = \"front\"", "screen = \"front-r1c0\"", tiled);
  const std::string path = mDir.file("tiled.toml");
  test::writeText(path, text);
  const DisplayConfig c = loadDisplayConfig(path);
  ASSERT_EQ(c.screens.size(), 5u);
  EXPECT_EQ(c.screens[2].name, "front-r1c0");
  EXPECT_NEAR(c.screens[0].width(), (3.0 - 0.003) / 2, 1e-15);
  // Moving the left wall 2 mm away from the tiles is a gap again.
  text = edit("lower_right = [-1.5, 0.0, -1.5]\nupper_left = [-1.5, 3.0, 1.5]",
              "lower_right = [-1.5, 0.0, -1.498]\nupper_left = [-1.5, 3.0, 1.5]", text);
  expectError(text, "lower_left = [-1.5, 0.0, 1.5]", "lower_left",
              "screen 'front-r0c0' (line 11, its left edge) nearly share an edge but leave a "
              "gap of 2 mm");
}

TEST_F(DisplayConfigTest, PipeNamingNoScreen) {
  expectError(edit("screen = \"left\"", "screen = \"right\""), "screen = \"right\"", "screen",
              "no screen is named 'right' (screens: front, left)");
}

TEST_F(DisplayConfigTest, DuplicateNames) {
  expectError(edit("name = \"left\"", "name = \"front\""),
              "name = \"front\"\nlower_left = [-1.5, 0.0, 1.5]", "name",
              "already used by the screen at line 11");
  expectError(edit("name = \"left-left\"", "name = \"front-left\""),
              "name = \"front-left\"\nscreen = \"left\"", "name",
              "already used by the pipe at line 23");
  // A wall's tile name clashing with a screen.
  const std::string wall =
      kBase +
      "\n[[screen]]\nname = \"front-r0c0\"\ncentre = [0, 1.5, 1.0]\nsize = [1, 1]\nheading = "
      "180\n\n[[screen]]\nname = \"front\"\n";
  (void)wall;
  const std::string tiles = edit(
      "name = \"left\"\nlower_left = [-1.5, 0.0, 1.5]\nlower_right = [-1.5, 0.0, "
      "-1.5]\nupper_left = [-1.5, 3.0, 1.5]",
      "name = \"left\"\nlower_left = [-1.5, 0.0, 1.5]\nlower_right = [-1.5, 0.0, "
      "-1.5]\nupper_left = [-1.5, 3.0, 1.5]\nwall = { rows = 1, cols = 2 }\n\n[[screen]]\nname = "
      "\"left-r0c1\"\ncentre = [0, 1.5, 1.4]\nsize = [0.5, 0.5]\nheading = 180");
  expectError(tiles, "name = \"left-r0c1\"", "name", "already used by the screen at line 17");
  expectError(edit("name = \"front\"", "name = \"front wall\""), "name = \"front wall\"", "name",
              "not a usable name");
}

TEST_F(DisplayConfigTest, Groups) {
  expectError(edit("group = 1", "group = 2"), "group = 2", "group",
              "no pipe has group 1 and this one has 2");
  expectError(edit("group = 1", "group = -1"), "group = -1", "group", "outside 0..");
  // Groups may be shared and listed in any order.
  const std::string path = mDir.file("shared.toml");
  test::writeText(path, edit("group = 1", "group = 0"));
  EXPECT_EQ(loadDisplayConfig(path).groupCount, 1);
}

TEST_F(DisplayConfigTest, OutputSize) {
  expectError(edit("size = [1024, 1024]", "size = [0, 1024]"), "size = [0, 1024]", "size",
              "each must lie in 1..16384");
  expectError(edit("size = [1024, 1024]", "size = [1024, 20000]"), "size = [1024, 20000]", "size",
              "each must lie in 1..16384");
}

TEST_F(DisplayConfigTest, EyeAndScreenForms) {
  expectError(edit("eye = \"left\"", "eye = \"both\""), "eye = \"both\"", "eye", "not an eye");
  expectError(edit("upper_left = [-1.5, 3.0, -1.5]", "upper_left = [-1.5, 3.0, -1.5]\nheading = 0"),
              "heading = 0", "heading", "give one of the two");
  expectError(edit("lower_left = [-1.5, 0.0, -1.5]\nlower_right = [1.5, 0.0, -1.5]\nupper_left = "
                   "[-1.5, 3.0, -1.5]\n",
                   ""),
              "[[screen]]", "lower_left", "a screen needs its corners");
  expectError(
      edit("upper_left = [-1.5, 3.0, -1.5]",
           "upper_left = [-1.5, 3.0, -1.5]\nwall = { rows = 2, cols = 2, tile_size = [1, 1] }"),
      "wall = {", "wall.tile_size", "has its size already");
  expectError(edit("upper_left = [-1.5, 3.0, -1.5]",
                   "upper_left = [-1.5, 3.0, -1.5]\nwall = { rows = 2, cols = 2, bezel = 2 }"),
              "wall = {", "wall.bezel", "implausible");
  expectError(edit("upper_left = [-1.5, 3.0, -1.5]",
                   "upper_left = [-1.5, 3.0, -1.5]\nwall = { rows = 4, cols = 4, bezel = 1 }"),
              "wall = {", "wall.bezel", "leave no room for the tiles");
  expectError(edit("upper_left = [-1.5, 3.0, -1.5]",
                   "upper_left = [-1.5, 3.0, -1.5]\nwall = { rows = 0, cols = 2 }"),
              "wall = {", "wall.rows", "outside 1..64");
}

TEST_F(DisplayConfigTest, Quaternions) {
  expectError(edit("iod = 0.064", "iod = 0.064\norientation = [1, 1, 0, 0]"), "orientation",
              "observer.orientation", "length 1.41");
  expectError(edit("size = 1.0", "size = 1.0\norientation = [1, 0, 0, 0]\nheading = 30"),
              "orientation", "volume.orientation", "not both");
}

TEST_F(DisplayConfigTest, NoPipes) {
  std::string text = kBase.substr(0, kBase.find("[[pipe]]"));
  expectError(text, "units", "pipe", "missing");
}

TEST_F(DisplayConfigTest, Paths) {
  expectError(kBase + "\n[path]\nname = \"spin\"\n", "name = \"spin\"", "path.name", "not a path");
  expectError(kBase + "\n[path]\nname = \"walk\"\nframes = 1\n", "frames = 1", "path.frames",
              "at least 2 frames");
  expectError(kBase + "\n[path]\nname = \"walk\"\nstep_deg = 3\n", "step_deg", "path.step_deg",
              "rotation and orbit");
  expectError(kBase + "\n[path]\nname = \"walk\"\ntracker = \"h.csv\"\n",
              "tracker =", "path.tracker", "not both");
  expectError(kBase + "\n[path]\nframes = 10\n", "[path]", "path.name", "missing");
  // A tracker file, relative to the configuration's folder; its errors name its own lines.
  test::writeText(mDir.file("bad.csv"), "0,0,1.7,1.2,1,0,0,0\n0,0,1.7,1.2,1,0,0,0\n");
  const std::string message = load(kBase + "\n[path]\ntracker = \"bad.csv\"\n");
  EXPECT_EQ(message.rfind(mDir.file("bad.csv") + ":2: time 0 does not increase", 0), 0u) << message;
  test::writeText(mDir.file("good.csv"), "5,0,1.7,1.2,1,0,0,0\n6,0,1.7,1.0,1,0,0,0\n");
  const std::string path = mDir.file("tracked.toml");
  test::writeText(path, kBase + "\n[path]\ntracker = \"good.csv\"\nrate = 10\n");
  const DisplayConfig c = loadDisplayConfig(path);
  EXPECT_EQ(c.path.kind(), PathKind::kTracker);
  EXPECT_EQ(c.path.frameCount(), 11);
  EXPECT_NEAR(observerAtFrame(c, 5).head.positionRoom.z, 1.1, 1e-12);
  test::writeText(path, kBase + "\n[path]\nname = \"rotation\"\n");
  EXPECT_EQ(loadDisplayConfig(path).path.frameCount(), 180);
}

TEST_F(DisplayConfigTest, TrackerSectionDefaultsAndKeys) {
  const std::string path = mDir.file("live.toml");
  test::writeText(path, kBase + "\n[tracker]\nsource = \"dtrack\"\n");
  const DisplayConfig plain = loadDisplayConfig(path);
  ASSERT_TRUE(plain.tracker);
  EXPECT_EQ(plain.tracker->source, TrackerSource::kDTrack);
  EXPECT_EQ(plain.tracker->bindAddress, "127.0.0.1");  // loopback unless configured
  EXPECT_EQ(plain.tracker->port, 5000);
  EXPECT_EQ(plain.tracker->body, 0);
  EXPECT_EQ(plain.tracker->metresPerUnit, 0.001);  // DTrack sends millimetres
  EXPECT_EQ(plain.tracker->lostAfterMs, 250);
  EXPECT_FALSE(plain.tracker->lockstep);
  test::writeText(path, kBase +
                            "\n[path]\nname = \"rotation\"\n[tracker]\nsource = \"dtrack\"\n"
                            "address = \"0.0.0.0\"\nport = 5001\nbody = 3\nunits = \"cm\"\n"
                            "lost_after_ms = 500\nlockstep = true\n"
                            "room_from_tracker_translation = [1, 0, 2]\n"
                            "room_from_tracker_rotation = [0.70710678, -0.70710678, 0, 0]\n"
                            "body_from_head_rotation = [0, 0, 1, 0]\n");
  const DisplayConfig c = loadDisplayConfig(path);
  EXPECT_EQ(c.path.kind(), PathKind::kRotation);  // a live head over a turning volume
  EXPECT_EQ(c.tracker->bindAddress, "0.0.0.0");
  EXPECT_EQ(c.tracker->port, 5001);
  EXPECT_EQ(c.tracker->body, 3);
  EXPECT_EQ(c.tracker->metresPerUnit, 0.01);
  EXPECT_EQ(c.tracker->lostAfterMs, 500);
  EXPECT_TRUE(c.tracker->lockstep);
  EXPECT_EQ(c.tracker->roomFromTrackerTranslation, glm::dvec3(1, 0, 2));
  EXPECT_NEAR(c.tracker->roomFromTrackerRotation.x, -std::sqrt(0.5), 1e-8);
  EXPECT_EQ(c.tracker->bodyFromHead, glm::dquat(0, 0, 1, 0));
  // udp-lines positions default to metres.
  test::writeText(path, kBase + "\n[tracker]\nsource = \"udp-lines\"\n");
  EXPECT_EQ(loadDisplayConfig(path).tracker->metresPerUnit, 1.0);
}

TEST_F(DisplayConfigTest, TrackerSectionErrors) {
  const std::string t = kBase + "\n[tracker]\n";
  expectError(t + "port = 5000\n", "[tracker]", "tracker.source", "missing");
  expectError(t + "source = \"vrpn\"\n", "vrpn", "tracker.source", "not a tracker source");
  expectError(t + "source = \"dtrack\"\nport = 70000\n", "70000", "tracker.port", "");
  expectError(t + "source = \"dtrack\"\nbdy = 1\n", "bdy", "tracker.bdy", "unknown key");
  expectError(t + "source = \"udp-lines\"\nbody = 1\n", "body = 1", "tracker.body", "dtrack");
  expectError(t + "source = \"udp-lines\"\nlockstep = true\n", "lockstep", "tracker.lockstep",
              "frame counter");
  expectError(t + "source = \"dtrack\"\nlockstep = 1\n", "lockstep", "tracker.lockstep",
              "true or false");
  expectError(t + "source = \"dtrack\"\nunits = \"ft\"\n", "units = \"ft\"", "tracker.units",
              "not a unit");
  expectError(t + "source = \"dtrack\"\nlost_after_ms = 0\n", "lost_after_ms",
              "tracker.lost_after_ms", "");
  expectError(t + "source = \"dtrack\"\nroom_from_tracker_rotation = [1, 1, 0, 0]\n",
              "room_from_tracker_rotation", "tracker.room_from_tracker_rotation",
              "unit quaternion");
  expectError(t + "source = \"replay\"\n", "[tracker]", "tracker.file", "missing");
  expectError(t + "source = \"replay\"\nfile = \"h.csv\"\nport = 1\n", "port", "tracker.port",
              "unknown key");
  expectError(kBase +
                  "\n[path]\nname = \"rotation\"\n[tracker]\nsource = \"replay\"\nfile = "
                  "\"h.csv\"\n",
              "source = \"replay\"", "tracker.source", "remove [path]");
  test::writeText(mDir.file("h.csv"), "0,0,1.7,1.2,1,0,0,0\n");
  expectError(kBase + "\n[path]\ntracker = \"h.csv\"\n[tracker]\nsource = \"dtrack\"\n",
              "source = \"dtrack\"", "tracker.source", "already follows a tracker recording");
}

// source = "replay": today's recording, mapped through the configured transform. Oracle: a
// Z-up recording in millimetres, tracker (x, y, z) -> room (x, z, -y) + (1, 0, 2) m by hand.
TEST_F(DisplayConfigTest, TrackerReplayMapsTheRecordingIntoTheRoom) {
  test::writeText(mDir.file("zup.csv"), "0,100,-1200,1700,1,0,0,0\n1,200,-1200,1700,1,0,0,0\n");
  const std::string path = mDir.file("replay.toml");
  test::writeText(path, kBase +
                            "\n[tracker]\nsource = \"replay\"\nfile = \"zup.csv\"\nrate = 4\n"
                            "units = \"mm\"\nroom_from_tracker_translation = [1, 0, 2]\n"
                            "room_from_tracker_rotation = [0.70710678, -0.70710678, 0, 0]\n");
  const DisplayConfig c = loadDisplayConfig(path);
  EXPECT_EQ(c.path.kind(), PathKind::kTracker);
  EXPECT_EQ(c.path.frameCount(), 5);
  const glm::dvec3 last = observerAtFrame(c, 4).head.positionRoom;
  EXPECT_NEAR(last.x, 1.2, 1e-7);
  EXPECT_NEAR(last.y, 1.7, 1e-7);
  EXPECT_NEAR(last.z, 3.2, 1e-7);
  const glm::dvec3 up = observerAtFrame(c, 0).head.roomFromHead * glm::dvec3(0, 0, 1);
  EXPECT_NEAR(up.y, 1.0, 1e-7);  // the recording's z axis is the room's up
}

TEST_F(DisplayConfigTest, DeepKeysAndNestingAreRefusedBeforeTheTomlParserSeesThem) {
  // toml++ recurses once per dotted-key part: thousands of parts overflowed the stack. The
  // text is scanned first: at most 32 dots in one dotted key, 32 levels of [ and {.
  std::string deep = "a";
  for (int i = 0; i < 20000; ++i) deep += ".a";
  expectError(kBase + "\n" + deep + " = 1\n", "a.a.a", "", "dotted key with more than 32 parts");
  expectError(kBase + "\nx = { b" + deep + " = 1 }\n", "x = { b", "",
              "dotted key with more than 32 parts");
  expectError(kBase + "\nx = " + std::string(40, '[') + std::string(40, ']') + "\n", "x = [[", "",
              "nested more than 32 deep");
  // Dots and brackets in comments and strings do not count, nor does a key of 32 parts: these
  // reach the configuration's own checks.
  std::string ok = "b";
  for (int i = 0; i < 31; ++i) ok += ".b";
  const std::string dots(200, '.');
  EXPECT_EQ(load(kBase + "# " + dots + std::string(50, '[') + "\n"), "no error");
  const std::string quoted = load(kBase + "\n[x]\n\"" + dots + "\" = '''\n" + dots +
                                  std::string(50, '{') + "'''\n" + ok + " = 1\n");
  EXPECT_NE(quoted.find("unknown key 'x'"), std::string::npos) << quoted;
}

TEST_F(DisplayConfigTest, ConfigurationFilesAreBoundedInSize) {
  std::string text = kBase;
  while (text.size() <= (size_t{4} << 20)) text += "# " + std::string(1000, 'c') + "\n";
  const std::string message = load(text);
  EXPECT_NE(message.find("display.toml: the display configuration is larger than 4 MiB"),
            std::string::npos)
      << message;
}

// A CAVE of three walls (front, left, right), each cut into rows x cols tiles without bezels.
std::string tiledCave(int rows, int cols) {
  const std::string wall =
      "wall = { rows = " + std::to_string(rows) + ", cols = " + std::to_string(cols) + " }\n";
  return "[observer]\nposition = [0.0, 1.5, 0.0]\n\n[volume]\ncentre = [0.0, 1.2, 0.0]\n"
         "size = 1.0\n\n"
         "[[screen]]\nname = \"front\"\ncentre = [0.0, 1.5, -1.5]\nsize = [3.0, 3.0]\n" +
         wall +
         "\n[[screen]]\nname = \"left\"\ncentre = [-1.5, 1.5, 0.0]\nsize = [3.0, 3.0]\n"
         "heading = 90\n" +
         wall +
         "\n[[screen]]\nname = \"right\"\ncentre = [1.5, 1.5, 0.0]\nsize = [3.0, 3.0]\n"
         "heading = -90\n" +
         wall +
         "\n[[pipe]]\nname = \"p\"\nscreen = \"front-r0c0\"\neye = \"mono\"\n"
         "size = [64, 64]\n";
}

TEST_F(DisplayConfigTest, ManyTilesAreCheckedNearLinearlyAndTheirNumberIsBounded) {
  // 3 x 36 x 36 = 3888 tiles: the seam check compares only screens near each other, so the
  // comparisons grow with the tiles along the walls' shared edges, not with their square
  // (which was 3 * 1296^2 = 5 million pairs).
  const std::string path = mDir.file("cave.toml");
  test::writeText(path, tiledCave(36, 36));
  const DisplayConfig c = loadDisplayConfig(path);
  ASSERT_EQ(c.screens.size(), 3888u);
  EXPECT_LE(c.seamPairsCompared, 4 * c.screens.size());
  EXPECT_GE(c.seamPairsCompared, 2u * 36u);  // the tiles along the two corners are compared
  // A moved wall is still found among them.
  std::string moved = tiledCave(36, 36);
  const std::string leftCentre = "centre = [-1.5, 1.5, 0.0]";
  moved.replace(moved.find(leftCentre), leftCentre.size(), "centre = [-1.5, 1.5, 0.002]");
  expectError(moved, "centre = [-1.5, 1.5, 0.002]", "centre", "nearly share an edge");
  // 3 x 64 x 64 = 12288 screens (a 1.8 KB file that took minutes): over the limit of 4096.
  // The error names the left wall, whose tiles go over the limit.
  expectError(tiledCave(64, 64), "wall = { rows = 64, cols = 64 }\n\n[[screen]]\nname = \"right\"",
              "wall", "more than 4096 screens");
}

TEST_F(DisplayConfigTest, MissingFile) {
  try {
    loadDisplayConfig(mDir.file("none.toml"));
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("none.toml: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace sw::stereo
