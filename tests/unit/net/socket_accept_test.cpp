// TcpListener::accept under the failures accept4 may report for one connection or one call
// (EINTR, ECONNABORTED): retried, not the end of the wait; a failure waiting cannot mend
// (EMFILE) is an error naming the listener. The failures come from a substitute accept4
// (setAcceptCallForTesting), since a kernel produces them only by chance. Oracle: whether the
// real connection is taken, and the error text.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <thread>

#include "core/error.h"
#include "net/compositor_client.h"
#include "net/handshake.h"
#include "net/socket.h"

namespace sw::net {
namespace {

using ::testing::HasSubstr;

// accept4 as a kernel may return it: interrupted by a signal, then a connection the peer
// reset before it was taken, then the real call.
std::atomic<int> gFailuresLeft{0};
int flakyAccept(int fd, sockaddr* address, socklen_t* length, int flags) {
  const int left = gFailuresLeft.fetch_sub(1);
  if (left > 0) {
    errno = left % 2 == 0 ? EINTR : ECONNABORTED;
    return -1;
  }
  return ::accept4(fd, address, length, flags);
}
int exhaustedAccept(int, sockaddr*, socklen_t*, int) {
  errno = EMFILE;
  return -1;
}

struct AcceptCallRestorer {
  ~AcceptCallRestorer() { setAcceptCallForTesting(nullptr); }
};

TEST(TcpListener, InterruptedAndAbortedAcceptsAreRetried) {
  const AcceptCallRestorer restore;
  setAcceptCallForTesting(&flakyAccept);
  TcpListener listener(0);
  gFailuresLeft = 4;
  TcpSocket client = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
  EXPECT_TRUE(listener.accept(10000).has_value());
  // The same through the handshake gate, as sw-display and sw-compositor --listen use it.
  const SessionToken token = SessionToken::generate();
  gFailuresLeft = 4;
  std::atomic<int> welcomed{-1};
  std::thread real([&] {
    try {
      TcpSocket socket = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
      greet(socket, {token.text(), Role::kCompositor, 0, 1, 1, "real"}, 10000);
      welcomed = 1;
    } catch (const Error& e) {
      std::fprintf(stderr, "real peer: %s\n", e.what());
      welcomed = 0;
    }
  });
  try {
    ConnectionOptions options;
    options.handshakeTimeoutMs = 20000;
    EXPECT_EQ(CompositorConnection::accept(listener, token, options).group().host, "real");
  } catch (const Error& e) {
    ADD_FAILURE() << e.what();
  }
  real.join();
  EXPECT_EQ(welcomed.load(), 1);
}

TEST(TcpListener, AnAcceptFailureWaitingCannotMendIsAnError) {
  const AcceptCallRestorer restore;
  setAcceptCallForTesting(&exhaustedAccept);
  TcpListener listener(0);
  TcpSocket client = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
  try {
    listener.accept(10000);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("accept on 127.0.0.1:"));
    EXPECT_THAT(e.what(), HasSubstr("Too many open files"));
  }
}

}  // namespace
}  // namespace sw::net
