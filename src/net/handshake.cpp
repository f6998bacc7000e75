#include "net/handshake.h"

#include "core/error.h"
#include "net/framing.h"
#include "net/hello_reader.h"

namespace sw::net {

namespace {
const char* roleName(Role role) { return role == Role::kCompositor ? "compositor" : "display"; }
}  // namespace

Welcome greet(TcpSocket& socket, const Hello& hello, int timeoutMs) {
  const std::string where = "handshake with " + socket.peerName();
  std::string error;
  const IoStatus s =
      sendMessage(socket, MessageType::kHello, encodeHello(hello), timeoutMs, &error);
  if (s != IoStatus::kOk)
    fail(where, std::string("sending hello: ") + ioStatusName(s) + " " + error);
  Message reply;
  const ReceiveResult r = receiveMessage(socket, reply, timeoutMs, timeoutMs,
                                         {MessageType::kWelcome, MessageType::kError});
  if (!r.ok()) fail(where, "no welcome: " + r.reason);
  if (reply.type == MessageType::kError) fail(where, "refused: " + decodeError(reply.payload));
  return decodeWelcome(reply.payload);
}

Hello checkedHello(const std::vector<uint8_t>& payload, const SessionToken& token,
                   Role expectedPeer) {
  const Hello hello = decodeHello(payload);
  if (!token.matches(hello.token))
    fail("hello",
         "wrong session token (use the token of this run: SW_SESSION_TOKEN or "
         "SW_SESSION_TOKEN_FILE)");
  if (hello.role != expectedPeer)
    fail("hello", std::string("peer is a ") + roleName(hello.role) + ", expected a " +
                      roleName(expectedPeer));
  return hello;
}

void refuseConnection(TcpSocket& socket, const std::string& reason) {
  // Timeout 0: the reason fits a fresh socket's send buffer; a peer whose buffer is full is
  // not worth waiting for.
  sendMessage(socket, MessageType::kError, encodeError(reason), 0);
  socket.close();
}

bool answerWelcome(TcpSocket& socket, Role self, int timeoutMs, std::string& error) {
  return sendMessage(socket, MessageType::kWelcome, encodeWelcome({self}), timeoutMs, &error) ==
         IoStatus::kOk;
}

Hello welcome(TcpSocket& socket, const SessionToken& token, Role expectedPeer, Role self,
              int timeoutMs) {
  const std::string where = "connection from " + socket.peerName();
  HelloReader reader(timeoutMs);
  while (reader.read(socket) == HelloReader::State::kReading) {
    if (reader.expireAt(HelloReader::Clock::now()) != HelloReader::State::kReading) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        reader.deadline() - HelloReader::Clock::now());
    socket.waitReadable(static_cast<int>(std::max<int64_t>(0, left.count())) + 1);
  }
  if (reader.state() == HelloReader::State::kFailed) {
    // A wrong type or version is worth telling the peer; other failures have no one to tell.
    if (reader.tellPeer()) refuseConnection(socket, reader.reason());
    socket.close();
    fail(where, reader.reason());
  }
  Hello hello;
  try {
    hello = checkedHello(reader.payload(), token, expectedPeer);
  } catch (const Error& e) {
    refuseConnection(socket, e.what());
    fail(where, e.what());
  }
  std::string error;
  if (!answerWelcome(socket, self, timeoutMs, error))
    fail(where, "sending welcome failed " + error);
  return hello;
}

}  // namespace sw::net
