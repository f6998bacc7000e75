#pragma once
// The first message on an accepted connection, read in pieces as bytes arrive, so that one
// thread can hold many handshakes at once (handshake_gate.h) and no connection can hold it.
// Only a hello is accepted: any other header is refused from its 12 bytes, and the payload
// buffer is sized by the announced length only after it was checked against the hello's
// limit (1 KiB), so a peer that has not shown the token costs at most that. Header and
// payload share one deadline: a peer that sends a byte at a time runs out of it like a
// silent one.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "net/framing.h"
#include "net/socket.h"

namespace sw::net {

// Long enough for any peer that is really trying (a hello is one small message sent right
// after connecting), short enough that stray or idle connections leave soon.
constexpr int kHelloTimeoutMs = 5000;

class HelloReader {
 public:
  enum class State { kReading, kDone, kFailed };
  using Clock = std::chrono::steady_clock;

  explicit HelloReader(int timeoutMs);

  // Takes whatever the socket holds now, never waiting. kDone: payload() is the hello's.
  State read(TcpSocket& socket);
  // Fails the handshake when its deadline has passed (a no-op otherwise); the new state.
  State expireAt(Clock::time_point now);

  State state() const { return mState; }
  const std::string& reason() const { return mReason; }  // kFailed: why
  // kFailed with a reason the peer should hear (a wrong message type or version), rather
  // than silence or a closed socket.
  bool tellPeer() const { return mTellPeer; }
  const std::vector<uint8_t>& payload() const { return mPayload; }
  Clock::time_point deadline() const { return mDeadline; }

 private:
  State failWith(std::string reason, bool tellPeer);

  int mTimeoutMs;
  Clock::time_point mDeadline;
  State mState = State::kReading;
  std::string mReason;
  bool mTellPeer = false;
  uint8_t mHeader[kHeaderBytes] = {};
  size_t mHeaderBytes = 0;
  bool mHeaderChecked = false;
  std::vector<uint8_t> mPayload;
  size_t mPayloadBytes = 0;
};

}  // namespace sw::net
