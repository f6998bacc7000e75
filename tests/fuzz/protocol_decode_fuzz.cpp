// Fuzz target: every message decoder of the protocol (src/net/protocol.h). The first byte
// picks the decoder (kDecoders below, modulo their count); the rest is the payload, as
// framing hands it over. A frame reply is also decoded a second time into the same
// FrameReply, the display's path that reuses the previous frame's vectors.
#include <functional>
#include <vector>

#include "core/error.h"
#include "fuzz_support.h"
#include "net/protocol.h"

namespace {

using Payload = std::vector<uint8_t>;

void decodeReplyTwice(const Payload& payload) {
  sw::net::FrameReply reply;
  try {
    sw::net::decodeFrameReply(payload, reply);
  } catch (const sw::Error&) {
  }
  sw::net::decodeFrameReply(payload, reply);
}

const std::vector<std::function<void(const Payload&)>> kDecoders = {
    [](const Payload& p) { (void)sw::net::decodeHello(p); },
    [](const Payload& p) { (void)sw::net::decodeWelcome(p); },
    [](const Payload& p) { (void)sw::net::decodeError(p); },
    [](const Payload& p) { (void)sw::net::decodeVolumeBegin(p); },
    [](const Payload& p) { (void)sw::net::decodeVolumeChunkOffset(p); },
    [](const Payload& p) { (void)sw::net::decodeVolumeEnd(p); },
    [](const Payload& p) { (void)sw::net::decodeVolumeReady(p); },
    [](const Payload& p) { (void)sw::net::decodeParameters(p); },
    [](const Payload& p) { (void)sw::net::decodeFrameRequest(p); },
    [](const Payload& p) { (void)sw::net::decodeFrameReply(p); },
    decodeReplyTwice,
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Payload payload(data + 1, data + size);
  try {
    kDecoders[data[0] % kDecoders.size()](payload);
  } catch (const sw::Error&) {
  }
  return 0;
}
