// Multi-host runs without a cluster (docs/multi-host.md): sw-display on host a of a lab of
// network namespaces (tests/netns/netns_lab.h), its compositor groups started with the lines it
// prints, through mpirun on a whose ranks run on hosts b and c (Open MPI's rsh agent enters
// their namespaces), every byte between display and compositors, and between the ranks of a
// group, crossing veth links shaped with tc (a token bucket: rates) and, with added latency,
// netem or where the kernel lacks sch_netem (this machine's) sw-netns's delay line.
// Where `ip netns add` fails (not root, no CAP_NET_ADMIN, a container without it) every test
// skips with the reason.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "display_test_support.h"
#include "hand_started_groups.h"
#include "netns_lab.h"
#include "session_child.h"
#include "test_support.h"

namespace sw::test::netns {
namespace {

namespace fs = std::filesystem;
using display::framesDone;
using display::readText;
using display::startLines;
using display::waitFor;
using Clock = std::chrono::steady_clock;

// World rank -> network namespace inode of the sw-compositor processes of a session.
std::map<std::string, ino_t> rankNamespaces(const SessionChild& group) {
  std::map<std::string, ino_t> found;
  for (pid_t p : group.sessionProcesses()) {
    const std::string proc = "/proc/" + std::to_string(p);
    if (readText(proc + "/comm") != "sw-compositor\n") continue;
    std::ifstream environment(proc + "/environ");
    std::string rank;
    for (std::string v; std::getline(environment, v, '\0');)
      if (v.rfind("OMPI_COMM_WORLD_RANK=", 0) == 0) rank = v.substr(21);
    // A rank caught just after its exec may not show its environment yet: not counted, so
    // the caller polls again rather than take it for a third, unnamed rank.
    if (rank.empty()) continue;
    struct stat st {};
    if (::stat((proc + "/ns/net").c_str(), &st) == 0) found[rank] = st.st_ino;
  }
  return found;
}

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!mLab.made())
      GTEST_SKIP() << "network namespaces are not available here (ip netns add needs root: "
                      "CAP_NET_ADMIN and CAP_SYS_ADMIN): "
                   << mLab.why();
  }

  // sw-display on host a listening on the display's address, with `flags`; waits for its
  // `groups` start lines.
  std::unique_ptr<SessionChild> startDisplay(const std::vector<std::string>& flags, size_t groups,
                                             std::vector<std::string>& lines) {
    std::vector<std::string> argv = {display::tool("sw-display"), "--listen-address",
                                     kDisplayAddress, "--warp", "cpu"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    auto run = std::make_unique<SessionChild>(mLab.on('a', argv, 120), std::vector<std::string>{},
                                              mScratch.file("display.stdout"),
                                              mScratch.file("display.stderr"));
    EXPECT_TRUE(waitFor(60, [&] {
      return (lines = startLines(readText(mScratch.file("display.stdout")))).size() == groups ||
             !run->running();
    }));
    EXPECT_EQ(lines.size(), groups) << displayOutput();
    return run;
  }
  std::string displayOutput() const {
    return readText(mScratch.file("display.stdout")) + readText(mScratch.file("display.stderr"));
  }

  void rendersAsOnOneHost();

  Lab mLab;
  ScratchDir mScratch;
};

// Distributed equals serial across hosts: one compositor group of two ranks, rank 0 on b and
// rank 1 on c (their MPI messages cross both links and a's routing), across the links as the
// test shaped them, renders every frame bit for bit as the same group on one host over
// loopback (sw-display --launch local here). Oracle: the 8-bit pipe
// images (float32 pixels on the wire: lossless; docs/architecture.md, "Distributed equals
// serial"), and the ranks' namespaces read from /proc while the group runs.
void MultiHost::rendersAsOnOneHost() {
  constexpr int kFrames = 6;
  const std::vector<std::string> common = {"--config",
                                           display::shippedConfig("desktop-mono.toml"),
                                           "--volume",
                                           "synthetic:engine:64x64x28",
                                           "--tf",
                                           display::kEngineTf,
                                           "--path",
                                           "rotation",
                                           "--pipe-size",
                                           "160x90",
                                           "--frames",
                                           std::to_string(kFrames),
                                           "--ranks-per-pipe",
                                           "2",
                                           "--png-alpha"};
  std::vector<std::string> flags = common;
  flags.insert(flags.end(), {"--out", mScratch.file("hosts")});
  std::vector<std::string> lines;
  std::unique_ptr<SessionChild> run = startDisplay(flags, 1, lines);
  ASSERT_EQ(lines.size(), 1u);
  std::unique_ptr<SessionChild> group =
      startGroupOn(mLab, mScratch, lines[0], {hostAddress('b'), hostAddress('c')}, "group0");
  std::map<std::string, ino_t> ranks;
  ASSERT_TRUE(waitFor(60, [&] {
    return (ranks = rankNamespaces(*group)).size() == 2 || !group->running();
  })) << readText(mScratch.file("group0.stderr"));
  EXPECT_EQ(ranks["0"], mLab.namespaceInode('b')) << "rank 0 is not on host b";
  EXPECT_EQ(ranks["1"], mLab.namespaceInode('c')) << "rank 1 is not on host c";
  const std::optional<int> status = run->waitUntil(Clock::now() + std::chrono::seconds(60));
  ASSERT_TRUE(status) << "sw-display did not end within 60 s\n" << displayOutput();
  ASSERT_EQ(*status, 0) << displayOutput() << readText(mScratch.file("group0.stderr"));
  EXPECT_TRUE(group->waitUntil(Clock::now() + std::chrono::seconds(40)))
      << "the group outlived sw-display";

  std::vector<std::string> local = common;
  local.insert(local.end(),
               {"--launch", "local", "--warp", "cpu", "--out", mScratch.file("local")});
  std::string args;
  for (const std::string& a : local) args += " '" + a + "'";
  const display::ToolRun reference =
      display::runTool(mScratch, "local", display::tool("sw-display"), args, 120);
  ASSERT_EQ(reference.status, 0) << display::describe(reference);

  char frame[32];
  for (int f = 0; f < kFrames; ++f) {
    std::snprintf(frame, sizeof frame, "/f%04d/", f);
    for (const fs::directory_entry& e : fs::directory_iterator(mScratch.file("local") + frame)) {
      const std::string name = e.path().filename().string();
      const std::string across = mScratch.file("hosts") + frame + name;
      ASSERT_TRUE(fs::exists(across)) << across;
      EXPECT_TRUE(display::readPng8(across) == display::readPng8(e.path().string()))
          << "frame " << f << " " << name << " differs across hosts";
    }
  }
}

// Links at 1 Gbit/s (a token bucket each way), no added latency.
TEST_F(MultiHost, GroupSpreadOverTwoHostsRendersAsOnOneHost) {
  for (char link : {'b', 'c'}) ASSERT_EQ(mLab.shape(link, "1gbit").status, 0);
  rendersAsOnOneHost();
}

// The same across links with 5 ms added each way (through the delay line where the kernel has
// no sch_netem): the group's messages and the display's requests and replies now wait on round
// trips of 10 ms (b or c to a) and 20 ms (b to c), and the frames still come out bit for bit.
// That the delay is really there is checked first (ping's smallest round trip b -> a is at
// least 2 x 5 ms: a lower bound the delay line guarantees), so a bypassed line fails the test.
TEST_F(MultiHost, GroupAcrossLinksWith5msAddedRendersAsOnOneHost) {
  for (char link : {'b', 'c'}) ASSERT_EQ(mLab.shape(link, "1gbit", "5ms").status, 0);
  ASSERT_GE(mLab.pingMinMs('b', kDisplayAddress), 10.0) << "the 5 ms each way are not on link b";
  rendersAsOnOneHost();
}

// A link taken down mid-run: the stereo desktop's two groups on two hosts (group 0 on b, group
// 1 on c; links at 100 Mbit/s); after a few frames the test takes link c down
// for kDownMs and brings it back. Oracle: the per-frame statuses of --stats. Pipe 0 (its link
// untouched) is fresh in every frame; pipe 1 is fresh until the link goes down, never fresh in
// a frame that began after the link went down and ended before it came back, never lost (TCP
// holds the connection; --restart-groups 0, so a lost pipe could not come back), and fresh
// again from some frame on to the last. kFrames is long enough for the down time and TCP's
// retransmission after it (its back-off after 1 s of loss: up to about 1 s more): here (2
// cores, ~20 ms a frame under load) the pipe was fresh again 15 frames after the link came
// back, of kFrames; the run takes some 13 s.
TEST_F(MultiHost, ALinkDownTurnsOnlyItsPipeStaleAndItComesBackWithTheLink) {
  constexpr int kFrames = 600;
  constexpr int kDownAfterFrame = 5;
  constexpr int kDownMs = 1000;
  for (char link : {'b', 'c'}) ASSERT_EQ(mLab.shape(link, "100mbit").status, 0);
  const std::string out = mScratch.file("out"), stats = mScratch.file("stats.json");
  std::vector<std::string> lines;
  std::unique_ptr<SessionChild> run = startDisplay({"--config",
                                                    display::shippedConfig("desktop-stereo.toml"),
                                                    "--volume",
                                                    "synthetic:engine:64x64x28",
                                                    "--tf",
                                                    display::kEngineTf,
                                                    "--path",
                                                    "rotation",
                                                    "--pipe-size",
                                                    "160x90",
                                                    "--frames",
                                                    std::to_string(kFrames),
                                                    "--sync-timeout-ms",
                                                    "300",
                                                    "--restart-groups",
                                                    "0",
                                                    "--stats",
                                                    stats,
                                                    "--out",
                                                    out},
                                                   2, lines);
  ASSERT_EQ(lines.size(), 2u);
  std::unique_ptr<SessionChild> group0 =
      startGroupOn(mLab, mScratch, lines[0], {hostAddress('b')}, "group0");
  std::unique_ptr<SessionChild> group1 =
      startGroupOn(mLab, mScratch, lines[1], {hostAddress('c')}, "group1");
  ASSERT_TRUE(
      waitFor(60, [&] { return framesDone(out, kFrames) > kDownAfterFrame || !run->running(); }));
  ASSERT_TRUE(run->running()) << displayOutput();

  ASSERT_EQ(mLab.setLink('c', false).status, 0);
  const int doneAtDown = framesDone(out, kFrames);
  std::this_thread::sleep_for(std::chrono::milliseconds(kDownMs));
  const int doneAtUp = framesDone(out, kFrames);
  ASSERT_EQ(mLab.setLink('c', true).status, 0);

  const std::optional<int> status = run->waitUntil(Clock::now() + std::chrono::seconds(90));
  ASSERT_TRUE(status) << "sw-display did not end within 90 s\n" << displayOutput();
  EXPECT_EQ(*status, 3) << displayOutput();
  for (SessionChild* g : {group0.get(), group1.get()})
    EXPECT_TRUE(g->waitUntil(Clock::now() + std::chrono::seconds(40)))
        << "a compositor group outlived sw-display";

  const nlohmann::json perFrame = nlohmann::json::parse(readText(stats)).at("per_frame");
  ASSERT_EQ(perFrame.size(), static_cast<size_t>(kFrames));
  std::string statuses;  // pipe 1's, one letter a frame
  for (size_t f = 0; f < perFrame.size(); ++f) {
    const nlohmann::json& pipes = perFrame[f].at("pipes");
    EXPECT_EQ(pipes.at(0).at("status"), "fresh") << "frame " << f;
    statuses += pipes.at(1).at("status").get<std::string>()[0];
  }
  EXPECT_EQ(statuses.find('l'), std::string::npos) << "pipe 1 was lost: " << statuses;
  const size_t down = statuses.find_first_not_of('f');
  ASSERT_NE(down, std::string::npos) << "pipe 1 was fresh throughout: " << statuses;
  EXPECT_GE(down, static_cast<size_t>(kDownAfterFrame)) << statuses;
  for (int f = doneAtDown + 1; f < doneAtUp; ++f)
    EXPECT_NE(statuses[static_cast<size_t>(f)], 'f') << "frame " << f << ": " << statuses;
  const size_t back = statuses.find('f', down);
  ASSERT_NE(back, std::string::npos) << "pipe 1 never came back: " << statuses;
  EXPECT_EQ(statuses.find_first_not_of('f', back), std::string::npos)
      << "pipe 1 failed again after it came back: " << statuses;
  std::printf(
      "  link c down after %d frames, up after %d: pipe 1 not fresh for frames %zu-%zu, fresh "
      "from %zu of %d (%zd frames after the link came back)\n",
      doneAtDown, doneAtUp, down, back - 1, back, kFrames, static_cast<ssize_t>(back) - doneAtUp);
}

}  // namespace
}  // namespace sw::test::netns
