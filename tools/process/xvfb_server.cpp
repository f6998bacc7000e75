// XvfbServer: see xvfb_server.h.

#include "process/xvfb_server.h"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "core/error.h"

namespace sw::process {

XvfbServer::XvfbServer(int width, int height, const std::string& logPath, double timeoutS) {
  if (!findExecutable("Xvfb")) fail("Xvfb", "not found on PATH (Debian: apt-get install xvfb)");
  int displayPipe[2] = {-1, -1};
  if (::pipe2(displayPipe, O_CLOEXEC) != 0)
    fail("Xvfb", std::string("cannot create a pipe: ") + std::strerror(errno));
  // The screen only needs to hold the peer's window; 24-bit so 8-bit channels survive.
  const std::string screen =
      std::to_string(std::max(width, 1024)) + "x" + std::to_string(std::max(height, 768)) + "x24";
  ChildOptions options;
  options.argv = {"Xvfb",      "-displayfd", std::to_string(displayPipe[1]), "-screen", "0", screen,
                  "-nolisten", "tcp"};
  options.stderrPath = logPath;
  options.inheritFds = {displayPipe[1]};
  try {
    mProcess = std::make_unique<ChildProcess>(options);
  } catch (...) {
    ::close(displayPipe[0]);
    ::close(displayPipe[1]);
    throw;
  }
  ::close(displayPipe[1]);

  // Xvfb writes the display number and a newline when it is ready; EOF means it exited.
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(timeoutS * 1000.0));
  bool done = false;
  while (!done) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{displayPipe[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    char c = 0;
    const ssize_t n = ::read(displayPipe[0], &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || c == '\n')
      done = true;
    else
      number.push_back(c);
  }
  ::close(displayPipe[0]);
  const bool valid = !number.empty() && number.find_first_not_of("0123456789") == std::string::npos;
  if (!done || !valid) {
    mProcess->stop(0.0);
    const std::string what =
        done ? "exited before naming a display"
             : "named no display within " + std::to_string(static_cast<int>(timeoutS)) + " s";
    const std::string log = lastLogLine(logPath);
    fail("Xvfb", what + (log.empty() ? "" : ": " + log));
  }
  mDisplay = ":" + number;
}

XvfbServer::~XvfbServer() {
  if (mProcess) mProcess->stop(0.0);
}

}  // namespace sw::process
