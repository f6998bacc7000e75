#pragma once
// XvfbServer: a private virtual X server for a peer that can only render through an X
// display (Debian's VTK opens a GLX window even for its CPU ray caster) and for the window
// tests (tests/window), one screen of at least 1024x768, 24 bits deep. Started with
// -displayfd, so Xvfb itself takes the first free display number and reports it once it
// accepts connections: no guessed number, no race with another server starting beside us.
// The server goes when the object goes.

#include <memory>
#include <string>

#include "process/child_process.h"

namespace sw::process {

class XvfbServer {
 public:
  // Throws sw::Error when Xvfb is not installed, fails to start, or names no display
  // within timeoutS seconds (its log, at logPath, says why).
  XvfbServer(int width, int height, const std::string& logPath, double timeoutS);
  // Xvfb never exits by itself: SIGTERM at once rather than waiting out a grace period.
  ~XvfbServer();
  XvfbServer(const XvfbServer&) = delete;
  XvfbServer& operator=(const XvfbServer&) = delete;

  const std::string& display() const { return mDisplay; }  // ":N", for DISPLAY

 private:
  std::unique_ptr<ChildProcess> mProcess;
  std::string mDisplay;
};

}  // namespace sw::process
