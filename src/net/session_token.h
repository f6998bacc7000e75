#pragma once
// The secret that ties a run's compositors to its display side. The display side makes a
// random token per run and hands it to the compositors through the environment
// (SW_SESSION_TOKEN, passed on by `mpirun -x SW_SESSION_TOKEN`) or a file only its user can
// read (SW_SESSION_TOKEN_FILE), never on a command line, where every user's `ps` shows it.
// A connection that does not present the token is refused before anything else is read, so
// a stray client can neither drive a compositor nor inject images into a pipe.
//
// It guards against stray and accidental connections on a shared network, as an X11 cookie
// does; it is not encryption: use it on a trusted cluster network.
//
// The file lives in a PrivateDir, a fresh folder only this user can enter, so no other user
// can plant a symlink or a file at its name or read it; the reader checks what it opened
// (a regular file of its own user, mode 0600 or stricter, short) and refuses anything else.

#include <string>
#include <utility>
#include <vector>

namespace sw::net {

// A folder only this user can enter, made fresh for one run: $XDG_RUNTIME_DIR/sw-session-XXXXXX
// when XDG_RUNTIME_DIR is set, a folder, ours and mode 0700, else /tmp/sw-session-XXXXXX
// (mkdtemp, mode 0700). Its files are created with O_CREAT|O_EXCL|O_NOFOLLOW (a name that
// exists, symlink or not, is an error, never followed), mode 0600. The files made through it
// and then the folder are removed when the object goes away, and also when the process is
// ended by SIGINT, SIGTERM or SIGHUP: the paths are recorded as they are made, and a handler
// that uses async-signal-safe calls only unlinks them, removes the folder and raises the
// signal again with its default action (so the process still dies of it). A signal the
// process ignores (nohup) stays ignored. Not copyable; several may exist at once.
class PrivateDir {
 public:
  // Throws sw::Error naming the folder when it cannot be made.
  PrivateDir();
  ~PrivateDir();
  PrivateDir(const PrivateDir&) = delete;
  PrivateDir& operator=(const PrivateDir&) = delete;

  const std::string& path() const { return mPath; }
  // Creates `name` (a plain name, no '/') in the folder with `contents`, written completely,
  // and returns its path. Throws sw::Error naming the file when it exists or cannot be written.
  std::string createFile(const std::string& name, const std::string& contents = "");
  // Removes a file createFile made, now (the folder stays until the object goes away).
  void removeFile(const std::string& path);

 private:
  std::string mPath;
  int mSlot = -1;                                   // the folder's entry for the signal handler
  std::vector<std::pair<std::string, int>> mFiles;  // path, its entry for the signal handler
};

class SessionToken {
 public:
  // 32 bytes from the kernel's random source, as 64 hex digits.
  static SessionToken generate();
  // From SW_SESSION_TOKEN, else the file named by SW_SESSION_TOKEN_FILE (read by fromFile);
  // throws sw::Error naming both variables when neither is set.
  static SessionToken fromEnvironment();
  // Reads a token file, opened with O_NOFOLLOW and checked on the open descriptor: throws
  // sw::Error naming the file when it is a symlink, not a regular file, not owned by this
  // user, readable or writable by group or others, longer than kMaxFileBytes, or not a token.
  static SessionToken fromFile(const std::string& path);
  // Throws sw::Error for text that is not 16..128 hex digits.
  static SessionToken fromText(const std::string& text, const std::string& where);

  const std::string& text() const { return mText; }
  // Constant-time comparison, so timing reveals nothing about how much of a guess matched.
  bool matches(const std::string& candidate) const;
  // Writes the token to `kFileName` in `folder` (mode 0600) and returns the file's path,
  // which SW_SESSION_TOKEN_FILE then names. The way to hand the token over in a file.
  std::string writeFile(PrivateDir& folder) const;
  // Writes the token to `path` with mode 0600, atomically: created under a random temporary
  // name beside it with O_EXCL|O_NOFOLLOW, then renamed over `path` (which replaces a symlink
  // there rather than following it). The caller chooses the folder: a shared one such as /tmp
  // lets others see the name come and go; prefer writeFile(PrivateDir&).
  void writeFile(const std::string& path) const;

  static constexpr const char* kEnvironment = "SW_SESSION_TOKEN";
  static constexpr const char* kFileEnvironment = "SW_SESSION_TOKEN_FILE";
  static constexpr const char* kFileName = "session-token";
  static constexpr size_t kMaxLength = 128;
  // The most a token file may hold: a token with some white space around it.
  static constexpr size_t kMaxFileBytes = 2 * kMaxLength;

 private:
  std::string mText;
};

}  // namespace sw::net
