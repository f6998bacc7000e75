#pragma once
// shearwall's own tracker datagram, for any tracker that is not DTrack (a bridge script, a
// VRPN client, a test): one UDP datagram carries one head sample as one line of text,
//   head T X Y Z QW QX QY QZ
// separated by spaces or tabs, optionally ended by LF or CR LF: T the sender's time in
// seconds (finite, |T| <= 1e10; reported, not used for timing), X Y Z the head's position in
// the tracker's frame in the [tracker] section's `units` (metres by default), QW QX QY QZ its
// orientation trackerFromHead as a unit quaternion (length within 1e-3 of 1; renormalised).
// Anything else throws sw::Error naming the field.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <string_view>

namespace sw::stereo {

struct UdpLineSample {
  double time = 0.0;
  glm::dvec3 position{0.0};  // tracker units
  glm::dquat trackerFromHead{1.0, 0.0, 0.0, 0.0};
};

// Positions beyond this many tracker units from the origin are refused.
inline constexpr double kMaxUdpLineCoordinate = 1e6;

UdpLineSample parseUdpLineSample(std::string_view text);

}  // namespace sw::stereo
