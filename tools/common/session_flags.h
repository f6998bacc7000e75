#pragma once
// How a tool's flags meet a --session file (docs/sessions.md): the session fixes the view,
// the image size, the transfer function and the render settings, so the flags for those may
// not be given beside it (one error naming the first such flag, rather than a silent choice
// of one over the other); what a session does not hold (threads, luminance, the volume's
// loading flags) still comes from the flags.

#include <CLI/CLI.hpp>

#include "common/render_flags.h"
#include "common/session_file.h"

namespace sw::tools {

// Throws sw::Error "--session: a session fixes ...: drop --FLAG" for the first of the fixed
// flags that `app` was given (flags the tool does not have are skipped).
void refuseFlagsASessionFixes(const CLI::App& app);

// The session's TF, quality, interpolation, early termination, opacity correction and
// background into `choices`; its other fields are left as the flags made them.
void takeSessionSettings(const RenderChoices& session, RenderChoices& choices);

// All of `loaded` but its volume into `state`: camera, size, stereo, and the settings as
// takeSessionSettings takes them (a viewer's state is a Session; the volume is the caller's,
// since a new one must be loaded).
void takeSessionView(const Session& loaded, Session& state);

}  // namespace sw::tools
