// The [[window]] tables and the pipes' output keys (config/README.md, "Windows"): what a valid
// file gives (stereo mode, placement, each window's pipes in [left, right] order whatever the
// file's order), and one error per mistake naming the file, the line and the key.

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "stereo/display_config.h"
#include "test_support.h"

namespace sw::stereo {
namespace {

// One monitor, a right and a left pipe (right first, to see the window put left first), both
// in the side-by-side window "desk".
constexpr const char* kBase = R"([observer]
position = [0.0, 0.0, 0.6]
[volume]
centre = [0.0, 0.0, -0.15]
size = 0.25
[[screen]]
name = "monitor"
centre = [0.0, 0.0, 0.0]
size = [0.6, 0.34]
[[window]]
name = "desk"
stereo = "side-by-side"
position = [10, 20]
[[pipe]]
name = "r"
screen = "monitor"
eye = "right"
size = [96, 54]
group = 0
output = "window"
window = "desk"
[[pipe]]
name = "l"
screen = "monitor"
eye = "left"
size = [96, 54]
group = 1
output = "window"
window = "desk"
)";

std::string edit(const std::string& from, const std::string& to) {
  return test::replacedFirst(kBase, from, to);
}

using test::lineOf;

class WindowConfigTest : public ::testing::Test {
 protected:
  std::string path() const { return mDir.file("display.toml"); }
  DisplayConfig load(const std::string& text) {
    test::writeText(path(), text);
    return loadDisplayConfig(path());
  }
  // The error starts with "<file>:<line of marker>:" and says `phrase`.
  void expectError(const std::string& text, const std::string& marker, const std::string& phrase) {
    std::string message = "no error";
    try {
      load(text);
    } catch (const Error& error) {
      message = error.what();
    }
    const std::string where = path() + ":" + std::to_string(lineOf(text, marker)) + ":";
    EXPECT_EQ(message.rfind(where, 0), 0u) << message << "\n  expected to start with " << where;
    EXPECT_NE(message.find(phrase), std::string::npos) << message << "\n  expected: " << phrase;
  }
  test::ScratchDir mDir;
};

TEST_F(WindowConfigTest, SideBySideWindowGetsItsPipesLeftFirst) {
  const DisplayConfig config = load(kBase);
  ASSERT_EQ(config.windows.size(), 1u);
  const Window& window = config.windows[0];
  EXPECT_EQ(window.name, "desk");
  EXPECT_EQ(window.stereo, WindowStereo::kSideBySide);
  EXPECT_EQ(window.x, 10);
  EXPECT_EQ(window.y, 20);
  EXPECT_EQ(window.width, 0);  // natural size, from the pipes
  EXPECT_EQ(window.monitorNumber, -1);
  ASSERT_EQ(window.pipes.size(), 2u);
  EXPECT_EQ(config.pipes[window.pipes[0]].name, "l");
  EXPECT_EQ(config.pipes[window.pipes[1]].name, "r");
  EXPECT_EQ(config.pipes[0].output, PipeOutput::kWindow);
}

TEST_F(WindowConfigTest, OutputDefaultsToOffscreenAndMonitorsByNameOrNumber) {
  std::string text = kBase;
  text = text.substr(0, text.find("[[window]]")) + text.substr(text.find("[[pipe]]"));
  for (const char* key : {"output = \"window\"\nwindow = \"desk\"\n"})
    while (text.find(key) != std::string::npos) text.erase(text.find(key), std::string(key).size());
  const DisplayConfig offscreen = load(text);
  EXPECT_TRUE(offscreen.windows.empty());
  EXPECT_EQ(offscreen.pipes[0].output, PipeOutput::kOffscreen);

  const DisplayConfig named = load(edit("position = [10, 20]", "monitor = \"DP-1\""));
  EXPECT_EQ(named.windows[0].monitor, "DP-1");
  const DisplayConfig numbered = load(edit("position = [10, 20]", "monitor = 2"));
  EXPECT_EQ(numbered.windows[0].monitorNumber, 2);
  EXPECT_TRUE(numbered.windows[0].monitor.empty());
}

TEST_F(WindowConfigTest, BadValuesNameTheirKey) {
  expectError(edit("stereo = \"side-by-side\"", "stereo = \"interlaced\""), "interlaced",
              "is not a stereo mode; use \"mono\", \"quad-buffer\"");
  expectError(edit("output = \"window\"", "output = \"screen\""), "output = \"screen\"",
              "\"screen\" is not an output; use \"offscreen\" or \"window\"");
  expectError(edit("window = \"desk\"", "window = \"desc\""), "window = \"desc\"",
              "no [[window]] is named 'desc' (windows: desk)");
  expectError(edit("output = \"window\"\nwindow = \"desk\"", "window = \"desk\""),
              "window = \"desk\"", "applies to output = \"window\" only");
  expectError(edit("output = \"window\"\nwindow = \"desk\"", "output = \"window\""), "[[pipe]]",
              "missing: output = \"window\" needs window");
  expectError(edit("position = [10, 20]", "position = [10, 20]\nmonitor = \"DP-1\""),
              "monitor = \"DP-1\"", "give monitor, or position and size, not both");
  expectError(edit("position = [10, 20]", "monitor = 1.5"), "monitor = 1.5",
              "expected a monitor name (\"DP-1\") or number");
  expectError(edit("position = [10, 20]", "monitor = 99"), "monitor = 99", "monitor");
  expectError(edit("position = [10, 20]", "size = [0, 10]"), "size = [0, 10]", "size");
  expectError(edit("position = [10, 20]", "refresh = 60"), "refresh = 60", "refresh");
}

TEST_F(WindowConfigTest, WindowsMustHoldTheRightPipes) {
  expectError(edit("size = [96, 54]\ngroup = 1", "size = [96, 50]\ngroup = 1"), "size = [96, 50]",
              "the two eyes of window 'desk' differ in size (96x54 and 96x50)");
  expectError(edit("eye = \"left\"", "eye = \"right\""),
              "eye = \"right\"\nsize = [96, 54]\ngroup = 1", "already shows a right eye");
  expectError(edit("eye = \"left\"", "eye = \"mono\""), "eye = \"mono\"",
              "a mono pipe cannot show in the side-by-side window 'desk'");
  std::string mono = edit("stereo = \"side-by-side\"", "stereo = \"mono\"");
  mono.replace(mono.rfind("window = \"desk\""), 15, "window = \"desk\"  # l");
  expectError(mono, "# l", "the mono window 'desk' already shows the pipe 'r'");
  std::string unused = edit("[[pipe]]", "[[window]]\nname = \"spare\"\n[[pipe]]");
  expectError(unused, "[[window]]\nname = \"spare\"", "no pipe shows in this window");
  std::string twice = edit("[[pipe]]", "[[window]]\nname = \"desk\"\n[[pipe]]");
  expectError(twice, "name = \"desk\"\n[[pipe]]", "already used by the window at line 10");
}

}  // namespace
}  // namespace sw::stereo
