#include "stereo/udp_line_sample.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "stereo/tracker_recording.h"
#include "stereo/tracker_text.h"

namespace sw::stereo {

UdpLineSample parseUdpLineSample(std::string_view text) {
  const std::string where = "udp-lines datagram";
  if (!text.empty() && text.back() == '\n') text.remove_suffix(1);
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  if (text.find_first_of("\r\n") != std::string_view::npos)
    fail(where, "one line a datagram, got several");
  const std::vector<std::string_view> fields = words(text);
  if (fields.empty() || fields[0] != "head")
    fail(where, "expected 'head T X Y Z QW QX QY QZ', got " + excerpt(text));
  if (fields.size() != 9)
    fail(where, "expected 8 numbers after 'head' (T X Y Z QW QX QY QZ), got " +
                    std::to_string(fields.size() - 1));
  UdpLineSample sample;
  sample.time = trackerNumber(fields[1], "T", -kMaxTrackerTimestamp, kMaxTrackerTimestamp, where);
  const char* names[] = {"X", "Y", "Z", "QW", "QX", "QY", "QZ"};
  double v[7];
  for (size_t i = 0; i < 7; ++i) {
    const double bound = i < 3 ? kMaxUdpLineCoordinate : 1.0 + kUnitQuaternionTolerance;
    v[i] = trackerNumber(fields[i + 2], names[i], -bound, bound, where);
  }
  sample.position = glm::dvec3(v[0], v[1], v[2]);
  const glm::dquat q(v[3], v[4], v[5], v[6]);
  const double length = glm::length(q);
  if (!(std::abs(length - 1.0) <= kUnitQuaternionTolerance))
    fail(where, "the quaternion QW QX QY QZ has length " + std::to_string(length) +
                    "; a unit quaternion (length 1 within 1e-3) is required");
  sample.trackerFromHead = q / length;
  return sample;
}

}  // namespace sw::stereo
