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

#include <string>

namespace sw::net {

class SessionToken {
 public:
  // 32 bytes from the kernel's random source, as 64 hex digits.
  static SessionToken generate();
  // From SW_SESSION_TOKEN, else the file named by SW_SESSION_TOKEN_FILE; throws sw::Error
  // naming both variables when neither is set, or the file when it cannot be read.
  static SessionToken fromEnvironment();
  // Throws sw::Error for text that is not 16..128 hex digits.
  static SessionToken fromText(const std::string& text, const std::string& where);

  const std::string& text() const { return mText; }
  // Constant-time comparison, so timing reveals nothing about how much of a guess matched.
  bool matches(const std::string& candidate) const;
  // Writes the token to `path` with mode 0600, atomically.
  void writeFile(const std::string& path) const;

  static constexpr const char* kEnvironment = "SW_SESSION_TOKEN";
  static constexpr const char* kFileEnvironment = "SW_SESSION_TOKEN_FILE";
  static constexpr size_t kMaxLength = 128;

 private:
  std::string mText;
};

}  // namespace sw::net
