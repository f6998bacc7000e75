#include "sw-view/view_app.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <filesystem>

#include "common/session_flags.h"
#include "common/stereo_cameras.h"
#include "common/volume_histogram.h"
#include "core/error.h"
#include "core/image_io.h"
#include "sw-view/framebuffer_capture.h"
#include "sw-view/pointer_navigation.h"
#include "volume/volume_loader.h"

namespace sw::tools {

namespace {

constexpr int kHistogramBins = 128;

std::unique_ptr<ViewRenderer> loadRenderer(const VolumeChoices& volume, const Session& session,
                                           std::vector<int64_t>& histogram) {
  auto renderer =
      std::make_unique<ViewRenderer>(volume::loadVolume(volume.spec, volume.load),
                                     session.render.transferFunction, session.render.threads);
  histogram = volumeHistogram(renderer->volume(), kHistogramBins);
  return renderer;
}

// Null for local threads; else connected (or launched) with the volume uploaded.
std::unique_ptr<RankCompositing> startRanks(const ViewOptions& options) {
  if (options.ranks.where == RankChoice::Where::kThreads) return nullptr;
  auto ranks = std::make_unique<RankCompositing>(options.ranks, options.start.render.threads);
  ranks->uploadVolume(options.volume.spec, options.volume.load);
  return ranks;
}

std::unique_ptr<pipes::WindowOutput> openWindow(const Session& session, pipes::StereoMode stereo) {
  pipes::WindowSpec spec;
  spec.name = "sw-view";
  spec.desktop = true;
  spec.stereo = stereo;
  spec.x = spec.y = 40;
  pipes::naturalWindowSize(stereo, session.width, session.height, spec.width, spec.height);
  return std::make_unique<pipes::WindowOutput>(spec);
}

}  // namespace

ViewApp::ViewApp(const ViewOptions& options)
    : mOptions(options),
      mSession(options.start),
      mStereo(options.stereo),
      mRenderer(loadRenderer(options.volume, options.start, mHistogram)),
      mRanks(startRanks(options)),
      mWindow(openWindow(mSession, mStereo)),
      mGui(std::make_unique<GuiContext>(mWindow->glfwHandle())),
      mRate(options.adaptive, options.start.render.quality) {}

double ViewApp::nowS() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
}

void ViewApp::eyeSize(int& width, int& height) const {
  int fbWidth = 0, fbHeight = 0;
  glfwGetFramebufferSize(static_cast<GLFWwindow*>(mWindow->glfwHandle()), &fbWidth, &fbHeight);
  const pipes::EyeTarget eye = pipes::eyeTargets(mStereo, fbWidth, fbHeight).front();
  width = eye.width;
  height = eye.height;
}

std::vector<CameraSpec> ViewApp::eyeCameras(int eyeWidth, int eyeHeight) const {
  if (mStereo == pipes::StereoMode::kMono) return {mSession.camera};
  const auto eyes = stereoCameras(mSession.camera, static_cast<double>(eyeWidth) / eyeHeight,
                                  mSession.eyeSeparation);
  return {eyes[0], eyes[1]};
}

void ViewApp::renderIfDue() {
  int width = 0, height = 0;
  eyeSize(width, height);
  if (width <= 0 || height <= 0) return;  // minimised
  if (width != mRenderedWidth || height != mRenderedHeight) mPolicy.changed();
  const double now = nowS();
  std::optional<double> quality = mPolicy.frameQuality(now, mSession.render.quality);
  if (!quality) return;
  const bool rateFrame = mRate.on() && mPolicy.moving(now);
  if (rateFrame) quality = mRate.movingQuality(now);
  if (!rateFrame) mRate.stopped();
  try {
    const std::vector<CameraSpec> cameras = eyeCameras(width, height);
    const FrameCost cost = mRanks ? mRanks->render(cameras, mSession, *quality, width, height)
                                  : mRenderer->render(cameras, mSession, *quality, width, height);
    mStats.rendered(now, cost);
    if (rateFrame) mRate.rendered(*quality, cost.totalMs(), cost.setupMs);
    mRenderError.clear();
  } catch (const Error& e) {
    if (mOptions.frames > 0) throw;  // a scripted run must not write a stale screenshot
    mRenderError = e.what();
  }
  mPolicy.drawn(now, mSession.render.quality);
  mRenderedWidth = width;
  mRenderedHeight = height;
}

void ViewApp::loadSession(const std::string& path) {
  const Session loaded = readSession(path);
  const pipes::StereoMode stereo = sessionStereo(loaded, path);
  if (!loaded.volume.empty() && loaded.volume != mSession.volume) {
    VolumeChoices volume = mOptions.volume;
    volume.spec = loaded.volume;
    mRenderer = loadRenderer(volume, loaded, mHistogram);
    if (mRanks) mRanks->uploadVolume(volume.spec, volume.load);
    mSession.volume = loaded.volume;
  }
  const pipes::StereoMode before = mStereo;
  takeSessionView(loaded, mSession);
  mStereo = stereo;
  if (mStereo == pipes::StereoMode::kQuadBuffer || before == pipes::StereoMode::kQuadBuffer)
    mReopen = Reopen{before, loaded.width, loaded.height};
  else
    showStereo(loaded.width, loaded.height);
  mRenderer->setTransferFunction(mSession.render.transferFunction);
}

void ViewApp::showStereo(int eyeWidth, int eyeHeight) {
  mWindow->setStereo(mStereo);
  int width = 0, height = 0;
  pipes::naturalWindowSize(mStereo, eyeWidth, eyeHeight, width, height);
  glfwSetWindowSize(static_cast<GLFWwindow*>(mWindow->glfwHandle()), width, height);
}

void ViewApp::saveSession(const std::string& path) {
  Session saved = mSession;
  eyeSize(saved.width, saved.height);
  // A file path is written absolute, so the session opens from any folder.
  if (saved.volume.rfind("synthetic:", 0) != 0)
    saved.volume = std::filesystem::absolute(saved.volume).lexically_normal().string();
  writeSession(saved, path);
}

void ViewApp::applyPanelActions(const PanelActions& actions) {
  if (actions.changed) mPolicy.changed();
  try {
    if (actions.saveSession) {
      saveSession(mSettingsPanel.sessionPath());
      mSettingsPanel.setMessage("saved " + mSettingsPanel.sessionPath());
    }
    if (actions.loadSession) {
      loadSession(mSettingsPanel.sessionPath());
      mSettingsPanel.setMessage("loaded " + mSettingsPanel.sessionPath());
      mPolicy.changed();
    }
  } catch (const Error& e) {
    mSettingsPanel.setMessage(e.what());
  }
}

void ViewApp::drawPanels() {
  ImGui::SetNextWindowPos({10.0f, 10.0f}, ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize({380.0f, 0.0f}, ImGuiCond_FirstUseEver);
  ImGui::Begin("sw-view");
  if (ImGui::CollapsingHeader("Transfer function", ImGuiTreeNodeFlags_DefaultOpen) &&
      mTfPanel.draw(mSession.render.transferFunction, mHistogram)) {
    mRenderer->setTransferFunction(mSession.render.transferFunction);
    mPolicy.changed();
  }
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    // A new stereo mode keeps each eye's size: the window grows or shrinks around it.
    const pipes::StereoMode before = mStereo;
    int eyeWidth = 0, eyeHeight = 0;
    eyeSize(eyeWidth, eyeHeight);
    applyPanelActions(mSettingsPanel.draw(mSession, mStereo));
    if (mStereo != before &&
        (mStereo == pipes::StereoMode::kQuadBuffer || before == pipes::StereoMode::kQuadBuffer))
      mReopen = Reopen{before, eyeWidth, eyeHeight};
    else if (mStereo != before)
      showStereo(eyeWidth, eyeHeight);
  }
  if (ImGui::CollapsingHeader("Frame rate") && mRate.drawControls()) mPolicy.changed();
  if (!mRenderError.empty()) ImGui::TextWrapped("renderer: %s", mRenderError.c_str());
  ImGui::End();
  mStats.draw(nowS(), mRenderedWidth, mRenderedHeight, mPolicy.moving(nowS()));
}

std::vector<const Image*> ViewApp::shownImages() const {
  return mRanks ? mRanks->images() : mRenderer->images();
}

void ViewApp::reopenWindow() {
  const Reopen reopen = *mReopen;
  mReopen.reset();
  Session sized = mSession;
  sized.width = reopen.eyeWidth;
  sized.height = reopen.eyeHeight;
  std::unique_ptr<pipes::WindowOutput> window;
  try {
    window = openWindow(sized, mStereo);
  } catch (const Error& e) {
    // The old window stays, in the mode it had (its context is still current).
    mStereo = reopen.previous;
    mSession.stereo = pipes::stereoModeName(reopen.previous);
    mSettingsPanel.setMessage(std::string("stereo: ") + e.what());
    return;
  }
  // The GUI's textures belong to the old window's context: shut it down there.
  glfwMakeContextCurrent(static_cast<GLFWwindow*>(mWindow->glfwHandle()));
  mGui.reset();
  glfwMakeContextCurrent(static_cast<GLFWwindow*>(window->glfwHandle()));
  mWindow = std::move(window);
  mGui = std::make_unique<GuiContext>(mWindow->glfwHandle());
  mSettingsPanel.setMessage(std::string("stereo: ") + pipes::stereoModeName(mStereo));
  mPolicy.changed();
}

void ViewApp::frame(bool last) {
  pipes::pollWindowEvents();
  mGui->beginFrame();
  if (!mOptions.hideUi) drawPanels();
  if (navigate(mSession.camera)) mPolicy.moved(nowS());
  if (mOptions.frames > 0) mPolicy.changed();  // scripted: every frame rendered afresh
  renderIfDue();
  mWindow->draw(shownImages());
  mGui->endFrame(!mOptions.hideUi);
  if (last && !mOptions.screenshot.empty())
    writePng(readBackBuffer(mWindow->width(), mWindow->height()), mOptions.screenshot);
  mWindow->swap();
}

int ViewApp::run() {
  for (int n = 0; !mWindow->closeRequested(); ++n) {
    const bool last = mOptions.frames > 0 && n + 1 == mOptions.frames;
    frame(last);
    if (last) break;
    if (mReopen) reopenWindow();
  }
  if (!mOptions.saveSession.empty()) saveSession(mOptions.saveSession);
  return 0;
}

}  // namespace sw::tools
