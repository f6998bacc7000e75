#pragma once
// A display installation read from a TOML configuration file (schema: config/README.md):
// the observer, the volume's placement, the screens (walls expanded into their tiles), the
// pipes (one image each: a screen seen by one eye) and the head path. Every length is in
// metres, in the room frame, whatever `units` the file used.
//
// loadDisplayConfig validates everything it can before anything is rendered, and throws
// sw::Error naming the file, the line and the key for each kind of problem: TOML syntax,
// unknown or missing keys, wrong types, implausible lengths (the wrong `units`), corners
// that are not a rectangle, a screen the observer stands behind, gaps or overlaps between
// screens, duplicate or unsafe names, pipes naming no screen, output sizes outside
// 1..16384, compositor groups that are not 0..K-1, and errors in a tracker file.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "stereo/head_path.h"
#include "stereo/observer.h"
#include "stereo/screen.h"
#include "stereo/tracker_settings.h"
#include "stereo/volume_placement.h"
#include "stereo/window_config.h"

namespace sw::stereo {

inline constexpr int kMaxOutputSize = 16384;
// A configuration file is read only when it is a regular file of at most 4 MiB.
inline constexpr uint64_t kMaxConfigBytes = uint64_t{4} << 20;
// At most this many screens, wall tiles included (the largest tiled walls have a few hundred).
inline constexpr size_t kMaxScreens = 4096;

struct Pipe {
  std::string name;
  std::string screen;      // a name in DisplayConfig::screens
  size_t screenIndex = 0;  // its index there
  Eye eye = Eye::kMono;
  int width = 1;  // output pixels, 1..kMaxOutputSize
  int height = 1;
  int group = 0;           // compositor group, 0..groupCount-1
  std::string outputFile;  // "<name>.png"
  // Offscreen only (the default), or also shown in the [[window]] `window` (windowIndex in
  // DisplayConfig::windows).
  PipeOutput output = PipeOutput::kOffscreen;
  std::string window;
  size_t windowIndex = 0;
};

struct DisplayConfig {
  std::string sourcePath;
  double metresPerUnit = 1.0;  // what `units` said; already applied to every length here
  Observer observer;           // at the head pose of frame 0 before any path moves it
  VolumePlacement volume;
  // [volume] axes = "header": the volume is loaded with --orientation header, its anatomy on
  // the world axes that `volume` places (docs/orientation.md); false: its voxel axes.
  bool volumeAxesFromHeader = false;
  std::vector<Screen> screens;  // in file order, a wall's tiles in row-major order
  std::vector<Pipe> pipes;      // in file order
  std::vector<Window> windows;  // in file order; empty when every pipe is offscreen
  int groupCount = 1;
  HeadPath path;  // fixed when the file has no [path]; a [tracker] replay's recording
  // [tracker], when the file has one; a live source's head replaces the path's each frame.
  std::optional<TrackerSettings> tracker;
  // How many screen pairs the seam check compared edge by edge (for tests: it grows with the
  // screens that are near each other, not with the square of the screen count).
  size_t seamPairsCompared = 0;
};

DisplayConfig loadDisplayConfig(const std::string& path);
// The same from text; `sourcePath` names the file in messages and anchors a tracker file's
// relative path (its folder).
DisplayConfig parseDisplayConfig(std::string_view text, const std::string& sourcePath);

// The observer at frame `frame` of the config's path, and the volume's placement then.
Observer observerAtFrame(const DisplayConfig& config, int64_t frame);

}  // namespace sw::stereo
