// Rejoining by hand (docs/architecture.md, "Rejoining"): sw-display without --launch prints
// one command line per compositor group; the test starts each group with its line, as a user
// would, and after a few frames kills group 1 whole (SIGKILL to mpirun and its rank: its
// session, tests/egl/session_child.h), as a crash would. sw-display prints the same line again
// on stderr; the test starts the group again with it, and the pipe must come back fresh.
// Oracle: the per-frame statuses of --stats. The other pipe is fresh in every frame; the killed
// pipe is fresh until the kill, not fresh from the frame after the kill until the restart (no
// group serves it), and fresh again from some frame on to the last; the exit status is 3 (some
// pipe-frames were not fresh). The line printed after the loss is the start-up one, and its
// token file is still there. Nothing is left behind: both groups end on their own once
// sw-display has closed their connections. The frames from the restart to the first fresh
// frame are printed (not bounded: they are mpirun's start-up and the upload, at this machine's
// pace). kFrames is long enough for that: here (2 cores, ~25 ms a frame) the restart took
// about 30 frames (1000 measured under load: 31).

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "display_test_support.h"
#include "hand_started_groups.h"
#include "pipe_outage.h"
#include "session_child.h"
#include "test_support.h"

namespace sw::test::display {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 400;
constexpr int kKillAfterFrame = 4;

// A compositor group started with sw-display's line through the shell, as a user would (with
// sw-compositor on PATH, root allowed, and its own Open MPI session folder so that two mpiruns
// starting at once do not race on /tmp/ompi.HOST.UID), under `timeout` so nothing outlives a
// hung test.
std::unique_ptr<SessionChild> startGroup(const ScratchDir& scratch, const std::string& line,
                                         const std::string& tag) {
  const std::string sessionDir = scratch.file("ompi-" + tag);
  fs::create_directories(sessionDir);
  const char* path = std::getenv("PATH");
  return std::make_unique<SessionChild>(
      std::vector<std::string>{"/usr/bin/timeout", "-k", "5", "240", "/bin/sh", "-c", line},
      std::vector<std::string>{"PATH=" + fs::path(tool("sw-compositor")).parent_path().string() +
                                   ":" + (path ? path : "/usr/bin:/bin"),
                               "OMPI_ALLOW_RUN_AS_ROOT=1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1",
                               "OMPI_MCA_orte_tmpdir_base=" + sessionDir},
      scratch.file(tag + ".stdout"), scratch.file(tag + ".stderr"));
}

// "SW_SESSION_TOKEN_FILE=PATH mpirun ..." -> PATH.
std::string tokenFileOf(const std::string& line) {
  const std::string key = "SW_SESSION_TOKEN_FILE=";
  const size_t at = line.find(key) + key.size();
  return line.substr(at, line.find(' ', at) - at);
}

TEST(DisplayHandRejoin, GroupStartedAgainWithThePrintedLineBringsItsPipeBackFresh) {
  const ScratchDir scratch;
  const std::string out = scratch.file("out"), stats = scratch.file("stats.json");
  const std::string stdoutPath = scratch.file("display.stdout");
  const std::string stderrPath = scratch.file("display.stderr");
  std::vector<std::string> args = {tool("sw-display"), "--config",
                                   shippedConfig("desktop-stereo.toml")};
  for (const std::string& a :
       std::vector<std::string>{"--volume", "synthetic:engine:128x128x55", "--path", "rotation",
                                "--pipe-size", "320x180", "--frames", std::to_string(kFrames),
                                "--sync-timeout-ms", "500", "--tf", kEngineTf})
    args.push_back(a);
  for (const std::string& a : {std::string("--stats"), stats, std::string("--out"), out})
    args.push_back(a);
  SessionChild run(args, {}, stdoutPath, stderrPath);
  ASSERT_GT(run.pid(), 0) << "cannot start " << tool("sw-display");

  std::vector<std::string> lines;
  ASSERT_TRUE(waitFor(60, [&] { return (lines = startLines(readText(stdoutPath))).size() == 2; }))
      << "sw-display did not print two start lines:\n"
      << readText(stdoutPath) << readText(stderrPath);
  std::unique_ptr<SessionChild> group0 = startGroup(scratch, lines[0], "group0");
  std::unique_ptr<SessionChild> group1 = startGroup(scratch, lines[1], "group1");
  ASSERT_TRUE(
      waitFor(60, [&] { return framesDone(out, kFrames) > kKillAfterFrame || !run.running(); }));
  ASSERT_TRUE(run.running()) << readText(stdoutPath) << readText(stderrPath);

  group1->killSession();
  const int doneAtKill = framesDone(out, kFrames);
  const std::string announcement =
      "sw-display: compositor group 1 is gone; waiting for it to be started again with:\n" +
      lines[1] + "\n";
  ASSERT_TRUE(waitFor(30,
                      [&] {
                        return readText(stderrPath).find(announcement) != std::string::npos ||
                               !run.running();
                      }))
      << "no line saying how to start group 1 again:\n"
      << readText(stderrPath);
  ASSERT_TRUE(run.running()) << readText(stderrPath);
  struct stat token {};
  EXPECT_EQ(::lstat(tokenFileOf(lines[1]).c_str(), &token), 0)
      << "the printed line's token file is gone: " << tokenFileOf(lines[1]);
  const int doneAtRestart = framesDone(out, kFrames);
  group1 = startGroup(scratch, lines[1], "group1-again");

  const std::optional<int> status = run.waitUntil(Clock::now() + std::chrono::seconds(240));
  const std::string stdoutText = readText(stdoutPath), stderrText = readText(stderrPath);
  ASSERT_TRUE(status) << "sw-display did not end within 240 s\n" << stderrText;
  EXPECT_EQ(*status, 3) << stdoutText << stderrText;
  // The groups end once their connections close (bounded: the compositors' own timeout).
  for (SessionChild* g : {group0.get(), group1.get()})
    EXPECT_TRUE(g->waitUntil(Clock::now() + std::chrono::seconds(40)))
        << "a compositor group outlived sw-display";
  EXPECT_FALSE(fs::exists(tokenFileOf(lines[1]))) << "the token file outlived the run";

  const nlohmann::json perFrame = nlohmann::json::parse(readText(stats)).at("per_frame");
  ASSERT_EQ(perFrame.size(), static_cast<size_t>(kFrames));
  const std::string statuses = pipeStatusLetters(perFrame, 1, 0);
  const std::optional<PipeOutage> outage =
      theOneOutage(statuses, static_cast<size_t>(kKillAfterFrame));
  ASSERT_TRUE(outage);
  const size_t down = outage->down, back = outage->back;
  // Frames that began after the kill and ended before the restart had no group to serve them.
  for (int f = doneAtKill + 1; f < doneAtRestart; ++f)
    EXPECT_NE(statuses[static_cast<size_t>(f)], 'f') << "frame " << f << ": " << statuses;
  std::printf(
      "  killed group 1 after %d frames, started it again after %d: not fresh for frames "
      "%zu-%zu, fresh from %zu of %d (%zd frames after the restart)\n",
      doneAtKill, doneAtRestart, down, back - 1, back, kFrames,
      static_cast<ssize_t>(back) - doneAtRestart);
}

}  // namespace
}  // namespace sw::test::display
