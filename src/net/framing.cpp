#include "net/framing.h"

#include <algorithm>
#include <chrono>

#include "core/check.h"
#include "core/stopwatch.h"
#include "net/wire.h"

namespace sw::net {

namespace {
constexpr uint32_t kKiB = 1024, kMiB = 1024 * 1024;

// The payload grows with the bytes that have arrived, in steps of 1 MiB and then doubling, so
// that a header alone, whatever length it announces, makes the receiver allocate at most
// 1 MiB, and a sender holds at most twice what it sent: before, a 12-byte frame-reply header
// allocated and zero-filled its type's whole limit (1 GiB) before a byte of payload came
// (issue 13; tests/fuzz found it as a timeout). One deadline covers all steps, as one
// receiveAll did; messageMs < 0 waits forever.
IoStatus receivePayload(TcpSocket& socket, std::vector<uint8_t>& payload, uint32_t length,
                        int messageMs, std::string* error) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + std::chrono::milliseconds(messageMs);
  payload.clear();
  while (payload.size() < length) {
    const size_t have = payload.size();
    payload.resize(std::min<size_t>(length, std::max<size_t>(kMiB, 2 * have)));
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    const int waitMs = messageMs < 0 ? -1 : static_cast<int>(std::max<int64_t>(0, left.count()));
    const IoStatus s =
        socket.receiveAll(payload.data() + have, payload.size() - have, waitMs, error);
    if (s != IoStatus::kOk) return s;
  }
  return IoStatus::kOk;
}

}  // namespace

const char* messageTypeName(MessageType type) {
  switch (type) {
    case MessageType::kHello:
      return "hello";
    case MessageType::kWelcome:
      return "welcome";
    case MessageType::kError:
      return "error";
    case MessageType::kBye:
      return "bye";
    case MessageType::kVolumeBegin:
      return "volume begin";
    case MessageType::kVolumeChunk:
      return "volume chunk";
    case MessageType::kVolumeEnd:
      return "volume end";
    case MessageType::kVolumeReady:
      return "volume ready";
    case MessageType::kParameters:
      return "parameters";
    case MessageType::kFrameRequest:
      return "frame request";
    case MessageType::kFrameReply:
      return "frame reply";
  }
  return "unknown";
}

uint32_t maxPayload(MessageType type) {
  switch (type) {
    case MessageType::kHello:
      return 1 * kKiB;
    case MessageType::kWelcome:
      return 1 * kKiB;
    case MessageType::kError:
      return 8 * kKiB;
    case MessageType::kBye:
      return 0;
    case MessageType::kVolumeBegin:
      return 32 * kKiB;
    case MessageType::kVolumeChunk:
      return 16 * kMiB + 64;
    case MessageType::kVolumeEnd:
      return 64;
    case MessageType::kVolumeReady:
      return 1 * kKiB;
    case MessageType::kParameters:
      return 2 * kMiB;
    case MessageType::kFrameRequest:
      return 1 * kKiB;
    case MessageType::kFrameReply:
      return 1024 * kMiB;
  }
  return 0;
}

ReceiveResult decodeHeader(const uint8_t* bytes, MessageHeader& header,
                           std::initializer_list<MessageType> accepted) {
  WireReader reader(bytes, kHeaderBytes, "message header");
  const uint32_t magic = reader.u32("magic");
  const uint16_t version = reader.u16("version");
  const auto type = static_cast<MessageType>(reader.u16("type"));
  const uint32_t length = reader.u32("length");
  if (magic != kMagic) return {ReceiveStatus::kMalformed, "not a shearwall message (bad magic)"};
  if (version != kProtocolVersion)
    return {ReceiveStatus::kMalformed, "protocol version " + std::to_string(version) +
                                           ", this build speaks " +
                                           std::to_string(kProtocolVersion)};
  if (maxPayload(type) == 0 && type != MessageType::kBye)
    return {ReceiveStatus::kMalformed,
            "unknown message type " + std::to_string(static_cast<unsigned>(type))};
  if (accepted.size() > 0 && std::find(accepted.begin(), accepted.end(), type) == accepted.end()) {
    std::string expected;
    for (const MessageType t : accepted)
      expected += (expected.empty() ? "" : " or ") + std::string(messageTypeName(t));
    return {ReceiveStatus::kMalformed, "expected " + expected + ", got " + messageTypeName(type) +
                                           " (" + std::to_string(length) +
                                           " bytes announced, none read)"};
  }
  if (length > maxPayload(type))
    return {ReceiveStatus::kMalformed, std::string(messageTypeName(type)) + " of " +
                                           std::to_string(length) + " bytes is over its limit of " +
                                           std::to_string(maxPayload(type))};
  header = {type, length};
  return {};
}

ReceiveResult receiveMessage(TcpSocket& socket, Message& message, int waitMs, int messageMs,
                             std::initializer_list<MessageType> accepted) {
  const IoStatus ready = socket.waitReadable(waitMs);
  if (ready == IoStatus::kTimeout)
    return {ReceiveStatus::kIdle, "no message within " + std::to_string(waitMs) + " ms"};
  if (ready != IoStatus::kOk) return {ReceiveStatus::kError, ioStatusName(ready)};
  // One deadline for the whole message: a peer sending a byte at a time cannot stretch it.
  const Stopwatch clock;
  const auto leftMs = [&] {
    return messageMs < 0 ? -1 : std::max(0, messageMs - static_cast<int>(clock.elapsedMs()));
  };
  uint8_t bytes[kHeaderBytes];
  std::string error;
  IoStatus s = socket.receiveAll(bytes, sizeof bytes, messageMs, &error);
  if (s == IoStatus::kClosed) return {ReceiveStatus::kClosed, "connection closed by peer"};
  if (s == IoStatus::kTimeout)
    return {ReceiveStatus::kTimeout,
            "message header incomplete after " + std::to_string(messageMs) + " ms"};
  if (s != IoStatus::kOk) return {ReceiveStatus::kError, "receive: " + error};
  MessageHeader header;
  const ReceiveResult checked = decodeHeader(bytes, header, accepted);
  if (!checked.ok()) return checked;
  const MessageType type = header.type;
  message.type = type;
  s = receivePayload(socket, message.payload, header.length, leftMs(), &error);
  if (s == IoStatus::kClosed)
    return {ReceiveStatus::kClosed,
            std::string(messageTypeName(type)) + " truncated: connection closed"};
  if (s == IoStatus::kTimeout)
    return {ReceiveStatus::kTimeout, std::string(messageTypeName(type)) + " incomplete after " +
                                         std::to_string(messageMs) + " ms"};
  if (s != IoStatus::kOk) return {ReceiveStatus::kError, "receive: " + error};
  return {};
}

IoStatus sendMessage(TcpSocket& socket, MessageType type, const std::vector<uint8_t>& payload,
                     int timeoutMs, std::string* error) {
  SW_CHECK_LE(payload.size(), maxPayload(type));
  WireWriter header;
  header.u32(kMagic);
  header.u16(kProtocolVersion);
  header.u16(static_cast<uint16_t>(type));
  header.u32(static_cast<uint32_t>(payload.size()));
  const IoStatus s = socket.sendAll(header.data().data(), header.data().size(), timeoutMs, error);
  if (s != IoStatus::kOk || payload.empty()) return s;
  return socket.sendAll(payload.data(), payload.size(), timeoutMs, error);
}

}  // namespace sw::net
