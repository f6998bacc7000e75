// The [[window]] tables: see window_config.h and window_tables.h.

#include "stereo/window_config.h"

#include <array>
#include <utility>

#include "stereo/window_tables.h"

namespace sw::stereo {

namespace {
constexpr std::array<std::pair<WindowStereo, const char*>, 5> kStereoNames = {{
    {WindowStereo::kMono, "mono"},
    {WindowStereo::kQuadBuffer, "quad-buffer"},
    {WindowStereo::kSideBySide, "side-by-side"},
    {WindowStereo::kTopBottom, "top-bottom"},
    {WindowStereo::kAnaglyph, "anaglyph"},
}};
}  // namespace

const char* windowStereoName(WindowStereo stereo) {
  for (const auto& [s, name] : kStereoNames)
    if (s == stereo) return name;
  return "?";
}

std::optional<WindowStereo> windowStereoFromName(const std::string& name) {
  for (const auto& [s, n] : kStereoNames)
    if (name == n) return s;
  return std::nullopt;
}

namespace detail {

namespace {

void readMonitor(const ConfigTable& table, Window& window) {
  if (table.has("position") || table.has("size"))
    table.failKey("monitor",
                  "a fullscreen window takes its monitor's position and size: give monitor, or "
                  "position and size, not both");
  const toml::node& node = *table.raw().get("monitor");
  if (node.is_string()) {
    window.monitor = table.string("monitor");
    if (window.monitor.empty() || window.monitor.size() > 64)
      table.failKey("monitor", "a monitor name has 1 to 64 characters (e.g. \"DP-1\")");
  } else if (node.is_integer()) {
    window.monitorNumber = static_cast<int>(table.integer("monitor", 0, kMaxMonitorNumber));
  } else {
    table.failKey("monitor", std::string("expected a monitor name (\"DP-1\") or number (0 = "
                                         "the primary monitor), got ") +
                                 nodeTypeName(node));
  }
}

}  // namespace

Window readWindow(const ConfigTable& table, const std::string& name) {
  table.allowOnly({"name", "stereo", "monitor", "position", "size"});
  Window window;
  window.name = name;
  if (table.has("stereo")) {
    const std::string stereo = table.string("stereo");
    const auto parsed = windowStereoFromName(stereo);
    if (!parsed)
      table.failKey("stereo", "\"" + stereo +
                                  "\" is not a stereo mode; use \"mono\", \"quad-buffer\", "
                                  "\"side-by-side\", \"top-bottom\" or \"anaglyph\"");
    window.stereo = *parsed;
  }
  if (table.has("monitor")) {
    readMonitor(table, window);
    return window;
  }
  if (table.has("position")) {
    const auto position = table.integerPair("position", -kMaxWindowPosition, kMaxWindowPosition);
    window.x = static_cast<int>(position[0]);
    window.y = static_cast<int>(position[1]);
  }
  if (table.has("size")) {
    const auto size = table.integerPair("size", 1, kMaxOutputSize);
    window.width = static_cast<int>(size[0]);
    window.height = static_cast<int>(size[1]);
  }
  return window;
}

void readPipeOutput(const ConfigTable& table, const std::map<std::string, size_t>& windowByName,
                    Pipe& pipe) {
  const std::string output = table.has("output") ? table.string("output") : "offscreen";
  if (output != "offscreen" && output != "window")
    table.failKey("output", "\"" + output + "\" is not an output; use \"offscreen\" or \"window\"");
  pipe.output = output == "window" ? PipeOutput::kWindow : PipeOutput::kOffscreen;
  if (pipe.output == PipeOutput::kOffscreen) {
    if (table.has("window"))
      table.failKey("window", "applies to output = \"window\" only (this pipe is offscreen)");
    return;
  }
  if (!table.has("window"))
    table.failKey("window", "missing: output = \"window\" needs window = \"NAME\" of a [[window]]");
  pipe.window = table.string("window");
  const auto found = windowByName.find(pipe.window);
  if (found == windowByName.end()) {
    std::string names;
    for (const auto& [name, index] : windowByName) names += (names.empty() ? "" : ", ") + name;
    table.failKey("window", "no [[window]] is named '" + pipe.window +
                                "' (windows: " + (names.empty() ? "none" : names) + ")");
  }
  pipe.windowIndex = found->second;
}

namespace {

// A stereo window's pipes in [left, right] order; fails on the pipe that does not fit.
void orderStereoPipes(Window& window, const ConfigTable& windowTable,
                      const std::vector<Pipe>& pipes, const std::vector<ConfigTable>& pipeTables) {
  const std::string mode = windowStereoName(window.stereo);
  if (window.pipes.size() != 2)
    windowTable.failTable(mode + " shows two pipes (a left and a right eye), but " +
                          std::to_string(window.pipes.size()) + " name this window");
  for (size_t p : window.pipes)
    if (pipes[p].eye == Eye::kMono)
      pipeTables[p].failKey("eye", "a mono pipe cannot show in the " + mode + " window '" +
                                       window.name + "'; use eye = \"left\" or \"right\"");
  if (pipes[window.pipes[0]].eye == pipes[window.pipes[1]].eye)
    pipeTables[window.pipes[1]].failKey(
        "eye", std::string("the window '") + window.name + "' already shows a " +
                   eyeName(pipes[window.pipes[0]].eye) + " eye; a " + mode +
                   " window needs one left and one right");
  // The later pipe of the file is the one to change.
  const Pipe& first = pipes[window.pipes[0]];
  const Pipe& second = pipes[window.pipes[1]];
  if (first.width != second.width || first.height != second.height)
    pipeTables[window.pipes[1]].failKey(
        "size", "the two eyes of window '" + window.name + "' differ in size (" +
                    std::to_string(first.width) + "x" + std::to_string(first.height) + " and " +
                    std::to_string(second.width) + "x" + std::to_string(second.height) + ")");
  if (first.eye == Eye::kRight) std::swap(window.pipes[0], window.pipes[1]);
}

}  // namespace

void attachWindowPipes(std::vector<Window>& windows, const std::vector<ConfigTable>& windowTables,
                       const std::vector<Pipe>& pipes, const std::vector<ConfigTable>& pipeTables) {
  for (size_t p = 0; p < pipes.size(); ++p)
    if (pipes[p].output == PipeOutput::kWindow) windows[pipes[p].windowIndex].pipes.push_back(p);
  for (size_t w = 0; w < windows.size(); ++w) {
    Window& window = windows[w];
    if (window.pipes.empty())
      windowTables[w].failTable(
          "no pipe shows in this window (give a pipe output = \"window\" "
          "and window = \"" +
          window.name + "\", or remove the table)");
    if (window.stereo != WindowStereo::kMono) {
      orderStereoPipes(window, windowTables[w], pipes, pipeTables);
    } else if (window.pipes.size() != 1) {
      pipeTables[window.pipes[1]].failKey(
          "window", "the mono window '" + window.name + "' already shows the pipe '" +
                        pipes[window.pipes[0]].name +
                        "'; two eyes share a window only in a stereo mode");
    }
  }
}

}  // namespace detail

}  // namespace sw::stereo
