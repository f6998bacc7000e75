// The files sw-display makes for a run: the session token file it prints for the compositors
// to read (without --launch) and the compositor groups' logs (--launch local without --out).
// Oracle: issue 13. They must sit in a folder only this user can enter (mode 0700, ours, not
// /tmp itself), be mode 0600, be named in the printed mpirun command by their real path, and
// be gone, folder and all, when the display ends: on SIGTERM, SIGINT and SIGHUP (the process
// then dies of that signal, as it would have) and on an error exit. A symlink planted at the
// old predictable log name must not be followed (its target is compared afterwards). Every
// wait is bounded: 30 s for the display to print, 10 s for it to die.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "display_process.h"
#include "test_support.h"

namespace sw::test {
namespace {

namespace fs = std::filesystem;

const std::string kMonoConfig = std::string(SW_SOURCE_DIR) + "/config/desktop-mono.toml";
constexpr const char* kVolume = "synthetic:engine:64x64x28";

bool exists(const std::string& path) {
  struct stat s {};
  return ::lstat(path.c_str(), &s) == 0;
}

void expectPrivate(const std::string& path, mode_t mode, bool folder) {
  struct stat s {};
  ASSERT_EQ(::lstat(path.c_str(), &s), 0) << path << ": " << std::strerror(errno);
  EXPECT_EQ(folder ? S_ISDIR(s.st_mode) : S_ISREG(s.st_mode), true) << path;
  EXPECT_EQ(s.st_mode & 07777, mode) << path;
  EXPECT_EQ(s.st_uid, ::geteuid()) << path;
}

class DisplaySignal : public ::testing::TestWithParam<int> {};

TEST_P(DisplaySignal, TokenFileIsPrivateAndGoneWithItsFolder) {
  const int signal = GetParam();
  DisplayProcess display({"--config", kMonoConfig, "--volume", kVolume, "--warp", "cpu"}, true);
  ASSERT_GT(display.pid(), 0);
  ASSERT_TRUE(display.readUntil("sw-compositor --connect", 30000)) << display.output();
  const std::string path = between(display.output(), "the token is in ", "):");
  ASSERT_FALSE(path.empty()) << display.output();
  // The command it prints names that same file.
  EXPECT_NE(display.output().find("SW_SESSION_TOKEN_FILE=" + path + " "), std::string::npos)
      << display.output();
  const std::string folder = fs::path(path).parent_path().string();
  EXPECT_NE(fs::path(folder).lexically_normal(), fs::path("/tmp")) << path;
  expectPrivate(path, 0600, false);
  expectPrivate(folder, 0700, true);

  ASSERT_EQ(::kill(display.pid(), signal), 0);
  const std::optional<int> status = display.wait(10000);
  ASSERT_TRUE(status.has_value()) << "sw-display still runs 10 s after signal " << signal;
  EXPECT_TRUE(WIFSIGNALED(*status) && WTERMSIG(*status) == signal)
      << "wait status " << *status << ", wanted death by signal " << signal;
  EXPECT_FALSE(exists(path)) << path << " is left behind";
  EXPECT_FALSE(exists(folder)) << folder << " is left behind";
}

INSTANTIATE_TEST_SUITE_P(Signals, DisplaySignal, ::testing::Values(SIGTERM, SIGINT, SIGHUP),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(p.param == SIGTERM  ? "SIGTERM"
                                              : p.param == SIGINT ? "SIGINT"
                                                                  : "SIGHUP");
                         });

// A group that dies at once (/bin/false as the compositor) makes sw-display exit 1 through its
// error path; its log went to a private folder under XDG_RUNTIME_DIR, removed on that exit,
// and nothing was written through a symlink at the old name /tmp/compositors-group0.log.
TEST(DisplayPrivateFiles, GroupLogsArePrivateAndTheOldNameIsNotFollowed) {
  const ScratchDir scratch;
  const std::string runtime = scratch.file("runtime");
  ASSERT_EQ(::mkdir(runtime.c_str(), 0700), 0);
  ASSERT_EQ(::chmod(runtime.c_str(), 0700), 0);
  const std::string victim = scratch.file("victim");
  writeText(victim, "precious\n");
  const std::string oldLog = "/tmp/compositors-group0.log";
  std::error_code ignored;
  fs::remove(oldLog, ignored);
  fs::create_symlink(victim, oldLog);
  const CommandResult run =
      runCommand("timeout 60 env SW_COMPOSITOR=/bin/false XDG_RUNTIME_DIR='" + runtime + "' '" +
                 kDisplay + "' --config '" + kMonoConfig + "' --volume " + kVolume +
                 " --launch local --warp cpu --frames 1 --connect-timeout-ms 5000");
  fs::remove(oldLog, ignored);
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_NE(run.output.find("compositor group 0 (mpirun) exited with status"), std::string::npos)
      << run.output;
  const std::vector<uint8_t> after = readBytes(victim);
  EXPECT_EQ(std::string(after.begin(), after.end()), "precious\n");
  EXPECT_TRUE(fs::is_empty(runtime)) << "left behind in " << runtime;
}

// mpirun refuses to run as root unless told otherwise (CI runs as root); these variables are
// ignored for any other user. net/local_launch.cpp sets the same for the jobs it starts.
constexpr const char* kMpirunAsAnyUser =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";

// The whole hand-over: the command sw-display prints, run as printed (with this build's
// sw-compositor), serves the run through the token file; sw-display then exits 0 and its
// private folder has gone with it.
TEST(DisplayPrivateFiles, ThePrintedCommandServesTheRunAndTheFolderGoesAtItsEnd) {
  DisplayProcess display(
      {"--config", kMonoConfig, "--volume", kVolume, "--warp", "cpu", "--frames", "1"}, true);
  ASSERT_GT(display.pid(), 0);
  ASSERT_TRUE(display.readUntil("sw-compositor --connect", 30000)) << display.output();
  const std::string path = between(display.output(), "the token is in ", "):");
  const std::string endpoints = between(display.output(), "sw-compositor --connect ", "\n");
  ASSERT_FALSE(path.empty()) << display.output();
  ASSERT_FALSE(endpoints.empty()) << display.output();
  const CommandResult group =
      runCommand(std::string(kMpirunAsAnyUser) + "env -u SW_SESSION_TOKEN SW_SESSION_TOKEN_FILE='" +
                 path + "' timeout 60 mpirun --oversubscribe -np 1 -x SW_SESSION_TOKEN_FILE '" +
                 SW_COMPOSITOR_PATH + "' --connect " + endpoints);
  EXPECT_EQ(group.status, 0) << group.output;
  const std::optional<int> status = display.wait(60000);
  ASSERT_TRUE(status.has_value()) << "sw-display still runs 60 s after its group ended";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "wait status " << *status << "\n"
                                                               << display.output();
  EXPECT_FALSE(exists(path)) << path << " is left behind";
  EXPECT_FALSE(exists(fs::path(path).parent_path().string())) << path << "'s folder is left behind";
}

// sw-compositor reads SW_SESSION_TOKEN_FILE through SessionToken::fromFile: a token file that
// others can read ends the job with one message naming the file and its mode.
TEST(DisplayPrivateFiles, TheCompositorRefusesAWorldReadableTokenFile) {
  const ScratchDir scratch;
  const std::string path = scratch.file("token");
  writeText(path, std::string(64, 'a') + "\n");
  ASSERT_EQ(::chmod(path.c_str(), 0644), 0);
  const CommandResult group =
      runCommand(std::string(kMpirunAsAnyUser) + "env -u SW_SESSION_TOKEN SW_SESSION_TOKEN_FILE='" +
                 path + "' timeout 60 mpirun --oversubscribe -np 1 -x SW_SESSION_TOKEN_FILE '" +
                 SW_COMPOSITOR_PATH + "' --connect 127.0.0.1:9");
  EXPECT_NE(group.status, 0) << group.output;
  EXPECT_NE(group.output.find(path + ": the session token file (SW_SESSION_TOKEN_FILE) has mode "
                                     "0644"),
            std::string::npos)
      << group.output;
}

}  // namespace
}  // namespace sw::test
