#pragma once
// The first exchange on a new connection: the side that dialled sends hello (with the
// session token); the side that accepted checks the token before reading anything else and
// answers welcome, or an error message naming why, and closes. Either side may dial: the
// compositors dial the display by default (sw-compositor --connect), the display may dial
// compositors that listen.
//
// Before the token is checked nothing but a hello is read, into a buffer no larger than a
// hello's limit, under one deadline for the whole message (hello_reader.h). An acceptor that
// listens for many connections at once uses handshake_gate.h.

#include <string>

#include "net/protocol.h"
#include "net/session_token.h"
#include "net/socket.h"

namespace sw::net {

// Dialer: sends `hello` and waits for welcome (or an error), all within timeoutMs. Throws
// sw::Error with the peer's reason (bad token, version) or the socket's.
Welcome greet(TcpSocket& socket, const Hello& hello, int timeoutMs);

// Acceptor: reads hello within timeoutMs and checks token, role and protocol version. On
// failure it sends an error message, closes the socket and throws sw::Error with the reason.
Hello welcome(TcpSocket& socket, const SessionToken& token, Role expectedPeer, Role self,
              int timeoutMs);

// The pieces of welcome(), shared with the handshake gate. checkedHello decodes a hello's
// payload and checks the token and the role, throwing sw::Error with the reason to tell the
// peer. refuseConnection sends that reason (never waiting: a peer that does not read is not
// waited for) and closes. answerWelcome sends welcome; false (and `error`) if it could not.
Hello checkedHello(const std::vector<uint8_t>& payload, const SessionToken& token,
                   Role expectedPeer);
void refuseConnection(TcpSocket& socket, const std::string& reason);
bool answerWelcome(TcpSocket& socket, Role self, int timeoutMs, std::string& error);

}  // namespace sw::net
