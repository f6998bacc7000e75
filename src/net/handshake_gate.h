#pragma once
// The acceptor's side of the handshake for a listener that stray, idle or hostile
// connections may reach (sw-display's per-pipe listeners, sw-compositor --listen). Every
// accepted connection gets its own hello deadline (kHelloTimeoutMs by default), and all
// pending handshakes advance together: one poll() over the listener and every pending
// socket, non-blocking reads into per-connection buffers (hello_reader.h). So the real peer
// is welcomed as soon as its hello is in, however many idle or byte-at-a-time connections
// sit beside it.
//
// Limits: at most maxPendingPerPeer handshakes from one address and maxPending in all; a new
// connection over a limit replaces the oldest pending one (from that address, or overall),
// which has had the longest to say hello. A real peer sends its hello the moment it has
// connected, so a flood can only displace it by opening that many connections from its own
// address in the instant between its connect and its hello.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "net/hello_reader.h"
#include "net/protocol.h"
#include "net/session_token.h"
#include "net/socket.h"

namespace sw::net {

struct GateOptions {
  int helloTimeoutMs = kHelloTimeoutMs;
  size_t maxPendingPerPeer = 8;
  size_t maxPending = 64;
  std::FILE* log = stderr;         // one line per refused or dropped connection
  std::string name = "shearwall";  // the log lines' prefix
};

struct GreetedPeer {
  TcpSocket socket;
  Hello hello;
};

class HandshakeGate {
 public:
  // The listener must outlive the gate.
  HandshakeGate(TcpListener& listener, const SessionToken& token, Role expectedPeer, Role self,
                GateOptions options = {});

  // The first connection whose hello shows the token and the expected role, welcomed; nothing
  // when none did within timeoutMs (-1: no limit). Connections still pending stay pending
  // for the next call; the gate closes them when it goes.
  std::optional<GreetedPeer> next(int timeoutMs);

  size_t pending() const { return mPending.size(); }

 private:
  struct Pending {
    TcpSocket socket;
    std::string peer;  // "host:port", for the log
    std::string host;  // the per-peer limit's key
    HelloReader reader;
  };

  void acceptQueued();
  void admit(TcpSocket socket);
  void drop(size_t index, const std::string& reason);
  // A finished handshake: the welcomed peer, or nothing (refused and logged).
  std::optional<GreetedPeer> conclude(Pending& pending);
  int pollTimeoutMs(HelloReader::Clock::time_point until) const;

  TcpListener& mListener;
  const SessionToken& mToken;
  Role mExpectedPeer, mSelf;
  GateOptions mOptions;
  std::vector<Pending> mPending;  // oldest first
};

}  // namespace sw::net
