// The live tracker receiver on loopback: a sender thread replays DTrack 6d datagrams (and
// udp-lines, and bad ones) to a receiver bound to 127.0.0.1 port 0. Oracle: the configured
// tracker-to-room transform applied by hand: the tracker is Z-up (room = Rx(-90 deg)
// tracker, so tracker (x, y, z) is room (x, z, -y)) with its origin at room (1, 0, 2) m, and
// the body turned by a about the tracker's z, so the head's x axis is room (cos a, 0, -sin a)
// and its z axis room +y. Tolerance 1e-9 m: the datagrams print millimetres with 6 decimals.
// Every wait has a timeout (5 s); the sender repeats each datagram until the receiver has it,
// so lost loopback datagrams cannot fail the test.

#include "stereo/tracker_receiver.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "core/error.h"

namespace sw::stereo {
namespace {

constexpr int kWaitMs = 5000;

TrackerSettings zUpTracker() {
  TrackerSettings s;
  s.port = 0;
  s.body = 2;
  s.roomFromTrackerTranslation = glm::dvec3(1.0, 0.0, 2.0);
  const double h = std::sqrt(0.5);
  s.roomFromTrackerRotation = glm::dquat(h, -h, 0.0, 0.0);
  return s;
}

// fr N and a 6d record with an unwanted body 0 and body 2 at (x, y, z) mm turned by a.
std::string sixD(uint64_t frame, glm::dvec3 mm, double a, double quality = 1.0) {
  char text[512];
  const double c = std::cos(a), s = std::sin(a);
  std::snprintf(text, sizeof text,
                "fr %llu\r\n6d 2 [0 1.000][9 9 9 0 0 0][1 0 0 0 1 0 0 0 1] [2 %.3f][%.6f %.6f "
                "%.6f 0 0 0][%.9f %.9f 0 %.9f %.9f 0 0 0 1]\r\n",
                static_cast<unsigned long long>(frame), quality, mm.x, mm.y, mm.z, c, s, -s, c);
  return text;
}

class Sender {
 public:
  explicit Sender(int port) : mFd(socket(AF_INET, SOCK_DGRAM, 0)) {
    mTo.sin_family = AF_INET;
    mTo.sin_port = htons(static_cast<uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &mTo.sin_addr);
  }
  ~Sender() { close(mFd); }
  void send(const std::string& datagram) const {
    sendto(mFd, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&mTo),
           sizeof mTo);
  }

 private:
  int mFd;
  sockaddr_in mTo{};
};

// Sends `datagram` every 2 ms from a thread until `done` says the receiver has what it needs
// or 5 s pass; returns done's last answer.
template <class Done>
bool sendUntil(const TrackerReceiver& receiver, const std::string& datagram, Done done) {
  std::atomic<bool> stop{false};
  std::thread sender([&] {
    const Sender s(receiver.port());
    while (!stop) {
      s.send(datagram);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(kWaitMs);
  bool ok = false;
  while (!(ok = done()) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  stop = true;
  sender.join();
  return ok;
}

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tolerance) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tolerance) << "component " << i;
}

TEST(TrackerReceiver, LatchesTheConfiguredBodyInTheRoomFrame) {
  const TrackerReceiver receiver(zUpTracker());
  ASSERT_GT(receiver.port(), 0);
  const double a = 0.3;
  const struct {
    uint64_t frame;
    glm::dvec3 mm;
  } path[] = {{10, {100, 200, 300}}, {11, {-50, 0, 1700}}, {12, {0, -400, 1650.5}}};
  for (const auto& p : path) {
    ASSERT_TRUE(sendUntil(receiver, sixD(p.frame, p.mm, a), [&] {
      const auto s = receiver.newest();
      return s && s->frameCounter == p.frame;
    }));
    const std::optional<LiveSample> s = receiver.waitForCounter(p.frame, kWaitMs);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->untrackedReason.empty()) << s->untrackedReason;
    const glm::dvec3 expected(1.0 + p.mm.x / 1000, p.mm.z / 1000, 2.0 - p.mm.y / 1000);
    expectNear(s->head.positionRoom, expected, 1e-9);
    expectNear(s->head.roomFromHead * glm::dvec3(1, 0, 0), glm::dvec3(std::cos(a), 0, -std::sin(a)),
               1e-9);
    expectNear(s->head.roomFromHead * glm::dvec3(0, 0, 1), glm::dvec3(0, 1, 0), 1e-9);
  }
  EXPECT_EQ(receiver.bad().count, 0);
}

TEST(TrackerReceiver, HoldsWhenTheBodyIsUntrackedAndRecovers) {
  const TrackerReceiver receiver(zUpTracker());
  HeadLatch latch(HeadPose{}, 60000);
  ASSERT_TRUE(sendUntil(receiver, sixD(1, {100, 0, 0}, 0.0),
                        [&] { return receiver.newest().has_value(); }));
  LatchedHead h = latch.latch(receiver.newest(), TrackerClock::now());
  EXPECT_FALSE(h.held);
  expectNear(h.head.positionRoom, glm::dvec3(1.1, 0, 2), 1e-9);

  ASSERT_TRUE(sendUntil(receiver, sixD(2, {500, 0, 0}, 0.0, -1.0), [&] {
    const auto s = receiver.newest();
    return s && s->frameCounter == 2u;
  }));
  h = latch.latch(receiver.newest(), TrackerClock::now());
  EXPECT_TRUE(h.held);
  expectNear(h.head.positionRoom, glm::dvec3(1.1, 0, 2), 1e-9);
  EXPECT_NE(h.note.find("body 2 is not tracked (quality below 0)"), std::string::npos) << h.note;

  ASSERT_TRUE(sendUntil(receiver, "fr 3\n6d 0\n", [&] {
    const auto s = receiver.newest();
    return s && s->frameCounter == 3u;
  }));
  h = latch.latch(receiver.newest(), TrackerClock::now());
  EXPECT_TRUE(h.held);
  EXPECT_NE(h.note.find("body 2 is not in the datagram"), std::string::npos) << h.note;

  ASSERT_TRUE(sendUntil(receiver, sixD(4, {200, 0, 0}, 0.0), [&] {
    const auto s = receiver.newest();
    return s && s->frameCounter == 4u;
  }));
  h = latch.latch(receiver.newest(), TrackerClock::now());
  EXPECT_FALSE(h.held);
  expectNear(h.head.positionRoom, glm::dvec3(1.2, 0, 2), 1e-9);
  EXPECT_NE(h.note.find("recovered after 2 held frames"), std::string::npos) << h.note;
}

TEST(TrackerReceiver, CountsBadDatagramsAndGoesOn) {
  const TrackerReceiver receiver(zUpTracker());
  ASSERT_TRUE(sendUntil(receiver, "6d 1 [2 1][nan 0 0 0 0 0][1 0 0 0 1 0 0 0 1]",
                        [&] { return receiver.bad().count > 0; }));
  EXPECT_NE(receiver.bad().latest.find("position: 'nan' is not finite"), std::string::npos)
      << receiver.bad().latest;
  ASSERT_TRUE(sendUntil(receiver, "head 0 0 0 0 1 0 0 0\n", [&] {
    return receiver.bad().latest.find("no 6d record") != std::string::npos;
  })) << receiver.bad().latest;
  const std::string huge(kMaxTrackerDatagramBytes + 1, ' ');
  const int64_t before = receiver.bad().count;
  ASSERT_TRUE(sendUntil(receiver, huge, [&] {
    return receiver.bad().latest.find("bytes (at most 32768 are read)") != std::string::npos;
  })) << receiver.bad().latest;
  EXPECT_GT(receiver.bad().count, before);
  // Tracking goes on.
  ASSERT_TRUE(sendUntil(receiver, sixD(7, {0, 0, 0}, 0.0), [&] {
    const auto s = receiver.newest();
    return s && s->frameCounter == 7u;
  }));
}

TEST(TrackerReceiver, ReadsUdpLinesInTheirUnits) {
  TrackerSettings settings = zUpTracker();
  settings.source = TrackerSource::kUdpLines;
  settings.metresPerUnit = 0.01;  // centimetres
  const TrackerReceiver receiver(settings);
  ASSERT_TRUE(sendUntil(receiver, "head 1.5 10 20 30 1 0 0 0\n",
                        [&] { return receiver.newest().has_value(); }));
  const LiveSample s = *receiver.newest();
  expectNear(s.head.positionRoom, glm::dvec3(1.1, 0.3, 1.8), 1e-12);
  EXPECT_FALSE(s.frameCounter);
}

TEST(TrackerReceiver, WaitingForAFrameThatNeverComesTimesOut) {
  const TrackerReceiver receiver(zUpTracker());
  EXPECT_FALSE(receiver.waitForCounter(5, 20));
}

TEST(TrackerReceiver, ABadAddressOrABusyPortIsOneError) {
  TrackerSettings settings = zUpTracker();
  settings.bindAddress = "localhost";
  EXPECT_THROW(TrackerReceiver bad(settings), Error);
  const TrackerReceiver first(zUpTracker());
  settings = zUpTracker();
  settings.port = first.port();
  try {
    const TrackerReceiver second(settings);
    FAIL() << "bound a port in use";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bind: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sw::stereo
