// The session token's file, as an attacker on the same machine sees it. Oracle: the issue's
// threat (issue 13): a name in a shared folder that another user can plant a symlink or a
// file at, and a reader that believes whatever file it is given. The writer must never
// follow a symlink (the target is checked byte for byte afterwards) and must leave a file of
// mode 0600 however the name was prepared; the reader must refuse, with one sw::Error naming
// the file, anything but a regular file of its own user that no one else can read or write,
// and anything too long to be a token. Tests run as root here, so "another user" is `nobody`
// (chown), and a FIFO checks that the reader never waits on what it opens (5 s bound).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pwd.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <optional>
#include <string>
#include <thread>

#include "core/error.h"
#include "net/local_launch.h"
#include "net/session_token.h"
#include "test_support.h"

namespace sw::net {
namespace {

namespace fs = std::filesystem;

std::string readAll(const std::string& path) {
  const std::vector<uint8_t> bytes = test::readBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

mode_t modeOf(const std::string& path) {
  struct stat s {};
  EXPECT_EQ(::lstat(path.c_str(), &s), 0) << path;
  return s.st_mode & 07777;
}

// SW_SESSION_TOKEN_FILE set to `path` (and SW_SESSION_TOKEN unset) for one scope.
class TokenFileVariable {
 public:
  explicit TokenFileVariable(const std::string& path) {
    ::unsetenv(SessionToken::kEnvironment);
    ::setenv(SessionToken::kFileEnvironment, path.c_str(), 1);
  }
  ~TokenFileVariable() { ::unsetenv(SessionToken::kFileEnvironment); }
};

// The reader's sw::Error for `path`, which must name the file and contain `reason`.
void expectRefused(const std::string& path, const std::string& reason) {
  const TokenFileVariable variable(path);
  try {
    const SessionToken token = SessionToken::fromEnvironment();
    ADD_FAILURE() << path << " was accepted (token " << token.text() << ")";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
}

const SessionToken kToken = SessionToken::fromText(std::string(64, 'a'), "test");

TEST(SessionTokenFile, WriterDoesNotFollowASymlinkPlantedAtItsTemporaryName) {
  const test::ScratchDir scratch;
  const std::string victim = scratch.file("victim");
  test::writeText(victim, "precious\n");
  const std::string path = scratch.file("sw-session-token");
  // The name the writer used to create before renaming: a predictable one.
  fs::create_symlink(victim, path + ".tmp" + std::to_string(::getpid()));
  try {
    kToken.writeFile(path);
  } catch (const Error&) {
    // Refusing is fine; following is not.
  }
  EXPECT_EQ(readAll(victim), "precious\n");
}

TEST(SessionTokenFile, WriterDoesNotFollowASymlinkPlantedAtTheName) {
  const test::ScratchDir scratch;
  const std::string victim = scratch.file("victim");
  test::writeText(victim, "precious\n");
  const std::string path = scratch.file("sw-session-token");
  fs::create_symlink(victim, path);
  try {
    kToken.writeFile(path);
  } catch (const Error&) {
  }
  EXPECT_EQ(readAll(victim), "precious\n");
}

TEST(SessionTokenFile, WrittenFileIsPrivateEvenWhereAWorldReadableFileWasPrepared) {
  const test::ScratchDir scratch;
  const std::string path = scratch.file("sw-session-token");
  for (const std::string& prepared : {path, path + ".tmp" + std::to_string(::getpid())}) {
    test::writeText(prepared, "");
    ASSERT_EQ(::chmod(prepared.c_str(), 0666), 0);
  }
  try {
    kToken.writeFile(path);
  } catch (const Error&) {
    return;  // refusing a prepared name is fine
  }
  EXPECT_EQ(modeOf(path), 0600u);
  const TokenFileVariable variable(path);
  EXPECT_EQ(SessionToken::fromEnvironment().text(), kToken.text());
}

TEST(SessionTokenFile, ReaderAcceptsAPrivateFileOfItsOwnUser) {
  const test::ScratchDir scratch;
  const std::string path = scratch.file("token");
  test::writeText(path, kToken.text() + "\n");
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  const TokenFileVariable variable(path);
  EXPECT_EQ(SessionToken::fromEnvironment().text(), kToken.text());
}

TEST(SessionTokenFile, ReaderRefusesAFileOthersCanReadOrWrite) {
  const test::ScratchDir scratch;
  for (const mode_t mode : {0644u, 0640u, 0604u, 0602u, 0620u}) {
    const std::string path = scratch.file("token-" + std::to_string(mode));
    test::writeText(path, kToken.text() + "\n");
    ASSERT_EQ(::chmod(path.c_str(), mode), 0);
    SCOPED_TRACE(mode);
    expectRefused(path, "mode");
  }
}

TEST(SessionTokenFile, ReaderRefusesAFileOfAnotherUser) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to give a file to another user";
  const passwd* nobody = ::getpwnam("nobody");
  ASSERT_NE(nobody, nullptr);
  const test::ScratchDir scratch;
  const std::string path = scratch.file("token");
  test::writeText(path, kToken.text() + "\n");
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  ASSERT_EQ(::chown(path.c_str(), nobody->pw_uid, nobody->pw_gid), 0);
  expectRefused(path, "owned by");
}

TEST(SessionTokenFile, ReaderDoesNotFollowASymlink) {
  const test::ScratchDir scratch;
  const std::string real = scratch.file("real");
  test::writeText(real, kToken.text() + "\n");
  ASSERT_EQ(::chmod(real.c_str(), 0600), 0);
  const std::string link = scratch.file("token");
  fs::create_symlink(real, link);
  expectRefused(link, "symlink");
}

TEST(SessionTokenFile, ReaderRefusesAFolderAndDoesNotWaitOnAFifo) {
  const test::ScratchDir scratch;
  const std::string folder = scratch.file("folder");
  ASSERT_EQ(::mkdir(folder.c_str(), 0700), 0);
  expectRefused(folder, "regular file");
  const std::string fifo = scratch.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::future<void> reader =
      std::async(std::launch::async, [&] { expectRefused(fifo, "regular file"); });
  if (reader.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
    ADD_FAILURE() << "the reader is still waiting on a FIFO after 5 s";
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);  // let it go
    if (fd >= 0) ::close(fd);
  }
  reader.wait();
}

TEST(SessionTokenFile, ReaderRefusesALongFileWithoutReadingIt) {
  const test::ScratchDir scratch;
  const std::string path = scratch.file("token");
  test::writeText(path, kToken.text() + std::string(1 << 20, '\n'));
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  expectRefused(path, "too long");
}

// XDG_RUNTIME_DIR set to `value` (or unset, for nullptr) for one scope.
class RuntimeDirVariable {
 public:
  explicit RuntimeDirVariable(const char* value) {
    if (const char* old = std::getenv("XDG_RUNTIME_DIR")) mOld = old;
    if (value)
      ::setenv("XDG_RUNTIME_DIR", value, 1);
    else
      ::unsetenv("XDG_RUNTIME_DIR");
  }
  ~RuntimeDirVariable() {
    if (mOld)
      ::setenv("XDG_RUNTIME_DIR", mOld->c_str(), 1);
    else
      ::unsetenv("XDG_RUNTIME_DIR");
  }

 private:
  std::optional<std::string> mOld;
};

TEST(PrivateDir, IsAFreshFolderOfMode0700InTheRuntimeDirOrTmpAndGoesAway) {
  const test::ScratchDir scratch;
  const std::string runtime = scratch.file("runtime");
  ASSERT_EQ(::mkdir(runtime.c_str(), 0700), 0);
  ASSERT_EQ(::chmod(runtime.c_str(), 0700), 0);
  std::string path, token;
  {
    const RuntimeDirVariable variable(runtime.c_str());
    PrivateDir folder;
    path = folder.path();
    EXPECT_EQ(fs::path(path).parent_path(), fs::path(runtime)) << path;
    EXPECT_EQ(modeOf(path), 0700u);
    token = kToken.writeFile(folder);
    EXPECT_EQ(fs::path(token).parent_path(), fs::path(path)) << token;
    EXPECT_EQ(modeOf(token), 0600u);
    EXPECT_EQ(SessionToken::fromFile(token).text(), kToken.text());
    const std::string log = folder.createFile("compositors-group0.log");
    EXPECT_EQ(modeOf(log), 0600u);
    folder.removeFile(token);
    EXPECT_FALSE(fs::exists(token));
  }
  EXPECT_FALSE(fs::exists(path)) << path << " is left behind";
  EXPECT_TRUE(fs::is_empty(runtime));
}

TEST(PrivateDir, ARuntimeDirOthersCanEnterIsNotUsed) {
  const test::ScratchDir scratch;
  const std::string runtime = scratch.file("runtime");
  ASSERT_EQ(::mkdir(runtime.c_str(), 0700), 0);
  ASSERT_EQ(::chmod(runtime.c_str(), 0755), 0);
  for (const char* value : {runtime.c_str(), static_cast<const char*>(nullptr), "relative"}) {
    const RuntimeDirVariable variable(value);
    const PrivateDir folder;
    EXPECT_EQ(folder.path().rfind("/tmp/sw-session-", 0), 0u) << folder.path();
    EXPECT_EQ(modeOf(folder.path()), 0700u);
  }
  EXPECT_TRUE(fs::is_empty(runtime));
}

TEST(PrivateDir, ASymlinkPlantedInsideIsNotFollowed) {
  const test::ScratchDir scratch;
  const std::string victim = scratch.file("victim");
  test::writeText(victim, "precious\n");
  PrivateDir folder;
  const std::string planted = folder.path() + "/" + SessionToken::kFileName;
  fs::create_symlink(victim, planted);
  try {
    kToken.writeFile(folder);
    ADD_FAILURE() << "wrote through " << planted;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(planted), std::string::npos) << e.what();
  }
  EXPECT_EQ(readAll(victim), "precious\n");
  fs::remove(planted);  // not made by the folder, so not its to remove
}

// In a child process: the folder and its file are removed when it is ended by SIGTERM, and it
// still dies of SIGTERM; SIGHUP, ignored beforehand (nohup), stays ignored.
TEST(PrivateDir, IsRemovedWhenTheProcessIsEndedByASignal) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGHUP, SIG_IGN);
    PrivateDir folder;
    const std::string path = kToken.writeFile(folder) + "\n";
    if (::write(fds[1], path.data(), path.size()) != static_cast<ssize_t>(path.size())) ::_exit(2);
    ::raise(SIGHUP);
    ::raise(SIGTERM);
    ::_exit(3);  // not reached
  }
  ::close(fds[1]);
  std::string path;
  char c = 0;
  while (::read(fds[0], &c, 1) == 1 && c != '\n') path.push_back(c);
  ::close(fds[0]);
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 500 && done == 0; ++i) {
    done = ::waitpid(child, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (done == 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
    FAIL() << "the child still runs after 10 s";
  }
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "wait status " << status;
  ASSERT_FALSE(path.empty());
  EXPECT_FALSE(fs::exists(path)) << path << " is left behind";
  EXPECT_FALSE(fs::exists(fs::path(path).parent_path())) << path << "'s folder is left behind";
}

// A log under a folder the user chose (--out) may be truncated, but never written through a
// symlink: MpiJob refuses before it starts anything.
TEST(MpiJobLog, ASymlinkAtTheLogIsNotFollowed) {
  const test::ScratchDir scratch;
  const std::string victim = scratch.file("victim");
  test::writeText(victim, "precious\n");
  const std::string log = scratch.file("compositors-group0.log");
  fs::create_symlink(victim, log);
  try {
    MpiJob job({"-np", "1"}, "/bin/true", {}, kToken.text(), log);
    job.wait(10000);
    ADD_FAILURE() << "a job was started with its log through a symlink";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(log), std::string::npos) << e.what();
  }
  EXPECT_EQ(readAll(victim), "precious\n");
}

}  // namespace
}  // namespace sw::net
