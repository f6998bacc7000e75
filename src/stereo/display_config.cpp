#include "stereo/display_config.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>

#include "core/error.h"
#include "core/parse.h"
#include "core/text_file.h"
#include "stereo/config_table.h"
#include "stereo/orientation.h"
#include "stereo/screen_seams.h"
#include "stereo/tracker_table.h"
#include "stereo/wall_grid.h"
#include "stereo/window_tables.h"

namespace sw::stereo {

namespace {
using detail::ConfigTable;
using detail::LengthUnit;

// Plausible ranges, metres.
constexpr double kMinScreenEdge = 0.01;
constexpr double kMaxScreenEdge = 100.0;
constexpr double kMinVolumeSize = 0.001;
constexpr double kMaxVolumeSize = 100.0;
constexpr double kMinStereoIod = 0.02;
constexpr double kMaxIod = 0.1;
constexpr double kMaxEyeOffset = 0.1;
constexpr double kMaxBezel = 1.0;
constexpr int64_t kMaxWallTiles = 64;  // per row or column
constexpr int64_t kMaxGroup = 1 << 20;
constexpr int64_t kMaxFrames = kMaxPathFrames;
constexpr int64_t kDefaultTurnFrames = 180;  // a full turn at 2 degrees per frame
constexpr int64_t kDefaultWalkFrames = 100;
constexpr double kDefaultTrackerRate = 60.0;
constexpr double kMaxTrackerRate = 10000.0;
constexpr int kMaxTomlKeyParts = 32;
constexpr int kMaxTomlNesting = 32;

// One screen as the file gave it (a wall's tiles share its table).
struct ScreenEntry {
  Screen screen;
  const ConfigTable* table = nullptr;
  bool corners = false;  // given by corners (else by centre, size and angles)
  int wall = -1;         // index of the [[screen]] table of the wall it is a tile of
};

bool safeName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  if (!std::isalnum(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
}

std::string readName(ConfigTable& table, const std::string& kind) {
  const std::string name = table.string("name");
  if (!safeName(name))
    table.failKey("name", "'" + name +
                              "' is not a usable name: 1 to 64 letters, digits, '-', '_' or '.', "
                              "starting with a letter or digit (it names output files)");
  table.setContext("[[" + kind + "]] '" + name + "'");
  return name;
}

std::string lineText(const ConfigTable& table) { return "line " + std::to_string(table.line()); }

LengthUnit readUnit(const ConfigTable& root) {
  if (!root.has("units")) return {};
  const std::string name = root.string("units");
  if (name == "m") return {1.0, name};
  if (name == "cm") return {0.01, name};
  if (name == "mm") return {0.001, name};
  root.failKey("units", "\"" + name + "\" is not a unit; use \"m\", \"cm\" or \"mm\"");
}

Observer readObserver(const ConfigTable& root) {
  root.require("observer");
  const ConfigTable table = root.subtable("observer");
  table.allowOnly({"position", "orientation", "iod", "left_eye_offset", "right_eye_offset"});
  Observer observer;
  observer.head.positionRoom = table.position("position");
  if (table.has("orientation")) observer.head.roomFromHead = table.quaternion("orientation");
  if (table.has("iod")) {
    observer.iod = table.length("iod", 0.0, kMaxIod, "an interocular distance");
    if (observer.iod > 0.0 && observer.iod < kMinStereoIod)
      table.failKey("iod", "an interocular distance of " + detail::metresText(observer.iod) +
                               " is implausible (expected 0, no stereo, or 0.02 m to 0.1 m); "
                               "are the units right? (units = \"" +
                               table.unit().name + "\")");
  }
  if (table.has("left_eye_offset"))
    observer.leftEyeOffsetHead = table.offset("left_eye_offset", kMaxEyeOffset);
  if (table.has("right_eye_offset"))
    observer.rightEyeOffsetHead = table.offset("right_eye_offset", kMaxEyeOffset);
  return observer;
}

struct AnglesDeg {
  double heading = 0.0;
  double pitch = 0.0;
  double roll = 0.0;
};

// Heading, pitch and roll, each optional (default 0).
AnglesDeg readAngles(const ConfigTable& table) {
  AnglesDeg angles;
  if (table.has("heading")) angles.heading = table.angleDeg("heading");
  if (table.has("pitch")) angles.pitch = table.angleDeg("pitch");
  if (table.has("roll")) angles.roll = table.angleDeg("roll");
  return angles;
}

VolumePlacement readVolume(const ConfigTable& root) {
  root.require("volume");
  const ConfigTable table = root.subtable("volume");
  table.allowOnly({"centre", "size", "orientation", "heading", "pitch", "roll", "axes"});
  VolumePlacement volume;
  volume.centreRoom = table.position("centre");
  volume.size = table.length("size", kMinVolumeSize, kMaxVolumeSize, "a volume size");
  const bool angles = table.has("heading") || table.has("pitch") || table.has("roll");
  if (table.has("orientation")) {
    if (angles)
      table.failKey("orientation",
                    "give the orientation either as a quaternion or as heading/pitch/roll, "
                    "not both");
    volume.roomFromWorldRotation = glm::mat3_cast(table.quaternion("orientation"));
  } else if (angles) {
    const AnglesDeg a = readAngles(table);
    volume.roomFromWorldRotation = rotationFromHeadingPitchRoll(a.heading, a.pitch, a.roll);
  }
  return volume;
}

// [volume] axes: "voxel" (the default) or "header" (docs/orientation.md).
bool readVolumeAxesFromHeader(const ConfigTable& root) {
  const ConfigTable table = root.subtable("volume");
  if (!table.has("axes")) return false;
  const std::string axes = table.string("axes");
  if (axes == "voxel") return false;
  if (axes == "header") return true;
  table.failKey("axes", "expected \"voxel\" or \"header\", got \"" + axes + "\"");
}

// The first corner key and the first centre key a [[screen]] table has (nullptr: none);
// exactly one of the two forms must be given.
struct ScreenForm {
  const char* firstCorner = nullptr;
  const char* firstCentre = nullptr;
};
constexpr const char* kCornerKeys[] = {"lower_left", "lower_right", "upper_left"};
constexpr const char* kCentreKeys[] = {"centre", "size", "heading", "pitch", "roll"};

ScreenForm readScreenForm(const ConfigTable& table) {
  ScreenForm form;
  for (const char* key : kCornerKeys)
    if (!form.firstCorner && table.has(key)) form.firstCorner = key;
  for (const char* key : kCentreKeys)
    if (!form.firstCentre && table.has(key)) form.firstCentre = key;
  if (form.firstCorner && form.firstCentre)
    table.failKey(form.firstCentre, std::string("the screen is given by corners (") +
                                        form.firstCorner +
                                        ") and by centre/size/heading/pitch/roll; give one of "
                                        "the two");
  if (!form.firstCorner && !form.firstCentre)
    table.failKey("lower_left",
                  "missing: a screen needs its corners lower_left, lower_right, upper_left, or a "
                  "centre and a size (with optional heading, pitch, roll)");
  return form;
}

// A [[screen]]'s optional wall subtable: the grid and, for a wall given by its centre, the
// size of one tile.
struct WallSpec {
  std::optional<WallGrid> grid;
  std::optional<glm::dvec2> tileSize;
  std::optional<ConfigTable> table;
};

WallSpec readWall(const ConfigTable& table, bool byCorners) {
  WallSpec wall;
  if (!table.has("wall")) return wall;
  wall.table = table.subtable("wall");
  wall.table->allowOnly({"rows", "cols", "bezel", "tile_size"});
  wall.grid = WallGrid{};
  wall.grid->rows = static_cast<int>(wall.table->integer("rows", 1, kMaxWallTiles));
  wall.grid->cols = static_cast<int>(wall.table->integer("cols", 1, kMaxWallTiles));
  if (wall.table->has("bezel"))
    wall.grid->bezel = wall.table->length("bezel", 0.0, kMaxBezel, "a bezel");
  if (wall.table->has("tile_size")) {
    if (byCorners)
      wall.table->failKey("tile_size",
                          "a wall given by its corners has its size already; tile_size goes "
                          "with centre (and replaces size)");
    wall.tileSize =
        wall.table->lengthPair("tile_size", kMinScreenEdge, kMaxScreenEdge, "a tile edge");
  }
  return wall;
}

// A screen given by lower_left, lower_right and upper_left, checked to be a rectangle of a
// plausible size.
Screen readCornerScreen(const ConfigTable& table, const std::string& name) {
  for (const char* key : kCornerKeys) table.require(key);
  Screen screen = screenFromCorners(name, table.position("lower_left"),
                                    table.position("lower_right"), table.position("upper_left"));
  if (auto problem = rectangleProblem(screen)) {
    const char* key = problem->find("lower_left -> lower_right has") != std::string::npos
                          ? "lower_right"
                          : "upper_left";
    table.failKey(key,
                  "the corners lower_left, lower_right, upper_left do not make a "
                  "rectangle: " +
                      *problem);
  }
  const double width = screen.width();
  const double height = screen.height();
  if (!(width >= kMinScreenEdge && width <= kMaxScreenEdge))
    table.failKey("lower_right", "a screen width of " + detail::metresText(width) +
                                     " is implausible (expected 0.01 m to 100 m); are the "
                                     "units right? (units = \"" +
                                     table.unit().name + "\")");
  if (!(height >= kMinScreenEdge && height <= kMaxScreenEdge))
    table.failKey("upper_left", "a screen height of " + detail::metresText(height) +
                                    " is implausible (expected 0.01 m to 100 m); are the "
                                    "units right? (units = \"" +
                                    table.unit().name + "\")");
  return screen;
}

// A screen given by its centre, its size (or a wall's tile size) and optional angles.
Screen readCentreScreen(const ConfigTable& table, const std::string& name, const WallSpec& wall) {
  table.require("centre");
  glm::dvec2 size;
  if (wall.tileSize) {
    if (table.has("size"))
      table.failKey("size",
                    "give the wall's overall size or wall.tile_size, not both (the overall "
                    "size follows from the tiles and bezels)");
    size = {overallExtent(wall.tileSize->x, wall.grid->cols, wall.grid->bezel),
            overallExtent(wall.tileSize->y, wall.grid->rows, wall.grid->bezel)};
  } else {
    size = table.lengthPair("size", kMinScreenEdge, kMaxScreenEdge, "a screen edge");
  }
  const AnglesDeg a = readAngles(table);
  return screenFromCentre(name, table.position("centre"), size.x, size.y, a.heading, a.pitch,
                          a.roll);
}

// Appends a wall's tiles, each an entry of its own that remembers the wall's table.
void appendWallTiles(const ScreenEntry& entry, const WallSpec& wall, int tableIndex,
                     std::vector<ScreenEntry>& entries) {
  const WallGrid& grid = *wall.grid;
  if (!tileSizeFits(entry.screen.width(), entry.screen.height(), grid))
    wall.table->failKey("bezel", "bezels of " + detail::metresText(grid.bezel) +
                                     " leave no room for the tiles of a " +
                                     std::to_string(grid.rows) + " x " + std::to_string(grid.cols) +
                                     " wall " + detail::metresText(entry.screen.width()) + " x " +
                                     detail::metresText(entry.screen.height()));
  for (Screen& tile : wallTiles(entry.screen, grid)) {
    ScreenEntry tileEntry;
    tileEntry.screen = std::move(tile);
    tileEntry.table = entry.table;
    tileEntry.corners = entry.corners;
    tileEntry.wall = tableIndex;
    entries.push_back(std::move(tileEntry));
  }
}

// Reads one [[screen]] table, appending the screen or a wall's tiles.
void readScreen(ConfigTable& table, int tableIndex, std::vector<ScreenEntry>& entries) {
  const std::string name = readName(table, "screen");
  table.allowOnly({"name", "lower_left", "lower_right", "upper_left", "centre", "size", "heading",
                   "pitch", "roll", "wall"});
  const ScreenForm form = readScreenForm(table);
  const WallSpec wall = readWall(table, form.firstCorner != nullptr);
  ScreenEntry entry;
  entry.table = &table;
  entry.corners = form.firstCorner != nullptr;
  entry.screen =
      entry.corners ? readCornerScreen(table, name) : readCentreScreen(table, name, wall);
  const size_t added =
      wall.grid ? static_cast<size_t>(wall.grid->rows) * static_cast<size_t>(wall.grid->cols) : 1;
  if (entries.size() + added > kMaxScreens)
    table.failKey(wall.grid ? "wall" : "name",
                  (wall.grid ? "the wall's " + std::to_string(added) + " tiles bring"
                             : std::string("this screen brings")) +
                      " the configuration to " + std::to_string(entries.size() + added) +
                      " screens (wall tiles included); more than " + std::to_string(kMaxScreens) +
                      " screens are not supported");
  if (wall.grid)
    appendWallTiles(entry, wall, tableIndex, entries);
  else
    entries.push_back(std::move(entry));
}

void checkFacesObserver(const ScreenEntry& entry, const Observer& observer) {
  const double distance = signedDistanceToPlane(entry.screen, observer.head.positionRoom);
  if (distance > 0.0) return;
  const std::string subject =
      entry.wall >= 0 ? "the wall (tile '" + entry.screen.name + "')" : "the screen";
  const std::string side = distance < 0.0 ? "behind" : "in the plane of";
  const std::string fix = entry.corners ? "swap lower_right and upper_left to turn its front around"
                                        : "add 180 to heading to turn its front around";
  const glm::dvec3& p = observer.head.positionRoom;
  entry.table->failKey(entry.corners ? "upper_left" : "centre",
                       "the observer (observer.position, [" + shortestText(p.x) + ", " +
                           shortestText(p.y) + ", " + shortestText(p.z) + "] m) stands " + side +
                           " " + subject +
                           ": its front, (lower_right - lower_left) x (upper_left - lower_left), "
                           "faces away from the observer; " +
                           fix);
}

std::string areaText(double squareMetres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g m^2", squareMetres);
  return text;
}

std::string millimetres(double m) { return shortestText(std::round(m * 1e4) / 10.0) + " mm"; }

std::string seamText(const SeamProblem& seam) {
  const std::string distance = millimetres(seam.distance);
  switch (seam.kind) {
    case SeamKind::kGap:
      return "leave a gap of " + distance;
    case SeamKind::kOverlap:
      return "overlap by " + distance;
    case SeamKind::kMisaligned:
      break;
  }
  return "are " + distance + " apart (one stands in front of the other)";
}

// Only screens near each other can have a seam problem (nearbyScreenPairs), so the check
// grows with the screens, not with their square; the first problem found is the one the
// comparison of every pair in file order would find first. Returns the pairs compared.
size_t checkSeams(const std::vector<ScreenEntry>& entries) {
  std::vector<Screen> screens;
  screens.reserve(entries.size());
  for (const ScreenEntry& entry : entries) screens.push_back(entry.screen);
  size_t compared = 0;
  for (const auto& [i, j] : nearbyScreenPairs(screens)) {
    const ScreenEntry& a = entries[i];
    const ScreenEntry& b = entries[j];
    const char* key = b.corners ? "lower_left" : "centre";
    // Tiles of one wall are laid out exactly, their bezel gaps on purpose.
    if (a.wall >= 0 && a.wall == b.wall) continue;
    ++compared;
    if (auto seam = edgeSeamProblem(a.screen, b.screen))
      b.table->failKey(
          key, "screen '" + b.screen.name + "' (its " + seam->edgeB + " edge) and screen '" +
                   a.screen.name + "' (" + lineText(*a.table) + ", its " + seam->edgeA +
                   " edge) nearly share an edge but " + seamText(*seam) +
                   "; edges that meet must coincide within 0.5 mm (or be at least 1 cm apart)");
    if (auto area = coplanarOverlapArea(a.screen, b.screen))
      b.table->failKey(key, "screen '" + b.screen.name + "' and screen '" + a.screen.name + "' (" +
                                lineText(*a.table) + ") lie in one plane and overlap over " +
                                areaText(*area) + "; coplanar screens must not overlap");
  }
  return compared;
}

std::string listNames(const std::vector<Screen>& screens) {
  std::string list;
  for (size_t i = 0; i < screens.size() && i < 12; ++i) list += (i ? ", " : "") + screens[i].name;
  if (screens.size() > 12) list += ", ...";
  return list;
}

// Skips the string that starts at text[i] (a quote): basic or literal, one-line or
// multi-line (up to two more quotes after the closing triple belong to the string). Returns
// the index past it, counts the lines it spans, and says whether it was multi-line.
size_t skipTomlString(std::string_view text, size_t i, int& line, bool& multiLine) {
  const char quote = text[i];
  const bool basic = quote == '"';
  const auto step = [&](size_t k) -> size_t {
    return basic && text[k] == '\\' && k + 1 < text.size() && text[k + 1] != '\n' ? 2 : 1;
  };
  const std::string triple(3, quote);
  multiLine = text.substr(i, 3) == triple;
  if (multiLine) {
    i += 3;
    while (i < text.size() && text.substr(i, 3) != triple) {
      if (text[i] == '\n') ++line;
      i += step(i);
    }
    i += 3;
    while (i < text.size() && text[i] == quote) ++i;
    return i;
  }
  ++i;
  while (i < text.size() && text[i] != quote && text[i] != '\n') i += step(i);
  if (i < text.size() && text[i] == quote) ++i;
  return i;
}

// toml++ recurses once per part of a dotted key and per level of [ and { nesting; a file of
// thousands of "a.a.a..." overflowed its stack. The text is scanned first, cheaply and
// without recursion: strings (all four forms) and comments are skipped, every dotted key (a
// chain of bare or quoted parts joined by dots) may have at most kMaxTomlKeyParts parts, and
// [ and { may nest at most kMaxTomlNesting deep. Configurations need a handful of either.
void checkTomlShape(std::string_view text, const std::string& sourcePath) {
  if (text.size() > kMaxConfigBytes)
    fail(sourcePath, "the display configuration is larger than " + byteLimitText(kMaxConfigBytes));
  int line = 1;
  int parts = 0;          // parts of the dotted key being read (0: none)
  bool afterDot = false;  // a dot was read and its next part is expected
  int depth = 0;
  const auto failAt = [&](const std::string& what) {
    fail(sourcePath + ":" + std::to_string(line), what + " (refused before parsing)");
  };
  const auto part = [&] {
    parts = afterDot ? parts + 1 : 1;
    afterDot = false;
    if (parts > kMaxTomlKeyParts)
      failAt("a dotted key with more than " + std::to_string(kMaxTomlKeyParts) + " parts");
  };
  const auto bare = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '+';
  };
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      parts = 0;
      afterDot = false;
      continue;
    }
    if (c == '"' || c == '\'') {
      bool multiLine = false;
      i = skipTomlString(text, i, line, multiLine);
      if (multiLine) {  // a value, never part of a key
        parts = 0;
        afterDot = false;
      } else {
        part();
      }
      continue;
    }
    if (bare(c)) {
      while (i < text.size() && bare(text[i])) ++i;
      part();
      continue;
    }
    if (c == '.' && parts > 0 && !afterDot) {
      afterDot = true;
      ++i;
      continue;
    }
    parts = 0;
    afterDot = false;
    if (c == '[' || c == '{') {
      if (++depth > kMaxTomlNesting)
        failAt("arrays, tables or inline tables nested more than " +
               std::to_string(kMaxTomlNesting) + " deep");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    ++i;
  }
}

toml::table parseToml(std::string_view text, const std::string& sourcePath) {
  checkTomlShape(text, sourcePath);
  try {
    return toml::parse(text, sourcePath);
  } catch (const toml::parse_error& error) {
    fail(sourcePath + ":" + std::to_string(error.source().begin.line),
         "TOML syntax error (column " + std::to_string(error.source().begin.column) +
             "): " + std::string(error.description()));
  }
}

// Every screen (or tile) by name; a name used twice is an error at its second use.
std::map<std::string, size_t> indexScreenNames(const std::vector<ScreenEntry>& entries) {
  std::map<std::string, size_t> screenByName;
  for (size_t i = 0; i < entries.size(); ++i) {
    const ScreenEntry& entry = entries[i];
    const auto [it, fresh] = screenByName.emplace(entry.screen.name, i);
    if (!fresh)
      entry.table->failKey("name", (entry.wall >= 0 ? "the tile name '" : "the name '") +
                                       entry.screen.name + "' is already used by the screen at " +
                                       lineText(*entries[it->second].table));
  }
  return screenByName;
}

// One [[pipe]] table: its name (unique, recorded in pipeByName), screen, eye, size and group.
Pipe readPipe(ConfigTable& table, const std::map<std::string, size_t>& screenByName,
              const std::vector<Screen>& screens,
              std::map<std::string, const ConfigTable*>& pipeByName,
              const std::map<std::string, size_t>& windowByName) {
  Pipe pipe;
  pipe.name = readName(table, "pipe");
  table.allowOnly({"name", "screen", "eye", "size", "group", "output", "window"});
  if (const auto [it, fresh] = pipeByName.emplace(pipe.name, &table); !fresh)
    table.failKey("name", "the name '" + pipe.name + "' is already used by the pipe at " +
                              lineText(*it->second));
  pipe.screen = table.string("screen");
  const auto screen = screenByName.find(pipe.screen);
  if (screen == screenByName.end())
    table.failKey("screen",
                  "no screen is named '" + pipe.screen + "' (screens: " + listNames(screens) + ")");
  pipe.screenIndex = screen->second;
  const std::string eye = table.string("eye");
  const auto parsedEye = eyeFromName(eye);
  if (!parsedEye)
    table.failKey("eye", "\"" + eye + "\" is not an eye; use \"left\", \"right\" or \"mono\"");
  pipe.eye = *parsedEye;
  const auto size = table.integerPair("size", 1, kMaxOutputSize);
  pipe.width = static_cast<int>(size[0]);
  pipe.height = static_cast<int>(size[1]);
  pipe.group = table.has("group") ? static_cast<int>(table.integer("group", 0, kMaxGroup)) : 0;
  pipe.outputFile = pipe.name + ".png";
  detail::readPipeOutput(table, windowByName, pipe);
  return pipe;
}

// Compositor groups must be numbered 0 .. n - 1 without holes; returns n.
int checkGroupNumbers(const std::map<int, const ConfigTable*>& firstPipeOfGroup) {
  int expected = 0;
  for (const auto& [group, table] : firstPipeOfGroup) {
    if (group != expected)
      table->failKey("group", "compositor groups must be numbered 0.." +
                                  std::to_string(firstPipeOfGroup.size() - 1) +
                                  " without holes, but no pipe has group " +
                                  std::to_string(expected) + " and this one has " +
                                  std::to_string(group));
    ++expected;
  }
  return expected;
}

// The [[window]] tables, before the pipes that name them; names unique.
std::vector<Window> readWindows(std::vector<ConfigTable>& tables,
                                std::map<std::string, size_t>& windowByName) {
  std::vector<Window> windows;
  for (ConfigTable& table : tables) {
    const std::string name = readName(table, "window");
    if (const auto [it, fresh] = windowByName.emplace(name, windows.size()); !fresh)
      table.failKey("name", "the name '" + name + "' is already used by the window at " +
                                lineText(tables[it->second]));
    windows.push_back(detail::readWindow(table, name));
  }
  return windows;
}

HeadPath readPath(const ConfigTable& root, const DisplayConfig& config,
                  const std::string& sourcePath) {
  if (!root.has("path")) return HeadPath::fixed(config.observer.head, config.volume);
  const ConfigTable table = root.subtable("path");
  table.allowOnly({"name", "tracker", "frames", "step_deg", "rate"});
  if (table.has("name") && table.has("tracker"))
    table.failKey("tracker", "give either name or tracker, not both");
  if (!table.has("name") && !table.has("tracker"))
    table.failKey("name",
                  "missing: [path] needs name = \"fixed\" | \"rotation\" | \"orbit\" "
                  "| \"walk\", or tracker = \"FILE.csv\"");
  std::optional<int64_t> frames;
  if (table.has("frames")) frames = table.integer("frames", 1, kMaxFrames);
  if (table.has("tracker")) {
    if (table.has("step_deg"))
      table.failKey("step_deg", "applies to the rotation and orbit paths only");
    double rate = kDefaultTrackerRate;
    if (table.has("rate")) {
      rate = table.number("rate");
      if (!(rate > 0.0 && rate <= kMaxTrackerRate))
        table.failKey("rate", "frames per second must lie in (0, 10000]");
    }
    std::filesystem::path file = table.string("tracker");
    if (file.is_relative()) file = std::filesystem::path(sourcePath).parent_path() / file;
    return HeadPath::tracked(loadTrackerCsv(file.string(), table.unit().metresPerUnit),
                             config.volume, rate, frames, file.string());
  }
  if (table.has("rate")) table.failKey("rate", "applies to a tracker path only");
  const std::string name = table.string("name");
  const bool turns = name == "rotation" || name == "orbit";
  if (table.has("step_deg") && !turns)
    table.failKey("step_deg", "applies to the rotation and orbit paths only");
  const double step = table.has("step_deg") ? table.angleDeg("step_deg") : kDefaultStepDeg;
  const HeadPose& head = config.observer.head;
  if (name == "fixed") return HeadPath::fixed(head, config.volume, frames.value_or(1));
  if (name == "rotation")
    return HeadPath::rotation(head, config.volume, frames.value_or(kDefaultTurnFrames), step);
  if (name == "orbit")
    return HeadPath::orbit(head, config.volume, frames.value_or(kDefaultTurnFrames), step);
  if (name == "walk") {
    if (frames && *frames < 2)
      table.failKey("frames", "a walk needs at least 2 frames (the start and the centre)");
    return HeadPath::walk(head, config.volume, frames.value_or(kDefaultWalkFrames));
  }
  table.failKey("name", "\"" + name +
                            "\" is not a path; use \"fixed\", \"rotation\", \"orbit\", \"walk\", "
                            "or tracker = \"FILE.csv\"");
}
// [tracker]: a live source moves the head over whatever [path] does to the volume; a replay
// is the path itself.
void readTracker(const ConfigTable& root, const std::string& sourcePath, DisplayConfig& config) {
  if (!root.has("tracker")) return;
  const ConfigTable table = root.subtable("tracker");
  config.tracker = detail::readTrackerTable(table, sourcePath);
  if (root.has("path") && !config.tracker->live())
    table.failKey("source", "a replay is the head path: remove [path] (at line " +
                                std::to_string(root.lineOf("path")) + ") or use its tracker key");
  if (root.has("path") && root.subtable("path").has("tracker"))
    table.failKey("source",
                  "[path] already follows a tracker recording; a live tracker moves "
                  "the head, so [path] may only move the volume (rotation) or be "
                  "removed");
  if (!config.tracker->live()) config.path = detail::replayPath(*config.tracker, config.volume);
}
}  // namespace

DisplayConfig parseDisplayConfig(std::string_view text, const std::string& sourcePath) {
  const toml::table document = parseToml(text, sourcePath);
  DisplayConfig config;
  config.sourcePath = sourcePath;
  const LengthUnit unit = readUnit(ConfigTable(document, sourcePath, "", LengthUnit{}));
  config.metresPerUnit = unit.metresPerUnit;
  const ConfigTable root(document, sourcePath, "", unit);
  root.allowOnly({"units", "observer", "volume", "screen", "window", "pipe", "path", "tracker"});
  config.observer = readObserver(root);
  config.volume = readVolume(root);
  config.volumeAxesFromHeader = readVolumeAxesFromHeader(root);

  root.require("screen");
  std::vector<ConfigTable> screenTables = root.tableArray("screen", "[[screen]]");
  std::vector<ScreenEntry> entries;
  for (size_t i = 0; i < screenTables.size(); ++i)
    readScreen(screenTables[i], static_cast<int>(i), entries);
  const std::map<std::string, size_t> screenByName = indexScreenNames(entries);
  for (const ScreenEntry& entry : entries) checkFacesObserver(entry, config.observer);
  config.seamPairsCompared = checkSeams(entries);
  for (ScreenEntry& entry : entries) config.screens.push_back(entry.screen);

  std::vector<ConfigTable> windowTables = root.tableArray("window", "[[window]]");
  std::map<std::string, size_t> windowByName;
  config.windows = readWindows(windowTables, windowByName);

  root.require("pipe");
  std::vector<ConfigTable> pipeTables = root.tableArray("pipe", "[[pipe]]");
  std::map<std::string, const ConfigTable*> pipeByName;
  std::map<int, const ConfigTable*> firstPipeOfGroup;
  for (ConfigTable& table : pipeTables) {
    Pipe pipe = readPipe(table, screenByName, config.screens, pipeByName, windowByName);
    firstPipeOfGroup.emplace(pipe.group, &table);
    config.pipes.push_back(std::move(pipe));
  }
  if (config.pipes.empty())
    root.failKey("pipe", "the configuration has no [[pipe]]: nothing would be displayed");
  config.groupCount = checkGroupNumbers(firstPipeOfGroup);
  detail::attachWindowPipes(config.windows, windowTables, config.pipes, pipeTables);
  config.path = readPath(root, config, sourcePath);
  readTracker(root, sourcePath, config);
  return config;
}

DisplayConfig loadDisplayConfig(const std::string& path) {
  return parseDisplayConfig(readTextFile(path, kMaxConfigBytes, "the display configuration"), path);
}

Observer observerAtFrame(const DisplayConfig& config, int64_t frame) {
  Observer observer = config.observer;
  observer.head = config.path.frame(frame).head;
  return observer;
}

}  // namespace sw::stereo
