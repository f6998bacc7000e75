#include "common/session_flags.h"

#include "core/error.h"

namespace sw::tools {

void refuseFlagsASessionFixes(const CLI::App& app) {
  for (const char* flag :
       {"--eye", "--center", "--up", "--fovy", "--ortho", "--screen", "--near", "--size",
        "--stereo", "--tf", "--tf-file", "--quality", "--interp", "--early-termination",
        "--opacity-correction", "--classification", "--slice-samples", "--background"}) {
    const CLI::Option* option = app.get_option_no_throw(flag);
    if (option && option->count() > 0)
      fail("--session",
           std::string("a session fixes the view, size, TF and settings: drop ") + flag);
  }
}

void takeSessionSettings(const RenderChoices& session, RenderChoices& choices) {
  choices.transferFunction = session.transferFunction;
  choices.quality = session.quality;
  choices.interpolation = session.interpolation;
  choices.earlyTermination = session.earlyTermination;
  choices.opacityCorrection = session.opacityCorrection;
  choices.classification = session.classification;
  choices.sliceSamples = session.sliceSamples;
  choices.background = session.background;
}

void takeSessionView(const Session& loaded, Session& state) {
  takeSessionSettings(loaded.render, state.render);
  state.camera = loaded.camera;
  state.width = loaded.width;
  state.height = loaded.height;
  state.stereo = loaded.stereo;
  state.eyeSeparation = loaded.eyeSeparation;
}

}  // namespace sw::tools
