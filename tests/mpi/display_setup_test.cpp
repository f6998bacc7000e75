// Setup is not a missed frame (issue 13): sw-display gives every pipe a setup step before the
// first frame is due (the first request of a volume and transfer function, which its
// compositors answer only after classifying the volume), with a deadline of its own, so a
// healthy run whose setup is slow exits 0 with no stale pipe; so does one whose view turns to
// a new principal axis mid-run (that request gets the setup deadline); a frame that really
// misses the barrier is still reported stale (exit 3).
//
// The slowness is made, not hoped for: the compositor group runs in this process
// (serveGroup on a LocalGroup, no mpirun) and reaches the display through a relay that holds
// chosen frame requests for 1.5 s before passing them on, against a barrier of 0.5 s. A
// 64x48 pipe of a 32^3 sphere answers in milliseconds otherwise, a hundred times inside the
// barrier. Mid-run (a new principal axis), the group's own test seam
// (net::ServerOptions::beforeFrame) holds the frame that classifies for 1.5 s instead.
// Oracle: the exit status and the stale and setup lines. Every wait is bounded.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "compositor/local_communicator.h"
#include "core/error.h"
#include "display_process.h"
#include "net/compositor_server.h"
#include "net/framing.h"
#include "net/handshake.h"
#include "net/session_token.h"
#include "net/socket.h"

namespace sw::test {
namespace {

constexpr int kHoldMs = 1500;
constexpr int kBarrierMs = 500;

// Between the display's listener and the group: bytes from the group pass as they come;
// messages from the display pass whole, and the frame requests whose ordinals (1: the first)
// are in `held` wait kHoldMs first, as if the group took that long to answer them.
class HoldingRelay {
 public:
  HoldingRelay(net::Endpoint display, std::set<int> held)
      : mDisplay(std::move(display)), mHeld(std::move(held)), mThread([this] { run(); }) {}
  ~HoldingRelay() {
    mStop = true;
    mThread.join();
  }
  int port() const { return mListener.port(); }

 private:
  void run() {
    std::optional<net::TcpSocket> group = mListener.accept(30000);
    if (!group) return;
    net::TcpSocket display = net::TcpSocket::connect(mDisplay.host, mDisplay.port, 5000);
    std::thread up([&] { passBytes(*group, display); });
    passMessages(display, *group);
    up.join();
  }
  void passBytes(net::TcpSocket& from, net::TcpSocket& to) {
    std::vector<uint8_t> buffer(1 << 16);
    while (!mStop) {
      if (from.waitReadable(100) == net::IoStatus::kTimeout) continue;
      size_t got = 0;
      const net::IoStatus s = from.receiveAvailable(buffer.data(), buffer.size(), got);
      if (got > 0 && to.sendAll(buffer.data(), got, 10000) != net::IoStatus::kOk) break;
      if (s != net::IoStatus::kOk) break;
    }
    to.shutdown();
  }
  void passMessages(net::TcpSocket& from, net::TcpSocket& to) {
    int requests = 0;
    while (!mStop) {
      net::Message m;
      const net::ReceiveResult r = net::receiveMessage(from, m, 100, 10000);
      if (r.status == net::ReceiveStatus::kIdle) continue;
      if (!r.ok()) break;
      if (m.type == net::MessageType::kFrameRequest && mHeld.count(++requests) > 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(kHoldMs));
      if (net::sendMessage(to, m.type, m.payload, 10000) != net::IoStatus::kOk) break;
    }
    to.shutdown();
  }

  net::Endpoint mDisplay;
  std::set<int> mHeld;
  net::TcpListener mListener{0};
  std::atomic<bool> mStop{false};
  std::thread mThread;
};

struct DisplayRun {
  int exitStatus = -1;  // -1: did not exit within its bound
  std::string output;   // stdout and stderr
};

// sw-display on the mono desktop, 4 frames of the fixed view (or `frames` of `path`); its
// group in this process behind the relay, with `beforeFrame` as its test seam
// (net::ServerOptions::beforeFrame).
DisplayRun runDisplayWithHeldRequests(
    const std::set<int>& held, int frames = 4, const std::string& path = "fixed",
    std::function<void(const std::vector<int>& newAxes)> beforeFrame = {}) {
  DisplayProcess display(
      {"--config", std::string(SW_SOURCE_DIR) + "/config/desktop-mono.toml", "--volume",
       "synthetic:sphere:32x32x32", "--warp", "cpu", "--frames", std::to_string(frames), "--path",
       path, "--pipe-size", "64x48", "--sync-timeout-ms", std::to_string(kBarrierMs)},
      false, true);
  DisplayRun run;
  if (!display.readUntil("sw-compositor --connect", 30000)) {
    run.output = display.output();
    return run;
  }
  const std::string tokenFile = between(display.output(), "the token is in ", "):");
  const net::Endpoint endpoint =
      net::parseEndpoint(between(display.output(), "--connect ", "\n"), "printed endpoint");
  const net::SessionToken token = net::SessionToken::fromFile(tokenFile);
  int served = -1;
  {
    HoldingRelay relay(endpoint, held);
    compositor::LocalGroup group(1);
    std::thread root([&] {
      try {
        net::TcpSocket socket = net::TcpSocket::connect("127.0.0.1", relay.port(), 5000);
        net::greet(socket, {token.text(), net::Role::kCompositor, 0, 1, 1, "test"}, 10000);
        std::FILE* log = std::tmpfile();
        net::ServerOptions options;
        options.log = log;
        options.beforeFrame = beforeFrame;
        served = net::serveGroup(group.rank(0), &socket, options);
        std::fclose(log);
      } catch (const Error& e) {
        std::fprintf(stderr, "group: %s\n", e.what());
      }
    });
    display.readToEnd(60000);
    root.join();
  }
  const std::optional<int> status = display.wait(10000);
  if (status && WIFEXITED(*status)) run.exitStatus = WEXITSTATUS(*status);
  run.output = display.output() + "\n(group returned " + std::to_string(served) + ")";
  return run;
}

TEST(DisplaySetup, ASlowFirstRequestIsSetupNotAStaleFrame) {
  const DisplayRun run = runDisplayWithHeldRequests({1});
  EXPECT_EQ(run.exitStatus, 0) << run.output;
  EXPECT_EQ(run.output.find(" stale: "), std::string::npos) << run.output;  // a stale pipe's line
  EXPECT_NE(run.output.find(" 0 pipe-frames stale or lost"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("setup (classification, first warp) in"), std::string::npos)
      << run.output;
}

TEST(DisplaySetup, AFrameThatMissesTheBarrierIsStillStale) {
  // The third request: the second frame once setup has had the first.
  const DisplayRun run = runDisplayWithHeldRequests({3});
  EXPECT_EQ(run.exitStatus, 3) << run.output;
  EXPECT_NE(run.output.find("stale: missed the barrier (" + std::to_string(kBarrierMs) + " ms)"),
            std::string::npos)
      << run.output;
}

TEST(DisplaySetup, ANewPrincipalAxisMidRunIsSetupNotAStaleFrame) {
  // The rotation path turns the volume 2 degrees a frame: partway through (frame 16 with the
  // mono desktop's eye) the principal axis changes from z to x, and that frame's request
  // makes the group classify x; no other request after the warm-up classifies anything.
  // The group's seam holds every classification after the first request's (warm-up) for
  // kHoldMs, three barriers: with the old display the crossing frame is stale and the run
  // exits 3. Now the display knows beforehand that the request is on a new axis (it plans
  // the view as the group will), gives it the setup deadline and holds the frame for it.
  std::atomic<int> requests{0}, classifications{0};
  const DisplayRun run =
      runDisplayWithHeldRequests({}, 30, "rotation", [&](const std::vector<int>& newAxes) {
        if (++requests == 1 || newAxes.empty()) return;
        ++classifications;
        std::this_thread::sleep_for(std::chrono::milliseconds(kHoldMs));
      });
  EXPECT_EQ(run.exitStatus, 0) << run.output;
  EXPECT_EQ(classifications.load(), 1) << run.output;
  EXPECT_EQ(run.output.find(" stale: "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(" 0 pipe-frames stale or lost"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("setup: classified axis x of slot 0 in "), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("setup: 1 pipe-frames classified a new principal axis"),
            std::string::npos)
      << run.output;
}

}  // namespace
}  // namespace sw::test
