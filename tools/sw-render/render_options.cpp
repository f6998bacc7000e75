#include "sw-render/render_options.h"

#include <CLI/CLI.hpp>
#include <filesystem>

#include "cli_support.h"
#include "common/flag_grammar.h"
#include "common/session_file.h"
#include "common/session_flags.h"
#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

namespace {

// The flags only sw-render has, as given, before they are checked.
struct RenderOnlyFlags {
  std::string eye, center, up, screen, size, renderer = "shearwarp", session;
  double fovy = 30.0, ortho = 0.0, near = -1.0;
};

void requireFolderExists(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty() && !std::filesystem::is_directory(parent, error))
    fail(flag, "the folder '" + parent.string() + "' of '" + path + "' does not exist");
}

void addCameraFlags(CLI::App& app, RenderOnlyFlags& flags) {
  app.add_option("--eye", flags.eye, "eye position X,Y,Z in world units (default 0,0,2.8)");
  app.add_option("--center", flags.center, "point looked at X,Y,Z (default 0,0,0)");
  app.add_option("--up", flags.up, "up vector X,Y,Z (default 0,1,0)");
  app.add_option("--fovy", flags.fovy, "vertical field of view in degrees (default 30)");
  app.add_option("--ortho", flags.ortho, "parallel projection with this world-space view height");
  app.add_option("--screen", flags.screen, "off-axis screen corners LL:LR:UL, each X,Y,Z");
  app.add_option("--near", flags.near, "near plane distance from the eye along the view direction");
  app.add_option("--size", flags.size, "output image WxH (default 512x512)");
}

void addRendererFlags(CLI::App& app, RenderOnlyFlags& flags, RenderSettings& settings) {
  app.add_option("--session", flags.session,
                 "a session file (docs/sessions.md): its volume, camera, size, TF and settings");
  app.add_option("--renderer", flags.renderer, "shearwarp (default) | raycast (the reference)");
  app.add_option("--step", settings.rayCast.step,
                 "raycast: fixed step in voxels (default 0: per ray, halved until 8-bit stable)");
  app.add_option("--min-step", settings.rayCast.minStep,
                 "raycast: finest automatic step in voxels (default 1/64)");
}

void addOutputFlags(CLI::App& app, RenderSettings& settings) {
  app.add_option("--out", settings.out,
                 "output PNG (RGBA 8-bit; rgb over the background, "
                 "alpha = accumulated opacity)")
      ->required();
  app.add_option("--out-float", settings.outFloat, "also write the float RGB image as PFM");
  app.add_option("--stats", settings.stats, "write statistics as JSON");
}

// The view: an off-axis screen, or a look-at camera with a perspective or parallel projection.
CameraSpec cameraOf(const CLI::App& app, const RenderOnlyFlags& flags) {
  CameraSpec camera;
  if (!flags.eye.empty()) camera.eye = parseVec3(flags.eye, "--eye");
  if (!flags.screen.empty()) {
    if (app.count("--center") || app.count("--up") || app.count("--fovy") || app.count("--ortho"))
      fail("--screen",
           "an off-axis screen fixes the frustum: drop --center, --up, --fovy, --ortho");
    const auto corners = split(flags.screen, ':');
    if (corners.size() != 3) fail("--screen", "expected LL:LR:UL, three X,Y,Z corners");
    camera.projection = Projection::kOffAxis;
    camera.screenLL = parseVec3(corners[0], "--screen LL");
    camera.screenLR = parseVec3(corners[1], "--screen LR");
    camera.screenUL = parseVec3(corners[2], "--screen UL");
  } else {
    if (!flags.center.empty()) camera.center = parseVec3(flags.center, "--center");
    if (!flags.up.empty()) camera.up = parseVec3(flags.up, "--up");
    if (app.count("--ortho")) {
      if (app.count("--fovy")) fail("--ortho", "give either --ortho or --fovy, not both");
      camera.projection = Projection::kParallel;
      camera.orthoHeight = flags.ortho;
    } else {
      camera.projection = Projection::kPerspective;
      camera.fovyDeg = flags.fovy;
    }
  }
  if (app.count("--near")) camera.near = flags.near;
  validateCamera(camera);
  return camera;
}

void resolveRenderOnlyFlags(const CLI::App& app, const RenderOnlyFlags& flags,
                            RenderSettings& settings) {
  settings.renderer = oneOf(flags.renderer, "--renderer", {"shearwarp", "raycast"}) == 0
                          ? Renderer::kShearWarp
                          : Renderer::kRaycast;
  settings.camera = cameraOf(app, flags);
  if (!flags.size.empty()) {
    int64_t w = 0, h = 0;
    parseSize2(flags.size, "--size", 16384, w, h);
    settings.width = static_cast<int>(w);
    settings.height = static_cast<int>(h);
  }
  settings.rayCast.background = settings.render.background;
  settings.rayCast.threads = settings.render.threads;
}

// --session: the session's view, size, TF and render settings replace the flags' (which may
// therefore not be given beside it, common/session_flags.h); --volume, when given, replaces
// the session's volume.
void applySession(const CLI::App& app, const std::string& path, RenderSettings& settings) {
  refuseFlagsASessionFixes(app);
  const Session session = readSession(path);
  settings.camera = session.camera;
  settings.width = session.width;
  settings.height = session.height;
  takeSessionSettings(session.render, settings.render);
  settings.rayCast.background = session.render.background;
  if (settings.volume.spec.empty()) settings.volume.spec = session.volume;
}

}  // namespace

std::optional<RenderSettings> parseRenderArguments(int argc, char** argv) {
  RenderSettings settings;
  RenderOnlyFlags flags;
  VolumeFlags volumeFlags;
  RenderFlags renderFlags;
  CLI::App app{
      "sw-render: render one image of a volume as docs/rendering-contract.md specifies.\n"
      "Example: sw-render --volume synthetic:engine --eye 1.6,1.2,1.9 --out engine.png"};
  volumeFlags.add(app, "", false);
  renderFlags.addTransferFunction(app, true);
  addCameraFlags(app, flags);
  addRendererFlags(app, flags, settings);
  renderFlags.addThreads(app);
  renderFlags.addQuality(app);
  renderFlags.addShading(app);
  renderFlags.addClassification(app);
  renderFlags.addLuminance(app);
  renderFlags.addBackground(app);
  renderFlags.addFormat(app);
  addOutputFlags(app, settings);

  if (!parseOrHelp(app, argc, argv)) return std::nullopt;
  settings.volume = volumeFlags.resolve();
  settings.render = renderFlags.resolve();
  resolveRenderOnlyFlags(app, flags, settings);
  if (!flags.session.empty()) applySession(app, flags.session, settings);
  if (settings.volume.spec.empty())
    fail("--volume", "required (or a --session that names a volume)");
  requireFolderExists(settings.out, "--out");
  requireFolderExists(settings.outFloat, "--out-float");
  requireFolderExists(settings.stats, "--stats");
  return settings;
}

}  // namespace sw::tools
