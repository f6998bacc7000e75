#pragma once
// sw-view's command line (tools/sw-view/README.md): the volume flags and the shared render
// flags of tools/common, or a --session file, plus what only a window has (stereo, a scripted
// run that writes a screenshot). Parsed and checked before any window opens.

#include <optional>
#include <string>

#include "common/adaptive_flags.h"
#include "common/session_file.h"
#include "common/volume_flags.h"
#include "pipes/stereo_mode.h"
#include "sw-view/rank_flags.h"

namespace sw::tools {

struct ViewOptions {
  VolumeChoices volume;
  Session start;  // the first frame's view, size, TF, settings and stereo mode
  pipes::StereoMode stereo = pipes::StereoMode::kMono;
  // Scripted run: draw this many frames (each one rendered afresh at the refined quality),
  // write the last one's framebuffer to `screenshot` (when given) and exit. 0: interactive.
  int frames = 0;
  std::string screenshot;
  std::string saveSession;  // when given: the session as it stands at exit, written there
  bool hideUi = false;      // no panels or overlay drawn (a screenshot of the volume alone)
  RankChoice ranks;         // where compositing runs: local threads (the default) or ranks
  std::optional<AdaptiveChoices> adaptive;  // --target-fps: moving frames hold this rate
};

// The stereo modes sw-view draws: every pipes/stereo_mode.h name. Quad-buffer needs a
// GL_STEREO visual, chosen when the window is made: where the driver offers none, opening
// the window fails with the message that says so (pipes/window_output.h).
std::optional<pipes::StereoMode> viewStereoMode(const std::string& name);
// The session's stereo mode; throws sw::Error "PATH: stereo.mode: expected ..." when sw-view
// cannot draw it.
pipes::StereoMode sessionStereo(const Session& session, const std::string& path);

// nullopt after --help. Throws sw::Error (one line) for any bad argument or session file.
std::optional<ViewOptions> parseViewArguments(int argc, char** argv);

}  // namespace sw::tools
