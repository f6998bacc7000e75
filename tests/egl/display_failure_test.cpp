// A compositor group dies in the middle of a run: sw-display on the stereo desktop (two pipes,
// each its own compositor group, i.e. its own mpirun job) renders the rotation path; after a
// few frames the test kills group 1's sw-compositor processes with SIGKILL, as a crash would:
// with one rank per pipe, the group's only rank (its socket closes: the pipe is lost at once);
// with two, only rank 1, which holds no socket (the root blocks in the job's collectives until
// mpirun ends the whole job, so the pipe misses the barrier and is stale until then).
// What must happen (src/pipes/frame_sync.h, tools/sw-display/main.cpp):
//  - the other pipe is fresh in every frame, before and after the kill: the failure is
//    contained to the group (Open MPI ends only the job that lost a process);
//  - with --restart-groups 0 (no restart; the second test below restarts it), the killed
//    pipe is fresh until the kill and, from some frame on, stale or lost, and lost
//    at the end; once lost it stays lost, and it keeps showing its last fresh frame;
//  - the run goes on and ends on its own within a bound, with exit status 3 (a pipe-frame was
//    stale or lost) and a line on stderr per such pipe-frame naming the pipe;
//  - no process is left behind: every process the run had started (both mpirun jobs and their
//    sw-compositor ranks) is gone when sw-display has exited.
// The bound: after the kill, one frame may wait for the dead pipe for the barrier's timeout
// (--sync-timeout-ms 500) and the pipe is then lost, so the rest of the frames go at the
// unharmed pipe's pace: the bound is 500 ms + 3 x the pre-kill time per frame x the frames
// left + 10 s for the jobs to end (mpirun notices its dead rank; the other job ends when its
// pipe closes). The time it took is printed. Measured here (2 cores, ~25 ms a frame): 1 rank,
// lost from the first frame after the kill, the run ending 2.3-2.6 s after the kill (115
// frames left, bound ~20 s); 2 ranks, 21 stale frames (the first waits out the barrier) and
// then lost, the run ending 3.0 s after the kill.
//
// Finding group 1: sw-display starts one `mpirun ... sw-compositor --connect ENDPOINTS` per
// group with its output in OUT/compositors-group<g>.log, so group 1's mpirun is the process
// under sw-display whose stdout (/proc/PID/fd/1) is that log; its sw-compositor children are
// what is killed (the rank read from Open MPI's OMPI_COMM_WORLD_RANK in /proc/PID/environ,
// as net::MpiJob::rankPid does). Frames are counted by the folders OUT/f%04d that sw-display
// creates after each frame's barrier.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "display_test_support.h"
#include "pipe_outage.h"
#include "test_support.h"

extern char** environ;

namespace sw::test::display {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kFrames = 120;
constexpr int kKillAfterFrame = 4;  // kill once frame 4's folder exists
constexpr int kSyncTimeoutMs = 500;

struct ProcessInfo {
  pid_t pid = 0;
  pid_t parent = 0;
  char state = '?';
  unsigned long long start = 0;  // clock ticks after boot: with the pid, names one process
  std::string comm;
};

std::optional<ProcessInfo> processInfo(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  const size_t open = line.find('('), close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return std::nullopt;
  ProcessInfo info;
  info.pid = pid;
  info.comm = line.substr(open + 1, close - open - 1);
  std::istringstream rest(line.substr(close + 2));
  rest >> info.state >> info.parent;
  std::string skip;
  for (int field = 5; field < 22; ++field) rest >> skip;  // pgrp .. itrealvalue
  rest >> info.start;
  return info;
}

std::vector<ProcessInfo> allProcesses() {
  std::vector<ProcessInfo> list;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    if (const auto info = processInfo(static_cast<pid_t>(std::stoi(name)))) list.push_back(*info);
  }
  return list;
}

std::vector<ProcessInfo> descendantsOf(pid_t root) {
  const std::vector<ProcessInfo> all = allProcesses();
  std::set<pid_t> inTree{root};
  std::vector<ProcessInfo> found;
  for (bool grew = true; grew;) {
    grew = false;
    for (const ProcessInfo& p : all)
      if (inTree.count(p.parent) && !inTree.count(p.pid)) {
        inTree.insert(p.pid);
        found.push_back(p);
        grew = true;
      }
  }
  return found;
}

// The same process (pid and start time), still running (a zombie has exited).
bool alive(const ProcessInfo& p) {
  const auto now = processInfo(p.pid);
  return now && now->start == p.start && now->state != 'Z' && now->state != 'X';
}

std::string fdTarget(pid_t pid, int fd) {
  char target[4096] = {};
  const std::string link = "/proc/" + std::to_string(pid) + "/fd/" + std::to_string(fd);
  const ssize_t n = ::readlink(link.c_str(), target, sizeof target - 1);
  return n > 0 ? std::string(target, static_cast<size_t>(n)) : std::string();
}

// The value of `name` in a process's environment, or "".
std::string environmentValue(pid_t pid, const std::string& name) {
  std::ifstream environment("/proc/" + std::to_string(pid) + "/environ");
  std::string variable;
  while (std::getline(environment, variable, '\0'))
    if (variable.rfind(name + "=", 0) == 0) return variable.substr(name.size() + 1);
  return "";
}

std::string folderOf(const std::string& out, int frame) {
  char name[16];
  std::snprintf(name, sizeof name, "/f%04d", frame);
  return out + name;
}

int framesDone(const std::string& out, int frames = kFrames) {
  int f = 0;
  while (f < frames && fs::exists(folderOf(out, f))) ++f;
  return f;
}

// sw-display started directly (posix_spawn), so the test owns its pid, bounds every wait,
// and on any early exit kills it and every process the test saw under it.
class Display {
 public:
  Display(const std::vector<std::string>& args, const std::string& stdoutPath,
          const std::string& stderrPath) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, stdoutPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&actions, 2, stderrPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (::posix_spawn(&mPid, argv[0], &actions, nullptr, argv.data(), environ) != 0) mPid = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Display() {
    if (mPid > 0 && !mStatus) {
      snapshot();
      ::kill(mPid, SIGKILL);
      ::waitpid(mPid, nullptr, 0);
    }
    for (const ProcessInfo& p : mSeen)
      if (alive(p)) ::kill(p.pid, SIGKILL);
  }
  Display(const Display&) = delete;
  Display& operator=(const Display&) = delete;

  pid_t pid() const { return mPid; }
  // The exit status once it ended before `deadline`, or nothing.
  std::optional<int> waitUntil(Clock::time_point deadline) {
    while (!mStatus) {
      int status = 0;
      if (::waitpid(mPid, &status, WNOHANG) == mPid)
        mStatus = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      else if (Clock::now() > deadline)
        break;
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return mStatus;
  }
  bool running() { return !waitUntil(Clock::now()); }
  // Records the processes now under sw-display (killed by the destructor if still there).
  std::vector<ProcessInfo> snapshot() {
    const std::vector<ProcessInfo> now = descendantsOf(mPid);
    mSeen.insert(mSeen.end(), now.begin(), now.end());
    return now;
  }
  const std::vector<ProcessInfo>& seen() const { return mSeen; }

 private:
  pid_t mPid = -1;
  std::optional<int> mStatus;
  std::vector<ProcessInfo> mSeen;
};

struct FailureCase {
  int ranksPerPipe;
  std::vector<std::string> killRanks;  // world ranks of group 1 to kill
};

// Names the case in test listings (the default prints the struct's bytes).
void PrintTo(const FailureCase& c, std::ostream* os) {
  *os << c.ranksPerPipe << " ranks per pipe, kill rank(s)";
  for (const std::string& r : c.killRanks) *os << " " << r;
}

// Kills (SIGKILL) the ranks c.killRanks of group 1's mpirun job under sw-display (the
// job whose stdout is OUT/compositors-group1.log) and adds them to `victims`. Call it under
// ASSERT_NO_FATAL_FAILURE.
void killGroupOne(Display& display, const std::string& out, const FailureCase& c,
                  std::vector<ProcessInfo>& victims) {
  // Group 1's mpirun and its ranks.
  const std::vector<ProcessInfo> tree = display.snapshot();
  std::optional<ProcessInfo> job1;
  int jobs = 0;
  for (const ProcessInfo& p : tree) {
    const std::string log = fdTarget(p.pid, 1);
    if (log.find("/compositors-group") == std::string::npos || p.parent != display.pid()) continue;
    ++jobs;
    if (log == out + "/compositors-group1.log") job1 = p;
  }
  ASSERT_EQ(jobs, 2) << "expected one mpirun job per group under sw-display";
  ASSERT_TRUE(job1) << "no process under sw-display writes to compositors-group1.log";
  std::vector<ProcessInfo> ranks;
  for (const ProcessInfo& p : descendantsOf(job1->pid))
    if (p.comm == "sw-compositor") {
      ranks.push_back(p);
      const std::string rank = environmentValue(p.pid, "OMPI_COMM_WORLD_RANK");
      if (std::find(c.killRanks.begin(), c.killRanks.end(), rank) != c.killRanks.end())
        victims.push_back(p);
    }
  ASSERT_EQ(ranks.size(), static_cast<size_t>(c.ranksPerPipe)) << "group 1's ranks";
  ASSERT_EQ(victims.size(), c.killRanks.size()) << "group 1's ranks to kill";
  for (const ProcessInfo& p : victims) ASSERT_EQ(::kill(p.pid, SIGKILL), 0) << std::strerror(errno);
}

// Nothing left behind: every process seen under sw-display has ended (grace: 2 s for the
// kernel and init to finish with orphans).
void expectNothingLeftBehind(const Display& display) {
  const auto grace = Clock::now() + std::chrono::seconds(2);
  std::vector<ProcessInfo> left;
  do {
    left.clear();
    for (const ProcessInfo& p : display.seen())
      if (alive(p)) left.push_back(p);
    if (!left.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (!left.empty() && Clock::now() < grace);
  for (const ProcessInfo& p : left)
    ADD_FAILURE() << "left behind: pid " << p.pid << " (" << p.comm << ")";
}

// sw-display on the stereo desktop with --launch local, `frames` frames of the rotation path,
// c.ranksPerPipe ranks per pipe, --stats and --out, and `extra` flags.
std::vector<std::string> displayArgs(const FailureCase& c, int frames, const std::string& extra,
                                     const std::string& stats, const std::string& out) {
  std::vector<std::string> args = {tool("sw-display"), "--config",
                                   shippedConfig("desktop-stereo.toml")};
  std::istringstream flags(
      "--volume synthetic:engine:128x128x55 --launch local --path rotation --pipe-size 320x180 "
      "--frames " +
      std::to_string(frames) + " --sync-timeout-ms " + std::to_string(kSyncTimeoutMs) +
      " --ranks-per-pipe " + std::to_string(c.ranksPerPipe) + " --tf " + kEngineTf + extra);
  for (std::string word; flags >> word;) args.push_back(word);
  for (const std::string& a : {std::string("--stats"), stats, std::string("--out"), out})
    args.push_back(a);
  return args;
}

class DisplayFailure : public ::testing::TestWithParam<FailureCase> {};

TEST_P(DisplayFailure, KilledGroupGoesLostWhileTheOtherPipeGoesOn) {
  const FailureCase& c = GetParam();
  const ScratchDir scratch;
  const std::string out = scratch.file("out");
  const std::string stats = scratch.file("stats.json");
  const std::string stdoutPath = scratch.file("display.stdout");
  const std::string stderrPath = scratch.file("display.stderr");
  // 320x180 pipes and the engine at 128x128x55: frames of some 10-30 ms here, so the run is
  // still going when the test has seen frame 4 and killed the group.
  // The group is not started again: the pipe stays lost.
  Display display(displayArgs(c, kFrames, " --restart-groups 0", stats, out), stdoutPath,
                  stderrPath);
  ASSERT_GT(display.pid(), 0) << "cannot start " << tool("sw-display");
  const auto started = Clock::now();

  // Wait for frame 0 (the jobs are up) and then frame kKillAfterFrame.
  std::optional<Clock::time_point> firstFrame;
  while (framesDone(out) <= kKillAfterFrame && display.running() &&
         Clock::now() < started + std::chrono::seconds(60)) {
    if (!firstFrame && framesDone(out) > 0) firstFrame = Clock::now();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(display.running()) << "sw-display ended before the kill:\n"
                                 << readText(stdoutPath) << readText(stderrPath);
  const int doneAtKill = framesDone(out);
  ASSERT_GT(doneAtKill, kKillAfterFrame) << "no frame " << kKillAfterFrame << " within 60 s";
  if (!firstFrame) firstFrame = Clock::now();
  const double msPerFrame =
      std::chrono::duration<double, std::milli>(Clock::now() - *firstFrame).count() /
      std::max(1, doneAtKill - 1);

  std::vector<ProcessInfo> victims;
  ASSERT_NO_FATAL_FAILURE(killGroupOne(display, out, c, victims));
  const auto killed = Clock::now();
  // Dead (or a zombie) before counting: a frame requested from here on cannot be served, so
  // at most the one frame in flight now can still come back fresh.
  while (std::any_of(victims.begin(), victims.end(), alive) &&
         Clock::now() < killed + std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const int framesLeft = kFrames - framesDone(out);
  ASSERT_GE(framesLeft, 10) << "the run was nearly over at the kill; the test proves little";

  const double boundMs = kSyncTimeoutMs + 3.0 * msPerFrame * framesLeft + 10000.0;
  const std::optional<int> status =
      display.waitUntil(killed + std::chrono::milliseconds(static_cast<int64_t>(boundMs)));
  const double afterKillMs =
      std::chrono::duration<double, std::milli>(Clock::now() - killed).count();
  const std::string stdoutText = readText(stdoutPath), stderrText = readText(stderrPath);
  ASSERT_TRUE(status) << "sw-display did not end within " << boundMs << " ms of the kill";
  std::printf(
      "  %d ranks per pipe, killed %zu of group 1's after %d frames (%.1f ms a frame); "
      "sw-display ended %.0f ms later (bound %.0f ms), %d frames after the kill; %.1f s in all\n",
      c.ranksPerPipe, victims.size(), doneAtKill, msPerFrame, afterKillMs, boundMs, framesLeft,
      std::chrono::duration<double>(Clock::now() - started).count());
  EXPECT_EQ(*status, 3) << stdoutText << stderrText;

  expectNothingLeftBehind(display);

  // The per-frame statuses.
  const nlohmann::json run = nlohmann::json::parse(readText(stats));
  const nlohmann::json& perFrame = run.at("per_frame");
  ASSERT_EQ(perFrame.size(), static_cast<size_t>(kFrames));
  int firstNotFresh = -1, lostFrames = 0, staleFrames = 0;
  uint64_t lastFreshImage = 0;
  for (int f = 0; f < kFrames; ++f) {
    const nlohmann::json& pipes = perFrame.at(static_cast<size_t>(f)).at("pipes");
    ASSERT_EQ(pipes.size(), 2u);
    EXPECT_EQ(pipes.at(0).at("pipe"), "monitor-left");
    EXPECT_EQ(pipes.at(0).at("status"), "fresh") << "frame " << f;
    EXPECT_EQ(pipes.at(0).at("image_frame").get<uint64_t>(), static_cast<uint64_t>(f));
    const nlohmann::json& killedPipe = pipes.at(1);
    EXPECT_EQ(killedPipe.at("pipe"), "monitor-right");
    const std::string s = killedPipe.at("status").get<std::string>();
    if (firstNotFresh < 0 && s != "fresh") firstNotFresh = f;
    if (firstNotFresh < 0) {
      lastFreshImage = killedPipe.at("image_frame").get<uint64_t>();
      EXPECT_EQ(lastFreshImage, static_cast<uint64_t>(f));
    } else {
      EXPECT_TRUE(s == "stale" || s == "lost") << "frame " << f << ": " << s;
      EXPECT_EQ(killedPipe.at("image_frame").get<uint64_t>(), lastFreshImage)
          << "frame " << f << ": a dead pipe shows its last fresh image";
      if (lostFrames > 0) {
        EXPECT_EQ(s, "lost") << "frame " << f << ": once lost, a pipe stays lost";
      }
      lostFrames += s == "lost" ? 1 : 0;
      staleFrames += s == "stale" ? 1 : 0;
    }
  }
  std::printf("  monitor-right: fresh for frames 0-%d, then %d stale and %d lost\n",
              firstNotFresh - 1, staleFrames, lostFrames);
  EXPECT_GE(firstNotFresh, kKillAfterFrame + 1) << "the pipe failed before it was killed";
  EXPECT_LE(firstNotFresh, kFrames - framesLeft + 1) << "the pipe was still fresh after the kill";
  EXPECT_EQ(perFrame.back().at("pipes").at(1).at("status"), "lost");
  EXPECT_EQ(run.at("stale_pipe_frames").get<int>(), lostFrames + staleFrames);
  // One line per stale or lost pipe-frame, naming the pipe.
  int lines = 0;
  for (size_t at = stderrText.find("pipe monitor-right "); at != std::string::npos;
       at = stderrText.find("pipe monitor-right ", at + 1))
    ++lines;
  EXPECT_EQ(lines, lostFrames + staleFrames) << stderrText;
  EXPECT_EQ(stderrText.find("pipe monitor-left "), std::string::npos) << stderrText;
}

// Rejoining (docs/architecture.md, "Rejoining"): the same kill with the default
// --restart-groups 3. sw-display starts group 1 again once its mpirun has ended (one line on
// stderr), the restarted group dials the pipe's listener with the run's token and gets the
// volume, and the pipe is fresh again. Oracle: the per-frame statuses of --stats: the other
// pipe fresh in every frame; the killed pipe fresh until the kill, then stale or lost, then
// fresh again from some frame on to the last; exit status 3 (some pipe-frames were not
// fresh). kRejoinFrames is long enough for the restart (the job's end, a 250 ms pause,
// mpirun's start, the upload), which took about 235 frames (3-4 s) here with either case.
// Nothing is left behind: the restarted job and its ranks are gone once sw-display has ended.
constexpr int kRejoinFrames = 1000;

TEST_P(DisplayFailure, KilledGroupIsStartedAgainAndItsPipeComesBackFresh) {
  const FailureCase& c = GetParam();
  const ScratchDir scratch;
  const std::string out = scratch.file("out"), stats = scratch.file("stats.json");
  const std::string stdoutPath = scratch.file("display.stdout");
  const std::string stderrPath = scratch.file("display.stderr");
  Display display(displayArgs(c, kRejoinFrames, "", stats, out), stdoutPath, stderrPath);
  ASSERT_GT(display.pid(), 0) << "cannot start " << tool("sw-display");
  const auto started = Clock::now();
  while (framesDone(out, kRejoinFrames) <= kKillAfterFrame && display.running() &&
         Clock::now() < started + std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(display.running()) << readText(stdoutPath) << readText(stderrPath);
  std::vector<ProcessInfo> victims;
  ASSERT_NO_FATAL_FAILURE(killGroupOne(display, out, c, victims));
  const int doneAtKill = framesDone(out, kRejoinFrames);
  std::optional<int> status;
  // Until it ends (within 240 s), noting the processes it starts (the restarted job).
  while (!(status = display.waitUntil(Clock::now() + std::chrono::milliseconds(200))) &&
         Clock::now() < started + std::chrono::seconds(240))
    display.snapshot();
  const std::string stdoutText = readText(stdoutPath), stderrText = readText(stderrPath);
  ASSERT_TRUE(status) << "sw-display did not end within 240 s\n" << stderrText;
  EXPECT_EQ(*status, 3) << stdoutText << stderrText;
  EXPECT_NE(stderrText.find("sw-display: compositor group 1 ended (status "), std::string::npos)
      << stderrText;
  EXPECT_NE(stderrText.find("restarting it (1 of 3)"), std::string::npos) << stderrText;

  const nlohmann::json perFrame = nlohmann::json::parse(readText(stats)).at("per_frame");
  ASSERT_EQ(perFrame.size(), static_cast<size_t>(kRejoinFrames));
  const std::string statuses = pipeStatusLetters(perFrame, 1, 0);
  const std::optional<PipeOutage> outage =
      theOneOutage(statuses, static_cast<size_t>(kKillAfterFrame));
  ASSERT_TRUE(outage);
  const size_t down = outage->down, back = outage->back;
  std::printf(
      "  %d ranks per pipe, killed after %d frames: not fresh for frames %zu-%zu, fresh "
      "from %zu of %d; %.1f s in all\n",
      c.ranksPerPipe, doneAtKill, down, back - 1, back, kRejoinFrames,
      std::chrono::duration<double>(Clock::now() - started).count());
  expectNothingLeftBehind(display);
}

INSTANTIATE_TEST_SUITE_P(Kills, DisplayFailure,
                         ::testing::Values(FailureCase{1, {"0"}}, FailureCase{2, {"1"}}),
                         [](const ::testing::TestParamInfo<FailureCase>& param) {
                           return param.param.ranksPerPipe == 1 ? std::string("only_rank")
                                                                : std::string("non_root_rank");
                         });

}  // namespace
}  // namespace sw::test::display
