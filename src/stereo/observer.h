#pragma once
// The observer: a tracked head and two eyes. The head frame has its origin between the eyes,
// +x to the right, +y up, and looks along -z (OpenGL's eye frame); roomFromHead takes head
// vectors to the room frame. The eyes sit at -+iod/2 along the head's +x axis, each moved by
// an optional offset given in the head frame (metres); the mono eye is midway between them
// (the head position itself when the offsets are zero).

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string_view>

namespace sw::stereo {

enum class Eye { kLeft, kRight, kMono };

// "left", "right", "mono".
const char* eyeName(Eye eye);
std::optional<Eye> eyeFromName(std::string_view name);

inline constexpr double kDefaultIod = 0.064;  // metres, a typical adult

struct HeadPose {
  glm::dvec3 positionRoom{0.0, 0.0, 0.0};
  glm::dquat roomFromHead{1.0, 0.0, 0.0, 0.0};  // unit quaternion, glm order (w, x, y, z)
};

struct Observer {
  HeadPose head;
  double iod = kDefaultIod;
  glm::dvec3 leftEyeOffsetHead{0.0, 0.0, 0.0};
  glm::dvec3 rightEyeOffsetHead{0.0, 0.0, 0.0};
};

// The eye's position in the head frame.
glm::dvec3 eyeHead(const Observer& observer, Eye eye);
// The eye's position in the room frame, at the observer's head pose.
glm::dvec3 eyeRoom(const Observer& observer, Eye eye);

}  // namespace sw::stereo
