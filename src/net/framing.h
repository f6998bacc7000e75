#pragma once
// Length-prefixed messages over one TCP socket. Every message is a 12-byte header
//   magic "SWNP" (u32 0x504e5753), version u16, type u16, payload length u32
// (little-endian) followed by the payload. The receiver checks the magic, the version, that
// the type is known and that the length is within that type's limit before it allocates
// anything, so a stray or malicious peer can make it allocate at most one message's limit.

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "net/socket.h"

namespace sw::net {

constexpr uint32_t kMagic = 0x504e5753;  // "SWNP" as little-endian bytes
// 2: frame replies carry the pixel layout and tint (luminance-alpha images).
// 3: frame requests may carry their own quality (adaptive quality), and volume begin carries
//    the axis order of --orientation header; both carry a volume slot (the timepoints of
//    sw-display --timepoint-step, one volume per slot).
// 4: parameters carry opacity correction per frame (an enumeration in place of a boolean),
//    the classification, the slice samples and the luminance choice.
constexpr uint16_t kProtocolVersion = 4;
constexpr size_t kHeaderBytes = 12;

enum class MessageType : uint16_t {
  kHello = 1,          // dialer -> acceptor: token, role, group
  kWelcome = 2,        // acceptor -> dialer: accepted
  kError = 3,          // either way, then the sender closes: the reason
  kBye = 4,            // display -> compositors: end of session, exit cleanly
  kVolumeBegin = 5,    // display -> compositors
  kVolumeChunk = 6,    // display -> compositors: offset, samples
  kVolumeEnd = 7,      // display -> compositors
  kVolumeReady = 8,    // compositors -> display: loaded, with its memory use
  kParameters = 9,     // display -> compositors: TF and every rendering setting
  kFrameRequest = 10,  // display -> compositors
  kFrameReply = 11,    // compositors -> display
};
const char* messageTypeName(MessageType type);  // "hello", ...; "unknown" otherwise
// The largest payload a message of this type may have (0 for an unknown type).
uint32_t maxPayload(MessageType type);

struct Message {
  MessageType type = MessageType::kError;
  std::vector<uint8_t> payload;
};

// kIdle: nothing arrived within waitMs (not an error); kTimeout: a message started but did
// not finish in time (the connection is then out of step and must be closed).
enum class ReceiveStatus { kOk, kIdle, kTimeout, kClosed, kMalformed, kError };

struct ReceiveResult {
  ReceiveStatus status = ReceiveStatus::kOk;
  std::string reason;  // for anything but kOk: what happened, for the log
  bool ok() const { return status == ReceiveStatus::kOk; }
};

struct MessageHeader {
  MessageType type = MessageType::kError;
  uint32_t length = 0;
};
// Checks the 12 header bytes: magic, version, a known type, the length within the type's
// limit and, when `accepted` is not empty, a type in `accepted`. kOk or kMalformed with why.
ReceiveResult decodeHeader(const uint8_t* bytes, MessageHeader& header,
                           std::initializer_list<MessageType> accepted = {});

// waitMs bounds the wait for the first byte (-1: forever, for an idle server); once a
// message has started, all of it (header and payload together) must arrive within
// messageMs. `accepted` (when not empty): the only types taken; any other is kMalformed
// from its header alone, before its payload is allocated (a peer that has not shown the
// token can then cost no more than the expected message's small limit).
ReceiveResult receiveMessage(TcpSocket& socket, Message& message, int waitMs, int messageMs,
                             std::initializer_list<MessageType> accepted = {});
// The payload must be within maxPayload(type) (a programming error otherwise).
IoStatus sendMessage(TcpSocket& socket, MessageType type, const std::vector<uint8_t>& payload,
                     int timeoutMs, std::string* error = nullptr);

}  // namespace sw::net
