#include "net/handshake.h"

#include "core/error.h"
#include "net/framing.h"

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
  const ReceiveResult r = receiveMessage(socket, reply, timeoutMs, timeoutMs);
  if (!r.ok()) fail(where, "no welcome: " + r.reason);
  if (reply.type == MessageType::kError) fail(where, "refused: " + decodeError(reply.payload));
  if (reply.type != MessageType::kWelcome)
    fail(where, std::string("expected welcome, got ") + messageTypeName(reply.type));
  return decodeWelcome(reply.payload);
}

Hello welcome(TcpSocket& socket, const SessionToken& token, Role expectedPeer, Role self,
              int timeoutMs) {
  const std::string where = "connection from " + socket.peerName();
  const auto refuse = [&](const std::string& reason) {
    sendMessage(socket, MessageType::kError, encodeError(reason), 1000);
    socket.close();
    fail(where, reason);
  };
  Message message;
  const ReceiveResult r = receiveMessage(socket, message, timeoutMs, timeoutMs);
  if (!r.ok()) {
    // A version mismatch is worth telling the peer; other failures have no one to tell.
    if (r.status == ReceiveStatus::kMalformed) refuse(r.reason);
    socket.close();
    fail(where, "no hello: " + r.reason);
  }
  if (message.type != MessageType::kHello)
    refuse(std::string("expected hello first, got ") + messageTypeName(message.type));
  Hello hello;
  try {
    hello = decodeHello(message.payload);
  } catch (const Error& e) {
    refuse(e.what());
  }
  if (!token.matches(hello.token))
    refuse(
        "wrong session token (use the token of this run: SW_SESSION_TOKEN or "
        "SW_SESSION_TOKEN_FILE)");
  if (hello.role != expectedPeer)
    refuse(std::string("peer is a ") + roleName(hello.role) + ", expected a " +
           roleName(expectedPeer));
  std::string error;
  if (sendMessage(socket, MessageType::kWelcome, encodeWelcome({self}), timeoutMs, &error) !=
      IoStatus::kOk)
    fail(where, "sending welcome failed " + error);
  return hello;
}

}  // namespace sw::net
