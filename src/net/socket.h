#pragma once
// TCP sockets with deadlines: every blocking call takes a timeout, so neither end can hang
// on a peer that stopped answering (tests use loopback and port 0). Listeners bind to
// loopback unless an address is configured. SIGPIPE is never raised (MSG_NOSIGNAL): a lost
// peer is a status, not a signal.

#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace sw::net {

enum class IoStatus { kOk, kTimeout, kClosed, kError };
const char* ioStatusName(IoStatus status);

class TcpSocket {
 public:
  TcpSocket() = default;
  explicit TcpSocket(int fd);
  ~TcpSocket();
  TcpSocket(TcpSocket&& other) noexcept;
  TcpSocket& operator=(TcpSocket&& other) noexcept;
  TcpSocket(const TcpSocket&) = delete;
  TcpSocket& operator=(const TcpSocket&) = delete;

  // Throws sw::Error "connect HOST:PORT: reason" (unresolvable, refused, timed out).
  static TcpSocket connect(const std::string& host, int port, int timeoutMs);

  bool valid() const { return mFd >= 0; }
  // All `size` bytes, or a status saying why not; `error` gets the system's reason.
  IoStatus sendAll(const void* data, size_t size, int timeoutMs, std::string* error = nullptr);
  IoStatus receiveAll(void* data, size_t size, int timeoutMs, std::string* error = nullptr);
  // What has arrived, up to `size` bytes, without waiting: kOk with `received` (0 when
  // nothing is there yet), or why no more will come.
  IoStatus receiveAvailable(void* data, size_t size, size_t& received,
                            std::string* error = nullptr);
  // Waits until a byte (or the peer's close) can be read; timeoutMs < 0 waits forever.
  IoStatus waitReadable(int timeoutMs);
  // Stops both directions, so a thread blocked on this socket wakes up.
  void shutdown();
  // Ends the connection so that what was sent last is read: stops sending (the peer sees the
  // end after our last message), then reads and drops what the peer still sends until it
  // closes or timeoutMs pass, then closes. A plain close() with the peer's data unread sends
  // a reset, and a peer still sending then gets a broken pipe instead of our last message.
  void closeAfterDraining(int timeoutMs);
  void close();
  std::string peerName() const;  // "127.0.0.1:40312"
  std::string peerHost() const;  // "127.0.0.1"
  // The descriptor, for poll() over many sockets at once (handshake_gate.h); -1 when closed.
  int handle() const { return mFd; }

 private:
  int mFd = -1;
};

class TcpListener {
 public:
  // address: a numeric IPv4 address or host name to bind ("127.0.0.1" by default, "0.0.0.0"
  // for every interface); port 0 picks a free port. Throws sw::Error naming address and port.
  explicit TcpListener(int port = 0, const std::string& address = "127.0.0.1");
  ~TcpListener();
  TcpListener(const TcpListener&) = delete;
  TcpListener& operator=(const TcpListener&) = delete;
  int port() const { return mPort; }
  const std::string& address() const { return mAddress; }
  // The next connection, or nothing when none arrived within timeoutMs. A connection that
  // the peer gave up before it was taken (ECONNABORTED), or a signal (EINTR), is not an
  // error: it keeps waiting. Throws sw::Error for a failure that waiting cannot mend (out of
  // descriptors, a broken listener), naming the address.
  std::optional<TcpSocket> accept(int timeoutMs);
  // A connection already queued, or nothing (none queued, or one that failed on its way in).
  std::optional<TcpSocket> acceptQueued();
  int handle() const { return mFd; }  // for poll() together with pending connections

 private:
  int mFd = -1;
  int mPort = 0;
  std::string mAddress;
};

// Tests only: the accept4() the listeners call, so a test can make it fail as a kernel may
// (EINTR, ECONNABORTED). nullptr restores the system's.
using AcceptCall = int (*)(int fd, sockaddr* address, socklen_t* length, int flags);
void setAcceptCallForTesting(AcceptCall call);

// "HOST:PORT" -> host and port; throws sw::Error naming `where` for a malformed endpoint.
// Port 0 ("any free port") only where the caller listens.
struct Endpoint {
  std::string host;
  int port = 0;
};
Endpoint parseEndpoint(const std::string& text, const std::string& where, bool listening = false);

}  // namespace sw::net
