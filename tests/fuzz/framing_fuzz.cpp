// Fuzz target: the framing layer (src/net/framing.h) reading a byte stream as a peer sends
// it: message after message from one end of a local stream socket pair whose other end
// wrote the input and closed. Each message received whole is handed to its type's decoder,
// as the client and the server do after the handshake. The stream ends at the first status
// other than kOk (closed, malformed, timeout); none of them may crash.
#include <sys/socket.h>
#include <unistd.h>

#include "core/error.h"
#include "fuzz_support.h"
#include "net/framing.h"
#include "net/protocol.h"

namespace {

// Short waits: every byte is in the socket before reading starts, so only a message the
// input cuts off waits, and it sees the closed end at once.
constexpr int kWaitMs = 100;

void decodeByType(const sw::net::Message& m) {
  using sw::net::MessageType;
  switch (m.type) {
    case MessageType::kHello:
      (void)sw::net::decodeHello(m.payload);
      break;
    case MessageType::kWelcome:
      (void)sw::net::decodeWelcome(m.payload);
      break;
    case MessageType::kError:
      (void)sw::net::decodeError(m.payload);
      break;
    case MessageType::kVolumeBegin:
      (void)sw::net::decodeVolumeBegin(m.payload);
      break;
    case MessageType::kVolumeChunk:
      (void)sw::net::decodeVolumeChunkOffset(m.payload);
      break;
    case MessageType::kVolumeEnd:
      (void)sw::net::decodeVolumeEnd(m.payload);
      break;
    case MessageType::kVolumeReady:
      (void)sw::net::decodeVolumeReady(m.payload);
      break;
    case MessageType::kParameters:
      (void)sw::net::decodeParameters(m.payload);
      break;
    case MessageType::kFrameRequest:
      (void)sw::net::decodeFrameRequest(m.payload);
      break;
    case MessageType::kFrameReply:
      (void)sw::net::decodeFrameReply(m.payload);
      break;
    case MessageType::kBye:
      break;
  }
}

// The input must fit the socket's buffer (-max_len in tests/fuzz/CMakeLists.txt is far
// below it), so that writing it all before reading cannot block.
void sendAndClose(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n <= 0) break;
    data += n;
    size -= static_cast<size_t>(n);
  }
  ::close(fd);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) return 0;
  sendAndClose(fds[1], data, size);
  sw::net::TcpSocket socket(fds[0]);
  sw::net::Message message;
  while (sw::net::receiveMessage(socket, message, kWaitMs, kWaitMs).ok()) {
    try {
      decodeByType(message);
    } catch (const sw::Error&) {
    }
  }
  return 0;
}
