// sw-display with a live DTrack tracker: a sender thread on loopback replays a recorded head
// path as DTrack `fr` + `6d` datagrams, and every frame's pipes must see the eyes where that
// path puts them. The run is made independent of timing by lockstep (config/README.md): the
// display latches frame f only once a datagram with frame counter >= f has come, and the
// sender moves on to sample f only once frame f - 1's folder exists under --out, so frame f
// shows exactly sample f however fast either side runs. Oracle: the tracker-to-room transform
// applied by hand: the tracker is Z-up (room = Rx(-90 deg) tracker, tracker (x, y, z) is room
// (x, z, -y)) with its origin at room (0, 0, 0.6) m; the body turns by a about the tracker's z
// (the room's up), so its x axis, along which the eyes sit at -+iod/2, is room
// (cos a, 0, -sin a). Tolerance 1e-6 m: the datagrams print millimetres with 4 decimals.
// The display runs under `timeout`; the sender stops when it returns.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/vec3.hpp>
#include <thread>

#include "display_test_support.h"

namespace sw::test::display {
namespace {

namespace fs = std::filesystem;

// The recorded path: millimetres in the tracker's frame and a turn about its z axis.
struct TrackedSample {
  double x, y, z, turnRad;
};
constexpr TrackedSample kPath[] = {{-60, 0, 0, 0.0},
                                   {-30, -40, 10, 0.05},
                                   {0, -80, 20, 0.10},
                                   {30, -120, 30, 0.15},
                                   {60, -160, 40, 0.20}};
constexpr int kFrames = 5;
constexpr double kIod = 0.064;

// The stereo desktop (config/desktop-stereo.toml) with tiny pipes and a DTrack tracker.
std::string trackedConfig(int port, bool lockstep) {
  return R"(units = "m"
[observer]
position = [0.0, 0.0, 0.6]
iod = 0.064
[volume]
centre = [0.0, 0.0, -0.15]
size = 0.25
[[screen]]
name = "monitor"
centre = [0.0, 0.0, 0.0]
size = [0.6, 0.34]
[[pipe]]
name = "monitor-left"
screen = "monitor"
eye = "left"
size = [64, 36]
group = 0
[[pipe]]
name = "monitor-right"
screen = "monitor"
eye = "right"
size = [64, 36]
group = 1
[tracker]
source = "dtrack"
port = )" +
         std::to_string(port) +
         R"(
body = 1
lockstep = )" +
         std::string(lockstep ? "true" : "false") +
         R"(
lost_after_ms = )" +
         std::string(lockstep ? "60000" : "100") +
         R"(
room_from_tracker_translation = [0.0, 0.0, 0.6]
room_from_tracker_rotation = [0.7071067811865476, -0.7071067811865476, 0.0, 0.0]
)";
}

// A UDP port that was free a moment ago (bound to port 0, read, closed).
int freeUdpPort() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  socklen_t length = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length);
  close(fd);
  return ntohs(a.sin_port);
}

// Sample k as DTrack sends it: frame counter k, an unrelated body 0, and body 1.
std::string datagramOf(int k) {
  const TrackedSample& s = kPath[k];
  const double c = std::cos(s.turnRad), n = std::sin(s.turnRad);
  char text[512];
  std::snprintf(text, sizeof text,
                "fr %d\r\nts 100.0\r\n6d 2 [0 1.000][1 2 3 0 0 0][1 0 0 0 1 0 0 0 1] [1 0.900]"
                "[%.4f %.4f %.4f][%.9f %.9f 0 %.9f %.9f 0 0 0 1]\r\n",
                k, s.x, s.y, s.z, c, n, -n, c);
  return text;
}

// Sends the sample of the first frame not yet written under `out`, every 2 ms, until stop.
void replay(int port, const std::string& out, const std::atomic<bool>& stop) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  int done = 0;
  while (!stop) {
    char folder[32];
    std::snprintf(folder, sizeof folder, "/f%04d", done);
    if (done < kFrames && fs::exists(out + folder)) ++done;
    const std::string d = datagramOf(std::min(done, kFrames - 1));
    sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  close(fd);
}

glm::dvec3 expectedEye(int k, double side) {
  const TrackedSample& s = kPath[k];
  const glm::dvec3 head(s.x / 1000, s.z / 1000, 0.6 - s.y / 1000);
  return head + side * (kIod / 2) * glm::dvec3(std::cos(s.turnRad), 0, -std::sin(s.turnRad));
}

glm::dvec3 vec3Of(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

ToolRun runTracked(const ScratchDir& scratch, const std::string& tag, int port, bool lockstep,
                   int frames) {
  const std::string config = scratch.file(tag + ".toml");
  writeText(config, trackedConfig(port, lockstep));
  return runTool(scratch, tag, tool("sw-display"),
                 "--config '" + config + "' --volume " + kEngineVolume +
                     " --launch local --warp cpu --frames " + std::to_string(frames) + " --out '" +
                     scratch.file(tag + "-out") + "' --stats '" + scratch.file(tag + ".json") + "'",
                 120);
}

TEST(DisplayTracker, LiveDTrackMovesEveryPipesEyesAsThePathSays) {
  const ScratchDir scratch;
  const int port = freeUdpPort();
  std::atomic<bool> stop{false};
  std::thread sender(replay, port, scratch.file("live-out"), std::cref(stop));
  const ToolRun run = runTracked(scratch, "live", port, true, kFrames);
  stop = true;
  sender.join();
  ASSERT_EQ(run.status, 0) << describe(run);
  const nlohmann::json stats = nlohmann::json::parse(readText(scratch.file("live.json")));
  EXPECT_EQ(stats.at("tracker").at("bad_datagrams"), 0);
  EXPECT_EQ(stats.at("tracker").at("held_pose_frames"), 0);
  const nlohmann::json& frames = stats.at("per_frame");
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
  for (int f = 0; f < kFrames; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const nlohmann::json& frame = frames.at(f);
    EXPECT_FALSE(frame.at("head").at("held").get<bool>());
    EXPECT_EQ(frame.at("head").at("tracker_frame"), f);
    const nlohmann::json& pipes = frame.at("pipes");
    ASSERT_EQ(pipes.size(), 2u);
    for (size_t p = 0; p < 2; ++p) {
      const glm::dvec3 eye = vec3Of(pipes.at(p).at("eye_room"));
      const glm::dvec3 expected = expectedEye(f, p == 0 ? -1.0 : 1.0);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(eye[i], expected[i], 1e-6) << pipes.at(p).at("pipe") << " component " << i;
    }
  }
  EXPECT_NE(run.out.find("0 of 5 frames held the last pose"), std::string::npos) << run.out;
}

// No sender at all: every frame holds the configured observer's pose and says so.
TEST(DisplayTracker, WithoutSamplesEveryFrameHoldsTheConfiguredPose) {
  const ScratchDir scratch;
  const int port = freeUdpPort();
  const ToolRun run = runTracked(scratch, "silent", port, false, 2);
  ASSERT_EQ(run.status, 0) << describe(run);
  const nlohmann::json stats = nlohmann::json::parse(readText(scratch.file("silent.json")));
  EXPECT_EQ(stats.at("tracker").at("held_pose_frames"), 2);
  for (const nlohmann::json& frame : stats.at("per_frame")) {
    EXPECT_TRUE(frame.at("head").at("held").get<bool>());
    EXPECT_NE(frame.at("head").at("note").get<std::string>().find("no tracker sample yet"),
              std::string::npos)
        << frame.at("head");
    // The configured observer at (0, 0, 0.6), eyes -+32 mm along x.
    const glm::dvec3 left = vec3Of(frame.at("pipes").at(0).at("eye_room"));
    EXPECT_NEAR(left.x, -kIod / 2, 1e-12);
    EXPECT_NEAR(left.z, 0.6, 1e-12);
  }
  // Said once when holding starts, not every frame.
  EXPECT_NE(run.err.find("frame 0: tracking lost: no tracker sample yet"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("frame 1: tracking lost"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("2 of 2 frames held the last pose"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace sw::test::display
