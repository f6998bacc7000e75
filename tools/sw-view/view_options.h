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
  std::optional<AdaptiveChoices> adaptive;  // --target-fps: moving frames hold this rate
};

// The stereo modes sw-view draws (pipes/stereo_mode.h names; quad-buffer needs a stereo
// visual chosen when the window is made, which a desktop window does not ask for).
std::optional<pipes::StereoMode> viewStereoMode(const std::string& name);
// The session's stereo mode; throws sw::Error "PATH: stereo.mode: expected ..." when sw-view
// cannot draw it.
pipes::StereoMode sessionStereo(const Session& session, const std::string& path);

// nullopt after --help. Throws sw::Error (one line) for any bad argument or session file.
std::optional<ViewOptions> parseViewArguments(int argc, char** argv);

}  // namespace sw::tools
