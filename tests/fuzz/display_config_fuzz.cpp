// Fuzz target: a display configuration (TOML, config/README.md), parsed and checked as
// sw-display --check does, then the observer of the first frames on its head path. The
// source path names a folder that does not exist, so a [path] tracker file is never found.
#include "core/error.h"
#include "fuzz_support.h"
#include "stereo/display_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const sw::stereo::DisplayConfig config = sw::stereo::parseDisplayConfig(
        sw::fuzz::asText(data, size), "/nonexistent-sw-fuzz/config.toml");
    for (int64_t frame : {int64_t{0}, int64_t{1}, int64_t{1000}})
      (void)sw::stereo::observerAtFrame(config, frame);
  } catch (const sw::Error&) {
  }
  return 0;
}
