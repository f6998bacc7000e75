#pragma once
// sw-display --session S (docs/sessions.md, "Sessions in an installation"): a session found
// in sw-view, shown on a whole installation. Its transfer function and render settings apply
// to every pipe, and its volume unless --volume is given. Its camera is a desktop camera: in
// an installation the pipes keep their tracked or configured eyes and their screens, so what
// carries over is the view's orientation, which becomes the volume's orientation in the room:
// the volume turns so that an observer facing the room's -z (up +y) sees it from the side the
// session's camera saw it. The session's eye distance, centre, field of view, image size and
// stereo mode are the desktop's and stay there: the installation's geometry decides them.

#include <CLI/CLI.hpp>
#include <glm/mat3x3.hpp>
#include <string>

#include "common/render_flags.h"
#include "common/session_file.h"
#include "common/volume_flags.h"

namespace sw::tools {

// The rotation a look-at camera's view applies to the world (rows: right, up, back; the frame
// of glm::lookAt), so that  roomFromWorld = roomFromWorld(config, path) * viewFromWorld.
glm::dmat3 viewFromWorldRotation(const CameraSpec& camera);

// Reads the session at `path`, refuses the flags it fixes (session_flags.h), puts its settings
// into `render` and its volume into `volume` (when `volume` names none) and returns
// viewFromWorldRotation of its camera. Throws sw::Error "PATH: FIELD: ..." for a bad file;
// every render setting a session holds travels to the compositors (protocol 4).
glm::dmat3 applyDisplaySession(const CLI::App& app, const std::string& path, VolumeChoices& volume,
                               RenderChoices& render);

}  // namespace sw::tools
