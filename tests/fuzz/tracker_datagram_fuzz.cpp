// Fuzz target: one UDP datagram of a live head tracker, parsed both ways a receiver may be
// configured (stereo/tracker_receiver.h): A.R.T. DTrack2 ASCII records and shearwall's own
// udp-lines sample. Only sw::Error may come out.
#include <string_view>

#include "core/error.h"
#include "stereo/dtrack_datagram.h"
#include "stereo/udp_line_sample.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)sw::stereo::parseDTrackDatagram(text);
  } catch (const sw::Error&) {
  }
  try {
    (void)sw::stereo::parseUdpLineSample(text);
  } catch (const sw::Error&) {
  }
  return 0;
}
