// The acceptor's handshake under stray, idle, slow and hostile connections (handshake_gate.h,
// hello_reader.h). Oracles: which peer is welcomed (the real one, by its host name in the
// hello), what the others are told or that their sockets are closed, and the child
// process's peak memory for what must not be allocated. Every wait has a timeout far beyond
// what the fixed code needs; the code before these fixes fails them (the real peer given up,
// or a gigabyte allocated), it does not just run slower.

#include "net/handshake_gate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "core/error.h"
#include "net/compositor_client.h"
#include "net/framing.h"
#include "net/handshake.h"
#include "net/wire.h"
#include "test_support.h"

namespace sw::net {
namespace {

using ::testing::HasSubstr;

std::vector<uint8_t> helloBytes(const SessionToken& token, const std::string& host) {
  const std::vector<uint8_t> payload =
      encodeHello({token.text(), Role::kCompositor, 0, 1, 1, host});
  WireWriter w;
  w.u32(kMagic);
  w.u16(kProtocolVersion);
  w.u16(static_cast<uint16_t>(MessageType::kHello));
  w.u32(static_cast<uint32_t>(payload.size()));
  std::vector<uint8_t> bytes = w.take();
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  return bytes;
}

// A peer that sends a valid hello one byte every 100 ms, until the acceptor cuts it off; how
// many bytes it got out before that.
class Trickler {
 public:
  Trickler(int port, const SessionToken& token)
      : mSocket(TcpSocket::connect("127.0.0.1", port, 5000)), mBytes(helloBytes(token, "slow")) {
    mThread = std::thread([this] {
      for (size_t i = 0; i < mBytes.size() && !mStop; ++i) {
        if (mSocket.sendAll(&mBytes[i], 1, 1000) != IoStatus::kOk) return;
        mSent = i + 1;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
  }
  ~Trickler() {
    mStop = true;
    mThread.join();
  }
  size_t total() const { return mBytes.size(); }
  size_t sent() const { return mSent; }
  TcpSocket& socket() { return mSocket; }

 private:
  TcpSocket mSocket;
  std::vector<uint8_t> mBytes;
  std::atomic<bool> mStop{false};
  std::atomic<size_t> mSent{0};
  std::thread mThread;
};

// The real group: connects and greets; whether it was welcomed.
std::thread realPeer(int port, const SessionToken& token, std::atomic<int>& welcomed) {
  return std::thread([port, &token, &welcomed] {
    try {
      TcpSocket socket = TcpSocket::connect("127.0.0.1", port, 5000);
      greet(socket, {token.text(), Role::kCompositor, 0, 1, 1, "real"}, 10000);
      welcomed = 1;
      Message bye;
      receiveMessage(socket, bye, 10000, 10000);  // until the test closes the connection
    } catch (const Error& e) {
      std::fprintf(stderr, "real peer: %s\n", e.what());
      welcomed = 0;
    }
  });
}

TEST(HandshakeGate, IdleAndTricklingConnectionsDoNotHoldUpTheRealGroup) {
  // Five silent connections and a byte-at-a-time hello reach the listener first. Their hello
  // deadline (15 s) is longer than the real peer's patience (10 s), so the real group is
  // welcomed only if the handshakes run side by side, not because the others expired.
  const SessionToken token = SessionToken::generate();
  TcpListener listener(0);
  std::vector<TcpSocket> idle;
  for (int i = 0; i < 5; ++i)
    idle.push_back(TcpSocket::connect("127.0.0.1", listener.port(), 5000));
  Trickler slow(listener.port(), token);
  std::atomic<int> welcomed{-1};
  std::thread real = realPeer(listener.port(), token, welcomed);
  ConnectionOptions options;
  options.handshakeTimeoutMs = 20000;
  options.helloTimeoutMs = 15000;
  std::optional<CompositorConnection> link;
  try {
    link.emplace(CompositorConnection::accept(listener, token, options));
  } catch (const Error& e) {
    ADD_FAILURE() << e.what();
  }
  if (link) {
    EXPECT_EQ(link->group().host, "real");
  }
  link.reset();  // says bye: the real peer's thread ends
  real.join();
  EXPECT_EQ(welcomed.load(), 1);
  EXPECT_LT(slow.sent(), slow.total());  // it was still trickling when the real one got in
}

TEST(HandshakeGate, ATricklerRunsOutOfItsOneHelloDeadline) {
  // Header and payload share one deadline of 1 s; at 100 ms a byte the hello would take
  // over 10 s. The gate must close the connection while it is still sending.
  const SessionToken token = SessionToken::generate();
  TcpListener listener(0);
  Trickler slow(listener.port(), token);
  std::FILE* log = std::tmpfile();
  GateOptions options;
  options.helloTimeoutMs = 1000;
  options.log = log;
  HandshakeGate gate(listener, token, Role::kCompositor, Role::kDisplay, options);
  EXPECT_FALSE(gate.next(3000).has_value());
  EXPECT_EQ(gate.pending(), 0u);
  Message message;
  EXPECT_EQ(receiveMessage(slow.socket(), message, 5000, 5000).status, ReceiveStatus::kClosed);
  EXPECT_LT(slow.sent(), slow.total());
  std::fclose(log);
}

TEST(HandshakeGate, ConnectionsOverThePerAddressLimitDisplaceTheOldest) {
  const SessionToken token = SessionToken::generate();
  TcpListener listener(0);
  std::vector<TcpSocket> idle;
  for (int i = 0; i < 10; ++i)
    idle.push_back(TcpSocket::connect("127.0.0.1", listener.port(), 5000));
  std::atomic<int> welcomed{-1};
  std::thread real = realPeer(listener.port(), token, welcomed);
  std::FILE* log = std::tmpfile();
  GateOptions options;
  options.helloTimeoutMs = 15000;
  options.maxPendingPerPeer = 4;
  options.log = log;
  std::optional<GreetedPeer> peer;
  {
    HandshakeGate gate(listener, token, Role::kCompositor, Role::kDisplay, options);
    peer = gate.next(20000);
    EXPECT_LE(gate.pending(), 4u);
    // The oldest idle connections were dropped to make room: the acceptor closed them.
    for (size_t i = 0; i < 6; ++i) {
      Message message;
      EXPECT_EQ(receiveMessage(idle[i], message, 5000, 5000).status, ReceiveStatus::kClosed)
          << "idle connection " << i;
    }
  }
  ASSERT_TRUE(peer.has_value());
  EXPECT_EQ(peer->hello.host, "real");
  peer->socket.close();
  real.join();
  EXPECT_EQ(welcomed.load(), 1);
  std::fclose(log);
}

// Peak resident memory of the child running fn, and what fn returned.
struct ChildRun {
  std::string text;
  long maxRssKiB = -1;
};
ChildRun runMeasured(const std::function<std::string()>& fn) {
  const test::ChildResult child = test::runInChild(
      [&] {
        const std::string text = fn();
        struct rusage usage {};
        ::getrusage(RUSAGE_SELF, &usage);
        return std::to_string(usage.ru_maxrss) + "|" + text;
      },
      60);
  ChildRun run;
  const size_t bar = child.output.find('|');
  if (!child.exited() || bar == std::string::npos) {
    run.text = "the child died: " + child.output;
    return run;
  }
  run.maxRssKiB = std::stol(child.output.substr(0, bar));
  run.text = child.output.substr(bar + 1);
  return run;
}

// A 12-byte header announcing a frame reply of almost 1 GiB, sent before any hello.
std::vector<uint8_t> hugeFrameReplyHeader() {
  WireWriter w;
  w.u32(kMagic);
  w.u16(kProtocolVersion);
  w.u16(static_cast<uint16_t>(MessageType::kFrameReply));
  w.u32(maxPayload(MessageType::kFrameReply));
  return w.take();
}

// The stranger's side: connects and sends the header (the connection is then queued at the
// listener); told() is what the acceptor answered.
class Stranger {
 public:
  explicit Stranger(int port) : mSocket(TcpSocket::connect("127.0.0.1", port, 5000)) {
    const std::vector<uint8_t> header = hugeFrameReplyHeader();
    mSocket.sendAll(header.data(), header.size(), 5000);
  }
  std::string told() {
    Message reply;
    const ReceiveResult r = receiveMessage(mSocket, reply, 10000, 10000);
    if (!r.ok()) return "nothing (" + r.reason + ")";
    return reply.type == MessageType::kError ? decodeError(reply.payload) : "not an error";
  }

 private:
  TcpSocket mSocket;
};

TEST(HandshakeGate, AFrameReplyHeaderBeforeHelloAllocatesNothing) {
  // Oracle: the stranger is told what was expected, the real peer still gets in, and the
  // child's peak memory stays far below the announced gigabyte (200 MB bound: the test
  // process itself needs a few tens of MB).
  const ChildRun run = runMeasured([] {
    const SessionToken token = SessionToken::generate();
    TcpListener listener(0);
    std::FILE* log = std::tmpfile();
    GateOptions options;
    options.log = log;
    HandshakeGate gate(listener, token, Role::kCompositor, Role::kDisplay, options);
    Stranger stranger(listener.port());
    const bool strangerWelcomed = gate.next(1000).has_value();
    const std::string told = stranger.told();
    std::atomic<int> welcomed{-1};
    std::thread real = realPeer(listener.port(), token, welcomed);
    std::optional<GreetedPeer> peer = gate.next(20000);
    const std::string host = peer ? peer->hello.host : "nobody";
    if (peer) peer->socket.close();
    real.join();
    std::fclose(log);
    return std::string(strangerWelcomed ? "stranger welcomed" : "") + host + "|" + told;
  });
  EXPECT_THAT(run.text, HasSubstr("real|"));
  EXPECT_THAT(run.text, HasSubstr("expected hello, got frame reply"));
  EXPECT_GT(run.maxRssKiB, 0) << run.text;
  EXPECT_LT(run.maxRssKiB, 200 * 1024) << run.text;
}

TEST(HandshakeGate, TheSingleSocketWelcomeAlsoRefusesFromTheHeader) {
  const ChildRun run = runMeasured([] {
    const SessionToken token = SessionToken::generate();
    TcpListener listener(0);
    Stranger stranger(listener.port());
    std::string error = "welcomed";
    std::optional<TcpSocket> socket = listener.accept(10000);
    if (!socket) return std::string("no connection");
    try {
      welcome(*socket, token, Role::kCompositor, Role::kDisplay, 10000);
    } catch (const Error& e) {
      error = e.what();
    }
    return error + "|" + stranger.told();
  });
  EXPECT_THAT(run.text, HasSubstr("expected hello, got frame reply"));
  EXPECT_GT(run.maxRssKiB, 0) << run.text;
  EXPECT_LT(run.maxRssKiB, 200 * 1024) << run.text;
}

TEST(HandshakeGate, TheDialerTakesOnlyAWelcomeOrAnErrorAsTheAnswer) {
  // A "compositor" that answers hello with a huge frame reply header: greet refuses it from
  // the header, naming what it expected.
  TcpListener listener(0);
  std::thread fake([&] {
    std::optional<TcpSocket> socket = listener.accept(10000);
    if (!socket) return;
    Message hello;
    receiveMessage(*socket, hello, 10000, 10000);
    const std::vector<uint8_t> header = hugeFrameReplyHeader();
    socket->sendAll(header.data(), header.size(), 5000);
    socket->waitReadable(10000);  // until the dialer gives up and closes
  });
  TcpSocket socket = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
  try {
    greet(socket, {SessionToken::generate().text(), Role::kDisplay, 0, 1, 1, "d"}, 10000);
    ADD_FAILURE() << "a frame reply was taken for a welcome";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected welcome or error, got frame reply"));
  }
  socket.close();
  fake.join();
}

}  // namespace
}  // namespace sw::net
