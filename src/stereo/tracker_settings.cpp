#include "stereo/tracker_settings.h"

namespace sw::stereo {

const char* trackerSourceName(TrackerSource source) {
  switch (source) {
    case TrackerSource::kDTrack:
      return "dtrack";
    case TrackerSource::kUdpLines:
      return "udp-lines";
    case TrackerSource::kReplay:
      return "replay";
  }
  return "?";
}

HeadPose headInRoom(const TrackerSettings& settings, const glm::dvec3& positionTracker,
                    const glm::dquat& trackerFromBody) {
  HeadPose head;
  head.positionRoom = settings.roomFromTrackerTranslation +
                      settings.roomFromTrackerRotation * (settings.metresPerUnit * positionTracker);
  head.roomFromHead =
      glm::normalize(settings.roomFromTrackerRotation * trackerFromBody * settings.bodyFromHead);
  return head;
}

}  // namespace sw::stereo
