#include "stereo/tracker_table.h"

#include <filesystem>
#include <utility>
#include <vector>

#include "stereo/dtrack_datagram.h"
#include "stereo/tracker_recording.h"

namespace sw::stereo::detail {

namespace {

constexpr double kMaxReplayRate = 10000.0;

TrackerSource readSource(const ConfigTable& table) {
  const std::string name = table.string("source");
  if (name == "dtrack") return TrackerSource::kDTrack;
  if (name == "udp-lines") return TrackerSource::kUdpLines;
  if (name == "replay") return TrackerSource::kReplay;
  table.failKey("source", "\"" + name +
                              "\" is not a tracker source; use \"dtrack\", \"udp-lines\" or "
                              "\"replay\"");
}

double readTrackerUnit(const ConfigTable& table, TrackerSource source) {
  if (!table.has("units"))
    return source == TrackerSource::kDTrack     ? 0.001
           : source == TrackerSource::kUdpLines ? 1.0
                                                : table.unit().metresPerUnit;
  const std::string name = table.string("units");
  if (name == "m") return 1.0;
  if (name == "cm") return 0.01;
  if (name == "mm") return 0.001;
  table.failKey("units", "\"" + name + "\" is not a unit; use \"m\", \"cm\" or \"mm\"");
}

void readLiveKeys(const ConfigTable& table, TrackerSettings& s) {
  if (table.has("address")) s.bindAddress = table.string("address");
  if (table.has("port")) s.port = static_cast<int>(table.integer("port", 0, 65535));
  if (table.has("body")) {
    if (s.source != TrackerSource::kDTrack)
      table.failKey("body",
                    "applies to source = \"dtrack\" only (a udp-lines datagram is the "
                    "head)");
    s.body = table.integer("body", 0, kMaxDTrackBodyId);
  }
  if (table.has("lost_after_ms"))
    s.lostAfterMs = static_cast<int>(table.integer("lost_after_ms", 1, kMaxLostAfterMs));
  if (table.has("lockstep")) {
    const toml::node& value = *table.raw().get("lockstep");
    if (!value.is_boolean())
      table.failKey("lockstep", std::string("expected true or false, got ") + nodeTypeName(value));
    s.lockstep = value.as_boolean()->get();
    if (s.lockstep && s.source != TrackerSource::kDTrack)
      table.failKey("lockstep", "needs the DTrack frame counter: source = \"dtrack\" only");
  }
}

void readReplayKeys(const ConfigTable& table, const std::string& sourcePath, TrackerSettings& s) {
  table.require("file");
  std::filesystem::path file = table.string("file");
  if (file.is_relative()) file = std::filesystem::path(sourcePath).parent_path() / file;
  s.replayFile = file.string();
  if (table.has("rate")) {
    s.replayRate = table.number("rate");
    if (!(s.replayRate > 0.0 && s.replayRate <= kMaxReplayRate))
      table.failKey("rate", "frames per second must lie in (0, 10000]");
  }
}

}  // namespace

TrackerSettings readTrackerTable(const ConfigTable& table, const std::string& sourcePath) {
  table.require("source");
  TrackerSettings s;
  s.source = readSource(table);
  if (s.live())
    table.allowOnly({"source", "address", "port", "body", "units", "lost_after_ms", "lockstep",
                     "room_from_tracker_translation", "room_from_tracker_rotation",
                     "body_from_head_rotation"});
  else
    table.allowOnly({"source", "file", "rate", "units", "room_from_tracker_translation",
                     "room_from_tracker_rotation"});
  s.metresPerUnit = readTrackerUnit(table, s.source);
  if (table.has("room_from_tracker_translation"))
    s.roomFromTrackerTranslation = table.position("room_from_tracker_translation");
  if (table.has("room_from_tracker_rotation"))
    s.roomFromTrackerRotation = table.quaternion("room_from_tracker_rotation");
  if (table.has("body_from_head_rotation"))
    s.bodyFromHead = table.quaternion("body_from_head_rotation");
  if (s.live())
    readLiveKeys(table, s);
  else
    readReplayKeys(table, sourcePath, s);
  return s;
}

HeadPath replayPath(const TrackerSettings& settings, const VolumePlacement& volume) {
  // The CSV reader scales to metres; the transform is then applied at unit scale.
  const TrackerRecording recorded = loadTrackerCsv(settings.replayFile, settings.metresPerUnit);
  TrackerSettings inRoom = settings;
  inRoom.metresPerUnit = 1.0;
  std::vector<TrackerSample> samples;
  for (const TrackerSample& s : recorded.samples())
    samples.push_back({s.time, headInRoom(inRoom, s.head.positionRoom, s.head.roomFromHead)});
  return HeadPath::tracked(TrackerRecording(std::move(samples)), volume, settings.replayRate,
                           std::nullopt, settings.replayFile);
}

}  // namespace sw::stereo::detail
