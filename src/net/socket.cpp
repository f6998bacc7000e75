#include "net/socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/parse.h"

namespace sw::net {

namespace {

using Clock = std::chrono::steady_clock;

// Milliseconds left until `deadline` (-1: none), at least 0.
int remainingMs(const std::optional<Clock::time_point>& deadline) {
  if (!deadline) return -1;
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(*deadline - Clock::now());
  return static_cast<int>(std::max<int64_t>(0, left.count()));
}

std::optional<Clock::time_point> deadlineAfter(int timeoutMs) {
  if (timeoutMs < 0) return std::nullopt;
  return Clock::now() + std::chrono::milliseconds(timeoutMs);
}

IoStatus pollFor(int fd, short events, int timeoutMs) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int n = ::poll(&p, 1, timeoutMs);
    if (n > 0) return IoStatus::kOk;
    if (n == 0) return IoStatus::kTimeout;
    if (errno != EINTR) return IoStatus::kError;
  }
}

std::atomic<AcceptCall> gAcceptCall{nullptr};

// accept4 failures that concern one connection or one call, not the listener: the next
// call may well succeed (accept(2) lists the network errors Linux passes on this way).
bool transientAcceptError(int error) {
  switch (error) {
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
    case EINTR:
    case ECONNABORTED:
    case EPROTO:
    case ENETDOWN:
    case ENOPROTOOPT:
    case EHOSTDOWN:
    case ENONET:
    case EHOSTUNREACH:
    case EOPNOTSUPP:
    case ENETUNREACH:
    case EPERM:  // a firewall rule refused this one connection
      return true;
    default:
      return false;
  }
}

void setOptions(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  // A peer that vanishes without closing (a crashed host) is noticed by keep-alive probes.
  ::setsockopt(fd, SOL_SOCKET, SO_KEEPALIVE, &one, sizeof one);
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
}

}  // namespace

const char* ioStatusName(IoStatus status) {
  switch (status) {
    case IoStatus::kOk:
      return "ok";
    case IoStatus::kTimeout:
      return "timed out";
    case IoStatus::kClosed:
      return "connection closed by peer";
    case IoStatus::kError:
      return "socket error";
  }
  return "?";
}

TcpSocket::TcpSocket(int fd) : mFd(fd) {
  if (mFd >= 0) setOptions(mFd);
}

TcpSocket::~TcpSocket() { close(); }

TcpSocket::TcpSocket(TcpSocket&& other) noexcept : mFd(other.mFd) { other.mFd = -1; }

TcpSocket& TcpSocket::operator=(TcpSocket&& other) noexcept {
  if (this != &other) {
    close();
    mFd = other.mFd;
    other.mFd = -1;
  }
  return *this;
}

TcpSocket TcpSocket::connect(const std::string& host, int port, int timeoutMs) {
  const std::string where = "connect " + host + ":" + std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (rc != 0) fail(where, std::string("cannot resolve host: ") + ::gai_strerror(rc));
  const int fd = ::socket(found->ai_family, found->ai_socktype | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    ::freeaddrinfo(found);
    fail(where, std::string("socket: ") + std::strerror(errno));
  }
  TcpSocket socket(fd);
  const int c = ::connect(fd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  if (c != 0 && errno != EINPROGRESS) fail(where, std::strerror(errno));
  if (c != 0) {
    if (pollFor(fd, POLLOUT, timeoutMs) != IoStatus::kOk)
      fail(where, "no answer within " + std::to_string(timeoutMs) + " ms");
    int error = 0;
    socklen_t length = sizeof error;
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
    if (error != 0)
      fail(where, std::string(std::strerror(error)) + " (is the display side listening?)");
  }
  return socket;
}

IoStatus TcpSocket::sendAll(const void* data, size_t size, int timeoutMs, std::string* error) {
  const auto deadline = deadlineAfter(timeoutMs);
  const auto* p = static_cast<const uint8_t*>(data);
  while (size > 0) {
    if (mFd < 0) return IoStatus::kClosed;
    const ssize_t n = ::send(mFd, p, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      p += n;
      size -= static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const IoStatus s = pollFor(mFd, POLLOUT, remainingMs(deadline));
      if (s != IoStatus::kOk) return s;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (error) *error = std::strerror(errno);
    return (errno == EPIPE || errno == ECONNRESET) ? IoStatus::kClosed : IoStatus::kError;
  }
  return IoStatus::kOk;
}

IoStatus TcpSocket::receiveAll(void* data, size_t size, int timeoutMs, std::string* error) {
  const auto deadline = deadlineAfter(timeoutMs);
  auto* p = static_cast<uint8_t*>(data);
  while (size > 0) {
    if (mFd < 0) return IoStatus::kClosed;
    const ssize_t n = ::recv(mFd, p, size, MSG_DONTWAIT);
    if (n > 0) {
      p += n;
      size -= static_cast<size_t>(n);
      continue;
    }
    if (n == 0) return IoStatus::kClosed;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      const IoStatus s = pollFor(mFd, POLLIN, remainingMs(deadline));
      if (s != IoStatus::kOk) return s;
      continue;
    }
    if (errno == EINTR) continue;
    if (error) *error = std::strerror(errno);
    return errno == ECONNRESET ? IoStatus::kClosed : IoStatus::kError;
  }
  return IoStatus::kOk;
}

IoStatus TcpSocket::receiveAvailable(void* data, size_t size, size_t& received,
                                     std::string* error) {
  received = 0;
  auto* p = static_cast<uint8_t*>(data);
  while (received < size) {
    if (mFd < 0) return IoStatus::kClosed;
    const ssize_t n = ::recv(mFd, p + received, size - received, MSG_DONTWAIT);
    if (n > 0) {
      received += static_cast<size_t>(n);
      continue;
    }
    if (n == 0) return IoStatus::kClosed;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return IoStatus::kOk;
    if (errno == EINTR) continue;
    if (error) *error = std::strerror(errno);
    return errno == ECONNRESET ? IoStatus::kClosed : IoStatus::kError;
  }
  return IoStatus::kOk;
}

IoStatus TcpSocket::waitReadable(int timeoutMs) {
  if (mFd < 0) return IoStatus::kClosed;
  return pollFor(mFd, POLLIN, timeoutMs);
}

void TcpSocket::shutdown() {
  if (mFd >= 0) ::shutdown(mFd, SHUT_RDWR);
}

void TcpSocket::closeAfterDraining(int timeoutMs) {
  if (mFd < 0) return;
  ::shutdown(mFd, SHUT_WR);
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  std::vector<uint8_t> sink(size_t{1} << 16);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          end - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0 || pollFor(mFd, POLLIN, static_cast<int>(left)) != IoStatus::kOk) break;
    size_t received = 0;
    if (receiveAvailable(sink.data(), sink.size(), received) != IoStatus::kOk) break;
  }
  close();
}

void TcpSocket::close() {
  if (mFd >= 0) ::close(mFd);
  mFd = -1;
}

std::string TcpSocket::peerName() const {
  sockaddr_in address{};
  socklen_t length = sizeof address;
  if (mFd < 0 || ::getpeername(mFd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
    return "(not connected)";
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(address.sin_port));
}

std::string TcpSocket::peerHost() const {
  const std::string name = peerName();
  return name.substr(0, name.rfind(':'));
}

TcpListener::TcpListener(int port, const std::string& address) : mAddress(address) {
  const std::string where = "listen " + address + ":" + std::to_string(port);
  if (port < 0 || port > 65535) fail(where, "port must be 0..65535");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(address.c_str(), std::to_string(port).c_str(), &hints, &found);
  if (rc != 0) fail(where, std::string("cannot resolve address: ") + ::gai_strerror(rc));
  // Non-blocking: a connection the peer abandons between poll() and accept4() must not
  // leave accept4() waiting for the next one.
  mFd = ::socket(found->ai_family, found->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (mFd < 0) {
    ::freeaddrinfo(found);
    fail(where, std::string("socket: ") + std::strerror(errno));
  }
  const int one = 1;
  ::setsockopt(mFd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const int b = ::bind(mFd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  // The kernel's largest backlog: a burst of connections (stray or hostile) waits in the
  // queue for the handshake gate instead of being dropped and retried by SYN backoff.
  if (b != 0 || ::listen(mFd, SOMAXCONN) != 0) {
    const std::string reason = std::strerror(errno);
    ::close(mFd);
    mFd = -1;
    fail(where, reason);
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  ::getsockname(mFd, reinterpret_cast<sockaddr*>(&bound), &length);
  mPort = ntohs(bound.sin_port);
}

TcpListener::~TcpListener() {
  if (mFd >= 0) ::close(mFd);
}

std::optional<TcpSocket> TcpListener::acceptQueued() {
  const AcceptCall call = gAcceptCall.load();
  const int fd = call ? call(mFd, nullptr, nullptr, SOCK_CLOEXEC)
                      : ::accept4(mFd, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd >= 0) return TcpSocket(fd);
  if (transientAcceptError(errno)) return std::nullopt;
  fail("accept on " + mAddress + ":" + std::to_string(mPort), std::strerror(errno));
}

std::optional<TcpSocket> TcpListener::accept(int timeoutMs) {
  const auto deadline = deadlineAfter(timeoutMs);
  for (;;) {
    const IoStatus ready = pollFor(mFd, POLLIN, remainingMs(deadline));
    if (ready == IoStatus::kError)
      fail("accept on " + mAddress + ":" + std::to_string(mPort), std::strerror(errno));
    if (ready == IoStatus::kOk) {
      if (std::optional<TcpSocket> socket = acceptQueued()) return socket;
    }
    if (deadline && Clock::now() >= *deadline) return std::nullopt;
  }
}

void setAcceptCallForTesting(AcceptCall call) { gAcceptCall.store(call); }

Endpoint parseEndpoint(const std::string& text, const std::string& where, bool listening) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    fail(where, "'" + text + "' is not HOST:PORT");
  Endpoint e{text.substr(0, colon), 0};
  const int64_t port = parseInt(text.substr(colon + 1), where + " port");
  const int64_t lowest = listening ? 0 : 1;
  if (port < lowest || port > 65535)
    fail(where, "port " + std::to_string(port) + " is not " + std::to_string(lowest) + "..65535");
  e.port = static_cast<int>(port);
  return e;
}

}  // namespace sw::net
