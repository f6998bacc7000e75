#pragma once
// The [tracker] section of a display configuration (schema: config/README.md): where the
// head's pose comes from and how the tracker's frame maps to the room.
//
// A tracker reports the pose of a body (the target on the glasses) in its own frame: a
// position in its own unit and a rotation trackerFromBody. The room sees
//   positionRoom = roomFromTracker * (metresPerUnit * positionTracker)
//   roomFromHead = rotation(roomFromTracker) * trackerFromBody * bodyFromHead
// so a Z-up tracker room, a tracker origin on the floor's corner, and a target mounted
// turned on the glasses are all set in the file, not in the tracker.

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "stereo/observer.h"

namespace sw::stereo {

enum class TrackerSource { kDTrack, kUdpLines, kReplay };

// "dtrack", "udp-lines", "replay".
const char* trackerSourceName(TrackerSource source);

inline constexpr int kDefaultDTrackPort = 5000;
inline constexpr int kDefaultLostAfterMs = 250;
inline constexpr int kMaxLostAfterMs = 600000;

struct TrackerSettings {
  TrackerSource source = TrackerSource::kDTrack;
  std::string bindAddress = "127.0.0.1";       // IPv4; "0.0.0.0" for every interface
  int port = kDefaultDTrackPort;               // UDP; 0 picks a free one (tests)
  int64_t body = 0;                            // DTrack 6d body id (counting from 0)
  double metresPerUnit = 0.001;                // of the tracker's positions (DTrack: mm)
  glm::dvec3 roomFromTrackerTranslation{0.0};  // metres, room frame
  glm::dquat roomFromTrackerRotation{1.0, 0.0, 0.0, 0.0};
  glm::dquat bodyFromHead{1.0, 0.0, 0.0, 0.0};
  int lostAfterMs = kDefaultLostAfterMs;  // no sample for longer: tracking lost
  // DTrack only: frame f waits (up to lostAfterMs) for a datagram whose `fr` counter is at
  // least f before it latches (a sender that numbers its frames 0, 1, ... drives the display
  // frame by frame: replaying a session into recorded images, and the tests).
  bool lockstep = false;
  // replay: a tracker CSV (tracker_recording.h) shown at `replayRate` frames per second.
  std::string replayFile;
  double replayRate = 60.0;

  bool live() const { return source != TrackerSource::kReplay; }
};

// The head in the room from a body's pose in the tracker's frame (units as the tracker's).
HeadPose headInRoom(const TrackerSettings& settings, const glm::dvec3& positionTracker,
                    const glm::dquat& trackerFromBody);

}  // namespace sw::stereo
