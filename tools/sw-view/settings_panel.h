#pragma once
// The "View" panel of sw-view: render settings (quality, interpolation, opacity correction,
// early termination, background), the projection (perspective with its field of view, or
// parallel with its view height), the stereo mode and eye separation, and the session file
// (save the current view, load another). It edits the session in place and says what the
// frame loop must do about it.

#include <string>

#include "common/session_file.h"
#include "pipes/stereo_mode.h"

namespace sw::tools {

struct PanelActions {
  bool changed = false;      // the image must be drawn again
  bool loadSession = false;  // replace the state by the file at sessionPath
  bool saveSession = false;  // write the state to sessionPath
};

class SettingsPanel {
 public:
  PanelActions draw(Session& session, pipes::StereoMode& stereo);
  const std::string& sessionPath() const { return mSessionPath; }
  void setMessage(const std::string& message) { mMessage = message; }

 private:
  bool drawRender(Session& session);
  bool drawProjection(Session& session);
  bool drawStereo(Session& session, pipes::StereoMode& stereo);

  std::string mSessionPath = "session.json";
  std::string mMessage;
};

}  // namespace sw::tools
