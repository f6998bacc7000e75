#pragma once
// The first exchange on a new connection: the side that dialled sends hello (with the
// session token); the side that accepted checks the token before reading anything else and
// answers welcome, or an error message naming why, and closes. Either side may dial: the
// compositors dial the display by default (sw-compositor --connect), the display may dial
// compositors that listen.

#include <string>

#include "net/protocol.h"
#include "net/session_token.h"
#include "net/socket.h"

namespace sw::net {

// Dialer: sends `hello` and waits for welcome. Throws sw::Error with the peer's reason (bad
// token, version) or the socket's.
Welcome greet(TcpSocket& socket, const Hello& hello, int timeoutMs);

// Acceptor: reads hello within timeoutMs and checks token, role and protocol version. On
// failure it sends an error message, closes the socket and throws sw::Error with the reason.
Hello welcome(TcpSocket& socket, const SessionToken& token, Role expectedPeer, Role self,
              int timeoutMs);

}  // namespace sw::net
