#pragma once
// A private Xvfb for one test process (tools/process/xvfb_server.h), with DISPLAY pointing at
// it while it runs; every wait bounded (Xvfb must name its display within 20 s).

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "process/xvfb_server.h"
#include "test_support.h"

namespace sw::test::window {

class PrivateX {
 public:
  PrivateX(int width, int height)
      : mServer(
            std::make_unique<process::XvfbServer>(width, height, mScratch.file("xvfb.log"), 20.0)) {
    if (const char* old = std::getenv("DISPLAY")) mOldDisplay = old;
    ::setenv("DISPLAY", mServer->display().c_str(), 1);
  }
  ~PrivateX() {
    if (mOldDisplay)
      ::setenv("DISPLAY", mOldDisplay->c_str(), 1);
    else
      ::unsetenv("DISPLAY");
  }
  const std::string& display() const { return mServer->display(); }

 private:
  ScratchDir mScratch;
  std::unique_ptr<process::XvfbServer> mServer;
  std::optional<std::string> mOldDisplay;
};

}  // namespace sw::test::window
