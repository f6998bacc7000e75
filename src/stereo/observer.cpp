#include "stereo/observer.h"

namespace sw::stereo {

const char* eyeName(Eye eye) {
  switch (eye) {
    case Eye::kLeft:
      return "left";
    case Eye::kRight:
      return "right";
    case Eye::kMono:
      return "mono";
  }
  return "unknown";
}

std::optional<Eye> eyeFromName(std::string_view name) {
  if (name == "left") return Eye::kLeft;
  if (name == "right") return Eye::kRight;
  if (name == "mono") return Eye::kMono;
  return std::nullopt;
}

glm::dvec3 eyeHead(const Observer& observer, Eye eye) {
  const glm::dvec3 leftHead =
      glm::dvec3(-0.5 * observer.iod, 0.0, 0.0) + observer.leftEyeOffsetHead;
  const glm::dvec3 rightHead =
      glm::dvec3(0.5 * observer.iod, 0.0, 0.0) + observer.rightEyeOffsetHead;
  switch (eye) {
    case Eye::kLeft:
      return leftHead;
    case Eye::kRight:
      return rightHead;
    case Eye::kMono:
      break;
  }
  return 0.5 * (leftHead + rightHead);
}

glm::dvec3 eyeRoom(const Observer& observer, Eye eye) {
  return observer.head.positionRoom + observer.head.roomFromHead * eyeHead(observer, eye);
}

}  // namespace sw::stereo
