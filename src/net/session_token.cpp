#include "net/session_token.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "core/error.h"
#include "core/parse.h"

namespace sw::net {

namespace {

std::string errorText() { return std::strerror(errno); }

void randomBytes(unsigned char* bytes, size_t count, const std::string& what) {
  size_t got = 0;
  while (got < count) {
    const ssize_t n = ::getrandom(bytes + got, count - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(what, "getrandom: " + errorText());
    got += static_cast<size_t>(n);
  }
}

std::string hexOf(const unsigned char* bytes, size_t count) {
  static const char* kHex = "0123456789abcdef";
  std::string text;
  for (size_t i = 0; i < count; ++i) {
    text.push_back(kHex[bytes[i] >> 4]);
    text.push_back(kHex[bytes[i] & 15]);
  }
  return text;
}

// --- What the signal handler removes --------------------------------------------------------
// A fixed table of paths, so the handler reads it without allocating or locking: an entry's
// kind is published (release) after its path is written and withdrawn before it is reused.
// Lock-free atomics are async-signal-safe; the mutex only orders the threads that register.

constexpr int kFree = 0, kFile = 1, kFolder = 2;
constexpr int kCleanupSlots = 64;
constexpr size_t kMaxPath = 4096;

struct CleanupSlot {
  char path[kMaxPath];
  std::atomic<int> kind{kFree};
};

CleanupSlot gSlots[kCleanupSlots];
std::atomic<pid_t> gOwner{0};  // the process that made the paths (not a forked child)
std::mutex gSlotsMutex;
bool gHandlersInstalled = false;
constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free);

// Async-signal-safe calls only: getpid, unlink, rmdir, sigaction, raise.
void removeAndReraise(int signal) {
  const int savedErrno = errno;
  if (::getpid() == gOwner.load(std::memory_order_acquire)) {
    for (const int kind : {kFile, kFolder})  // the files first, so the folders are empty
      for (CleanupSlot& slot : gSlots)
        if (slot.kind.load(std::memory_order_acquire) == kind)
          kind == kFile ? ::unlink(slot.path) : ::rmdir(slot.path);
  }
  struct sigaction fallback {};
  fallback.sa_handler = SIG_DFL;
  sigemptyset(&fallback.sa_mask);
  ::sigaction(signal, &fallback, nullptr);
  // Blocked while this handler runs: delivered, with the default action, once it returns.
  ::raise(signal);
  errno = savedErrno;
}

// With gSlotsMutex held.
void installHandlersOnce() {
  gOwner.store(::getpid(), std::memory_order_release);
  if (gHandlersInstalled) return;
  gHandlersInstalled = true;
  struct sigaction action {};
  action.sa_handler = removeAndReraise;
  sigemptyset(&action.sa_mask);
  for (const int s : kCleanupSignals) sigaddset(&action.sa_mask, s);
  for (const int s : kCleanupSignals) {
    struct sigaction old {};
    if (::sigaction(s, nullptr, &old) != 0) continue;
    if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;  // nohup
    ::sigaction(s, &action, nullptr);
  }
}

int recordForCleanup(const std::string& path, int kind) {
  if (path.size() >= kMaxPath) fail(path, "path too long for a private file");
  const std::lock_guard<std::mutex> lock(gSlotsMutex);
  installHandlersOnce();
  for (int i = 0; i < kCleanupSlots; ++i) {
    CleanupSlot& slot = gSlots[i];
    if (slot.kind.load(std::memory_order_relaxed) != kFree) continue;
    std::memcpy(slot.path, path.c_str(), path.size() + 1);
    slot.kind.store(kind, std::memory_order_release);
    return i;
  }
  fail(path, "too many private files at once (at most " + std::to_string(kCleanupSlots) + ")");
}

void forget(int slot) {
  if (slot < 0) return;
  const std::lock_guard<std::mutex> lock(gSlotsMutex);
  gSlots[slot].kind.store(kFree, std::memory_order_release);
}

// SIGINT, SIGTERM and SIGHUP held back in this thread for one scope, so a path is never made
// without being recorded (or removed without being forgotten) when one arrives.
class CleanupSignalsHeld {
 public:
  CleanupSignalsHeld() {
    sigset_t held;
    sigemptyset(&held);
    for (const int s : kCleanupSignals) sigaddset(&held, s);
    ::pthread_sigmask(SIG_BLOCK, &held, &mBefore);
  }
  ~CleanupSignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &mBefore, nullptr); }
  CleanupSignalsHeld(const CleanupSignalsHeld&) = delete;
  CleanupSignalsHeld& operator=(const CleanupSignalsHeld&) = delete;

 private:
  sigset_t mBefore;
};

// Creates `path` (O_CREAT|O_EXCL|O_NOFOLLOW, mode 0600 whatever the umask) and writes
// `contents` completely. Returns false with errno set, leaving no file, when that fails.
bool writeNewFile(const std::string& path, const std::string& contents) {
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC | O_NOCTTY, 0600);
  if (fd < 0) return false;
  bool ok = ::fchmod(fd, 0600) == 0;
  for (size_t done = 0; ok && done < contents.size();) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false;
    if (n > 0) done += static_cast<size_t>(n);
  }
  ok = ::close(fd) == 0 && ok;
  if (!ok) {
    const int saved = errno;
    ::unlink(path.c_str());
    errno = saved;
  }
  return ok;
}

// Where a fresh private folder goes: $XDG_RUNTIME_DIR when it is a folder of ours that only
// we can enter, else /tmp.
std::string privateParent() {
  const char* runtime = std::getenv("XDG_RUNTIME_DIR");
  if (!runtime || runtime[0] != '/') return "/tmp";
  struct stat s {};
  if (::lstat(runtime, &s) != 0 || !S_ISDIR(s.st_mode) || s.st_uid != ::geteuid() ||
      (s.st_mode & 0777) != 0700)
    return "/tmp";
  return runtime;
}

class Descriptor {
 public:
  explicit Descriptor(int fd) : mFd(fd) {}
  ~Descriptor() {
    if (mFd >= 0) ::close(mFd);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return mFd; }

 private:
  int mFd;
};

}  // namespace

PrivateDir::PrivateDir() {
  std::string pattern = privateParent() + "/sw-session-XXXXXX";
  const CleanupSignalsHeld held;
  if (!::mkdtemp(pattern.data()))
    fail(pattern, "cannot make a private folder for the session's files: " + errorText());
  mPath = pattern;
  try {
    mSlot = recordForCleanup(mPath, kFolder);
  } catch (const Error&) {
    ::rmdir(mPath.c_str());
    throw;
  }
  if (::chmod(mPath.c_str(), 0700) != 0) {  // mkdtemp's 0700 less the umask: exactly 0700
    const std::string reason = errorText();
    ::rmdir(mPath.c_str());
    forget(mSlot);
    fail(mPath, "cannot make the private folder mode 0700: " + reason);
  }
}

PrivateDir::~PrivateDir() {
  for (const auto& [path, slot] : mFiles) {
    ::unlink(path.c_str());
    forget(slot);
  }
  ::rmdir(mPath.c_str());
  forget(mSlot);
}

std::string PrivateDir::createFile(const std::string& name, const std::string& contents) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
    fail(name, "not a plain file name for a private file");
  const std::string path = mPath + "/" + name;
  const CleanupSignalsHeld held;
  // Recorded before it exists, so a signal never leaves it behind; forgotten if not made.
  const int slot = recordForCleanup(path, kFile);
  if (!writeNewFile(path, contents)) {
    const std::string reason = errorText();
    forget(slot);
    fail(path, "cannot create the private file: " + reason);
  }
  mFiles.emplace_back(path, slot);
  return path;
}

void PrivateDir::removeFile(const std::string& path) {
  for (auto it = mFiles.begin(); it != mFiles.end(); ++it) {
    if (it->first != path) continue;
    ::unlink(path.c_str());
    forget(it->second);
    mFiles.erase(it);
    return;
  }
}

SessionToken SessionToken::generate() {
  unsigned char bytes[32];
  randomBytes(bytes, sizeof bytes, "session token");
  SessionToken token;
  token.mText = hexOf(bytes, sizeof bytes);
  return token;
}

SessionToken SessionToken::fromText(const std::string& text, const std::string& where) {
  const std::string t(trim(text));
  if (t.size() < 16 || t.size() > kMaxLength)
    fail(where, "session token must be 16 to 128 hex digits (got " + std::to_string(t.size()) +
                    " characters)");
  for (char c : t)
    if (!std::isxdigit(static_cast<unsigned char>(c)))
      fail(where, "session token must be hex digits only");
  SessionToken token;
  token.mText = t;
  return token;
}

SessionToken SessionToken::fromFile(const std::string& path) {
  const std::string what = std::string("the session token file (") + kFileEnvironment + ")";
  // O_NONBLOCK: opening a FIFO does not wait for a writer (fstat then refuses it).
  const Descriptor fd(
      ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0 && errno == ELOOP)
    fail(path, what + " is a symlink; refusing to follow it (name the file itself)");
  if (fd.get() < 0) fail(path, "cannot read " + what + ": " + errorText());
  struct stat s {};
  if (::fstat(fd.get(), &s) != 0) fail(path, "cannot read " + what + ": " + errorText());
  if (!S_ISREG(s.st_mode)) fail(path, what + " is not a regular file; refusing it");
  if (s.st_uid != ::geteuid())
    fail(path, what + " is owned by uid " + std::to_string(s.st_uid) + ", not by this user (uid " +
                   std::to_string(::geteuid()) + "); refusing it");
  if ((s.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(s.st_mode & 07777));
    fail(path, what + " has mode " + mode +
                   ": group or others can read or write it; refusing it (it must be 0600)");
  }
  const std::string tooLong = what + " is too long for a session token (more than " +
                              std::to_string(kMaxFileBytes) + " bytes)";
  if (s.st_size > static_cast<off_t>(kMaxFileBytes)) fail(path, tooLong);
  std::string text(kMaxFileBytes + 1, '\0');
  size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd.get(), text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path, "cannot read " + what + ": " + errorText());
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  if (got > kMaxFileBytes) fail(path, tooLong);  // it grew after fstat
  text.resize(got);
  return fromText(text, path);
}

SessionToken SessionToken::fromEnvironment() {
  if (const char* value = std::getenv(kEnvironment)) return fromText(value, kEnvironment);
  if (const char* path = std::getenv(kFileEnvironment)) return fromFile(path);
  fail("session token", std::string("set ") + kEnvironment + " or " + kFileEnvironment +
                            " (the display side prints how; never pass the token as an argument)");
}

bool SessionToken::matches(const std::string& candidate) const {
  unsigned difference = candidate.size() == mText.size() ? 0u : 1u;
  for (size_t i = 0; i < mText.size(); ++i) {
    const unsigned char c = i < candidate.size() ? static_cast<unsigned char>(candidate[i]) : 0;
    difference |= static_cast<unsigned>(c ^ static_cast<unsigned char>(mText[i]));
  }
  return difference == 0;
}

std::string SessionToken::writeFile(PrivateDir& folder) const {
  return folder.createFile(kFileName, mText + "\n");
}

void SessionToken::writeFile(const std::string& path) const {
  // A name no one can guess beforehand, created 0600 and never through a symlink, then
  // renamed into place (rename replaces whatever is at `path`, a symlink included, and
  // follows nothing).
  unsigned char suffix[8];
  randomBytes(suffix, sizeof suffix, path);
  const std::string temporary = path + ".tmp-" + hexOf(suffix, sizeof suffix);
  if (!writeNewFile(temporary, mText + "\n"))
    fail(path, "cannot write the session token: " + errorText());
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = errorText();
    ::unlink(temporary.c_str());
    fail(path, "cannot write the session token: " + reason);
  }
}

}  // namespace sw::net
