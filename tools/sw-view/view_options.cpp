#include "sw-view/view_options.h"

#include <CLI/CLI.hpp>
#include <vector>

#include "cli_support.h"
#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "common/session_flags.h"
#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

namespace {

constexpr int64_t kMaxFrames = 1000000;
constexpr int64_t kMaxEdge = 16384;

struct ViewOnlyFlags {
  std::string session, size, stereo = "mono", frames = "0", connect;
  std::vector<std::string> launch;
};

void addViewFlags(CLI::App& app, ViewOnlyFlags& flags, ViewOptions& options) {
  app.add_option("--session", flags.session,
                 "a session file (docs/sessions.md): volume, camera, size, TF, settings, stereo");
  app.add_option("--size", flags.size, "one eye's image WxH, the window's size (default 512x512)");
  app.add_option("--stereo", flags.stereo,
                 "mono | side-by-side | top-bottom | anaglyph | quad-buffer")
      ->capture_default_str();
  app.add_option("--frames", flags.frames,
                 "scripted: draw N frames, write --screenshot, exit (default 0: interactive)");
  app.add_option("--screenshot", options.screenshot,
                 "with --frames: the last frame's window framebuffer as PNG");
  app.add_option("--save-session", options.saveSession,
                 "at exit, write the session (view, size, TF, settings) to this file");
  app.add_flag("--hide-ui", options.hideUi, "draw no panels or overlay (the volume alone)");
  addRankFlags(app, flags.connect, flags.launch);
}

pipes::StereoMode stereoOf(const std::string& name, const std::string& where) {
  const std::optional<pipes::StereoMode> mode = viewStereoMode(name);
  if (!mode) badValue(where, "mono, side-by-side, top-bottom, anaglyph or quad-buffer", name);
  return *mode;
}

void resolveStart(const CLI::App& app, const ViewOnlyFlags& flags, const RenderChoices& render,
                  ViewOptions& options) {
  options.start.render = render;
  if (!flags.session.empty()) {
    refuseFlagsASessionFixes(app);
    const Session session = readSession(flags.session);
    takeSessionView(session, options.start);
    options.stereo = sessionStereo(session, flags.session);
    // A session without a volume keeps the default (the built-in phantom) or --volume.
    if (app.get_option("--volume")->count() == 0 && !session.volume.empty())
      options.volume.spec = session.volume;
  } else {
    options.stereo = stereoOf(flags.stereo, "--stereo");
    options.start.stereo = flags.stereo;
  }
  if (!flags.size.empty()) {
    int64_t w = 0, h = 0;
    parseSize2(flags.size, "--size", kMaxEdge, w, h);
    options.start.width = static_cast<int>(w);
    options.start.height = static_cast<int>(h);
  }
  options.start.volume = options.volume.spec;
}

}  // namespace

std::optional<pipes::StereoMode> viewStereoMode(const std::string& name) {
  return pipes::stereoModeFromName(name);
}

pipes::StereoMode sessionStereo(const Session& session, const std::string& path) {
  return stereoOf(session.stereo, path + ": stereo.mode");
}

std::optional<ViewOptions> parseViewArguments(int argc, char** argv) {
  ViewOptions options;
  ViewOnlyFlags flags;
  VolumeFlags volumeFlags;
  RenderFlags renderFlags;
  CLI::App app{
      "sw-view: a window to turn a volume in and edit its transfer function (README.md).\n"
      "Example: sw-view --volume /usr/share/mricron/templates/ch2.nii.gz"};
  volumeFlags.add(app, "synthetic:engine", false);
  renderFlags.addTransferFunction(app);
  renderFlags.addQuality(app);
  renderFlags.addShading(app);
  renderFlags.addLuminance(app);
  renderFlags.addThreads(app);
  renderFlags.addBackground(app);
  addViewFlags(app, flags, options);
  AdaptiveFlags adaptiveFlags;
  adaptiveFlags.add(app);
  if (!parseOrHelp(app, argc, argv)) return std::nullopt;
  options.adaptive = adaptiveFlags.resolve();
  options.volume = volumeFlags.resolve();
  resolveStart(app, flags, renderFlags.resolve(), options);
  options.frames = static_cast<int>(
      integerIn(flags.frames, "--frames", "a frame count", 0, kMaxFrames, "0: interactive"));
  options.ranks = resolveRankFlags(flags.connect, flags.launch);
  if (!options.screenshot.empty() && options.frames == 0)
    fail("--screenshot", "a screenshot is written at the end of a scripted run: give --frames N");
  return options;
}

}  // namespace sw::tools
