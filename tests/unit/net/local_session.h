#pragma once
// A compositor group of threads serving one client over loopback, the whole protocol without
// mpirun: rank threads run serveGroup() on a LocalGroup, the root dials the test's listener
// with the session token, and the test holds the display side: a CompositorConnection, or
// (for malformed-message tests) the bare socket after the handshake.

#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "compositor/local_communicator.h"
#include "net/compositor_client.h"
#include "net/compositor_server.h"
#include "net/handshake.h"
#include "net/session_token.h"
#include "net/socket.h"

namespace sw::test {

class LocalSession {
 public:
  enum class Client { kConnection, kRawSocket };
  // memoryBudgetBytes: each rank's (ServerOptions), 0 for the default; beforeFrame: the
  // root's test seam (ServerOptions::beforeFrame).
  explicit LocalSession(int ranks, Client client = Client::kConnection, std::FILE* log = stderr,
                        uint64_t memoryBudgetBytes = 0,
                        std::function<void(const std::vector<int>&)> beforeFrame = {})
      : mToken(net::SessionToken::generate()), mGroup(ranks) {
    net::TcpListener listener(0);
    const int port = listener.port();
    net::ServerOptions options;
    options.log = log;
    options.memoryBudgetBytes = memoryBudgetBytes;
    options.messageTimeoutMs = 2000;
    options.sendTimeoutMs = 10000;
    options.beforeFrame = std::move(beforeFrame);
    mStatus.assign(static_cast<size_t>(ranks), -1);
    for (int r = 0; r < ranks; ++r) {
      mThreads.emplace_back([this, r, port, ranks, options] {
        if (r == 0) {
          net::TcpSocket socket = net::TcpSocket::connect("127.0.0.1", port, 5000);
          net::greet(socket, {mToken.text(), net::Role::kCompositor, 0, 1, ranks, "test"}, 5000);
          mStatus[0] = net::serveGroup(mGroup.rank(0), &socket, options);
        } else {
          mStatus[static_cast<size_t>(r)] = net::serveGroup(mGroup.rank(r), nullptr, options);
        }
      });
    }
    if (client == Client::kConnection) {
      net::ConnectionOptions connection;
      connection.sendTimeoutMs = 10000;
      mConnection = std::make_unique<net::CompositorConnection>(
          net::CompositorConnection::accept(listener, mToken, connection));
    } else {
      std::optional<net::TcpSocket> socket = listener.accept(5000);
      SW_CHECK(socket.has_value());
      net::welcome(*socket, mToken, net::Role::kCompositor, net::Role::kDisplay, 5000);
      mRaw = std::move(*socket);
    }
  }
  ~LocalSession() { finish(); }
  net::CompositorConnection& connection() { return *mConnection; }
  net::TcpSocket& raw() { return mRaw; }
  // Closes the display side and waits for every rank; their exit statuses.
  std::vector<int> finish() {
    mConnection.reset();  // says bye
    mRaw.close();
    for (std::thread& t : mThreads) t.join();
    mThreads.clear();
    return mStatus;
  }

 private:
  net::SessionToken mToken;
  compositor::LocalGroup mGroup;
  std::vector<std::thread> mThreads;
  std::vector<int> mStatus;
  std::unique_ptr<net::CompositorConnection> mConnection;
  net::TcpSocket mRaw;
};

}  // namespace sw::test
