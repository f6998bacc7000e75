#pragma once
// A viewing session (docs/sessions.md): the volume, the camera, one eye's image size, the
// transfer function, the render settings and the stereo mode, as one JSON file that sw-view
// saves and loads (--session) and that sw-render --session renders, so a view found by hand
// in the window can be reproduced as one image. Reading bounds the file (1 MiB) and checks
// every field by the flag grammar's ranges (render_flags.h); an unknown key is an error, so
// a typo is never silently ignored. Errors are one sw::Error line, "PATH: FIELD: what".

#include <string>

#include "common/render_flags.h"
#include "core/camera_spec.h"

namespace sw::tools {

struct Session {
  // A volume spec as --volume takes it; empty when the session names none. A relative file
  // path in a session file is relative to the file's own folder.
  std::string volume;
  CameraSpec camera;              // perspective or parallel (sessions hold no off-axis screens)
  int width = 512, height = 512;  // one eye's image, pixels
  // The transfer function, quality, interpolation, early termination, opacity correction
  // and background; the other fields of RenderChoices are not part of a session.
  RenderChoices render;
  // sw-view's stereo: a pipes/stereo_mode.h name (checked by sw-view, which shows it), and
  // the distance between the eyes in world units. sw-render draws the mono view.
  std::string stereo = "mono";
  double eyeSeparation = 0.03;
};

inline constexpr int kSessionVersion = 1;

std::string sessionText(const Session& session);  // the JSON, indented, ending in a newline
// Written whole or not at all (core/atomic_file.h).
void writeSession(const Session& session, const std::string& path);
// Throws sw::Error "PATH: FIELD: ..." for anything missing its mark.
Session readSession(const std::string& path);
Session parseSession(const std::string& text, const std::string& path);

}  // namespace sw::tools
