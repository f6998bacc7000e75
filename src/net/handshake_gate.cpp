#include "net/handshake_gate.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.h"
#include "net/handshake.h"

namespace sw::net {

namespace {
using Clock = HelloReader::Clock;
}  // namespace

HandshakeGate::HandshakeGate(TcpListener& listener, const SessionToken& token, Role expectedPeer,
                             Role self, GateOptions options)
    : mListener(listener),
      mToken(token),
      mExpectedPeer(expectedPeer),
      mSelf(self),
      mOptions(std::move(options)) {}

void HandshakeGate::drop(size_t index, const std::string& reason) {
  Pending& p = mPending[index];
  std::fprintf(mOptions.log, "%s: refused connection from %s: %s\n", mOptions.name.c_str(),
               p.peer.c_str(), reason.c_str());
  p.socket.close();
  mPending.erase(mPending.begin() + static_cast<std::ptrdiff_t>(index));
}

void HandshakeGate::admit(TcpSocket socket) {
  const std::string host = socket.peerHost();
  const auto fromHost = [&](const Pending& p) { return p.host == host; };
  if (static_cast<size_t>(std::count_if(mPending.begin(), mPending.end(), fromHost)) >=
      mOptions.maxPendingPerPeer) {
    const auto oldest = std::find_if(mPending.begin(), mPending.end(), fromHost);
    drop(static_cast<size_t>(oldest - mPending.begin()),
         "no hello yet, and " + std::to_string(mOptions.maxPendingPerPeer) +
             " newer handshakes from " + host + " are waiting (the limit per address)");
  }
  if (mPending.size() >= mOptions.maxPending)
    drop(0, "no hello yet, and " + std::to_string(mOptions.maxPending) +
                " newer handshakes are waiting (the limit)");
  const std::string peer = socket.peerName();
  mPending.push_back({std::move(socket), peer, host, HelloReader(mOptions.helloTimeoutMs)});
}

void HandshakeGate::acceptQueued() {
  // A bounded batch, so that the sockets already pending are read between batches.
  for (size_t n = 0; n < mOptions.maxPending; ++n) {
    std::optional<TcpSocket> socket = mListener.acceptQueued();
    if (!socket) return;
    admit(std::move(*socket));
  }
}

std::optional<GreetedPeer> HandshakeGate::conclude(Pending& p) {
  const std::string where = "connection from " + p.peer;
  if (p.reader.state() == HelloReader::State::kFailed) {
    if (p.reader.tellPeer()) refuseConnection(p.socket, p.reader.reason());
    return std::nullopt;
  }
  try {
    Hello hello = checkedHello(p.reader.payload(), mToken, mExpectedPeer);
    std::string error;
    if (!answerWelcome(p.socket, mSelf, mOptions.helloTimeoutMs, error)) {
      std::fprintf(mOptions.log, "%s: %s: sending welcome failed %s\n", mOptions.name.c_str(),
                   where.c_str(), error.c_str());
      return std::nullopt;
    }
    return GreetedPeer{std::move(p.socket), std::move(hello)};
  } catch (const Error& e) {
    std::fprintf(mOptions.log, "%s: refused %s: %s\n", mOptions.name.c_str(), where.c_str(),
                 e.what());
    refuseConnection(p.socket, e.what());
    return std::nullopt;
  }
}

int HandshakeGate::pollTimeoutMs(Clock::time_point until) const {
  Clock::time_point wake = until;
  for (const Pending& p : mPending) wake = std::min(wake, p.reader.deadline());
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(wake - Clock::now());
  return static_cast<int>(std::clamp<int64_t>(left.count() + 1, 0, 1 << 30));
}

std::optional<GreetedPeer> HandshakeGate::next(int timeoutMs) {
  const Clock::time_point until = timeoutMs < 0
                                      ? Clock::time_point::max()
                                      : Clock::now() + std::chrono::milliseconds(timeoutMs);
  std::vector<pollfd> fds;
  for (;;) {
    const Clock::time_point now = Clock::now();
    for (size_t i = mPending.size(); i-- > 0;)
      if (mPending[i].reader.expireAt(now) == HelloReader::State::kFailed)
        drop(i, mPending[i].reader.reason());
    if (now >= until) return std::nullopt;
    fds.assign(1, pollfd{mListener.handle(), POLLIN, 0});
    for (const Pending& p : mPending) fds.push_back({p.socket.handle(), POLLIN, 0});
    const int n = ::poll(fds.data(), fds.size(), pollTimeoutMs(until));
    if (n < 0 && errno != EINTR)
      fail("listen " + mListener.address() + ":" + std::to_string(mListener.port()),
           std::string("poll: ") + std::strerror(errno));
    if (n <= 0) continue;
    // Pending sockets first (index i + 1 in fds), newest last, so what has arrived is read
    // before a new batch of connections can displace anyone.
    for (size_t i = mPending.size(); i-- > 0;) {
      if (fds[i + 1].revents == 0) continue;
      if (mPending[i].reader.read(mPending[i].socket) == HelloReader::State::kReading) continue;
      std::optional<GreetedPeer> greeted = conclude(mPending[i]);
      const std::string reason = mPending[i].reader.reason();
      if (greeted) {
        mPending.erase(mPending.begin() + static_cast<std::ptrdiff_t>(i));
        return greeted;
      }
      if (mPending[i].reader.state() == HelloReader::State::kFailed)
        drop(i, reason);
      else
        mPending.erase(mPending.begin() + static_cast<std::ptrdiff_t>(i));
    }
    if (fds[0].revents != 0) acceptQueued();
  }
}

}  // namespace sw::net
